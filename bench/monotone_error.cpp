// Is the error of each integrator monotone in the number of steps? The seed scene (undamped, or
// with the benchmark's damping C = b K_e, b = 2.58e-4 s) from 300 to 30 000 steps: every multiple
// of `fine` steps up to 3000, every multiple of 10 fine from 3000 on. Error = max over the 30 sample
// times t = 0.1 ... 3 s and all mass points of |v - v_ref| / max |v_ref|, reference
// modal_exponential order 4 at 76 800 steps. Prints every step count at which the error grew by
// more than 10 % over the previous count, and h omega_k / (2 pi) for the link frequencies near an
// integer (a step resonant with a mode).
//   build/bench/monotone_error [--damped] [--fine N] [--types a,b,...]
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analyses/Simulation.hpp"
#include "core/DiagonalBlocks.hpp"
#include "core/Error.hpp"
#include "integrators/IntegratorRegistry.hpp"

using namespace flexlink;

namespace {

const std::string kSeed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";

Eigen::MatrixXd samples(const std::vector<std::string>& base, const std::string& type, long steps) {
  std::vector<std::string> o = base;
  o.push_back("time.steps=" + std::to_string(steps));
  o.push_back("integrator={type: " + type + "}");
  const Scene scene = load_scene(kSeed, o);
  Model model = build_model(scene);
  Eigen::MatrixXd out(model.system->size(), 30);
  const long every = steps / 30;
  long n = 0;
  simulate(scene, model, [&](const State& s, const RigidState&) {
    if (n > 0 && n % every == 0) out.col(n / every - 1) = s.u;
    ++n;
  });
  return out;
}

// Frequencies of (K_e, M) of every link (rad/s), lowest first.
std::vector<double> frequencies() {
  const Scene scene = load_scene(kSeed);
  Model model = build_model(scene);
  SparseMatrix M = model.system->pattern(), K = model.system->pattern();
  model.system->constant_part(1, 0, 0, M);
  model.system->constant_part(0, 0, 1, K);
  std::vector<double> w;
  for (const DiagonalBlock& b : diagonal_blocks(M)) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(dense_block(K, b), dense_block(M, b));
    for (double l : es.eigenvalues()) w.push_back(std::sqrt(l));
  }
  std::sort(w.begin(), w.end());
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  bool damped = false;
  long fine = 30;
  std::string types;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--damped") damped = true;
    else if (a == "--fine" && i + 1 < argc) fine = std::stol(argv[++i]);
    else if (a == "--types" && i + 1 < argc) types = "," + std::string(argv[++i]) + ",";
    else {
      fmt::print(stderr, "usage: monotone_error [--damped] [--fine N] [--types a,b,...]\n");
      return 2;
    }
  }
  // Line-buffered: a long sweep redirected to a file shows its progress and loses nothing when stopped.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::vector<std::string> base = {"output={fields: [deflection]}"};
  if (damped) base.push_back("damping.rayleigh_stiffness=2.58e-4");
  const Eigen::MatrixXd ref = samples(base, "modal_exponential, order: 4", 76800);
  const double scale = ref.cwiseAbs().maxCoeff();
  const std::vector<double> w = frequencies();
  std::vector<long> ladder;
  for (long n = 300; n <= 3000; n += fine) ladder.push_back(n);
  for (long n = 3000 + 10 * fine; n <= 30000; n += 10 * fine) ladder.push_back(n);
  fmt::print("seed scene, {}; {} step counts from 300 to 30000\n", damped ? "damped (b = 2.58e-4 s)" : "undamped",
             ladder.size());
  for (const std::string& type : integrators().keys()) {
    if (!types.empty() && types.find("," + type + ",") == std::string::npos) continue;
    double previous = -1;
    long previous_n = 0, increases = 0, refused = 0;
    std::string first;
    for (long n : ladder) {
      double e = 0;
      try {
        e = (samples(base, type, n) - ref).cwiseAbs().maxCoeff() / scale;
      } catch (const Error&) {
        ++refused;  // beyond an explicit scheme's stable step, or exploded
        previous = -1;
        continue;
      }
      if (previous > 0 && e > 1.1 * previous) {
        ++increases;
        const double h = 3.0 / static_cast<double>(n);
        std::string near;
        for (double wk : w) {
          const double r = h * wk / (2 * M_PI);
          if (r > 0.5 && std::abs(r - std::round(r)) < 0.05) near += fmt::format(" {:.0f} rad/s ({:.3f})", wk, r);
        }
        fmt::print("  {:<22} {:>6} -> {:>6} steps: {:.3e} -> {:.3e} (x{:.2f}); h w/2pi near an integer:{}\n", type,
                   previous_n, n, previous, e, e / previous, near.empty() ? " none" : near);
      }
      if (first.empty()) first = fmt::format("{} steps {:.2e}", n, e);
      previous = e, previous_n = n;
    }
    fmt::print("{:<22} increases: {} (first run: {}, last: {} steps {:.2e}, refused or stopped: {})\n", type,
               increases, first, previous_n, previous, refused);
  }
  return 0;
}
