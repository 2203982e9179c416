// Stability stress study on the seed scene (long; results go into docs/benchmarks.md):
//  1. dt from 1e-6 to 0.5 s for every integrator (refused / exploded / error against a reference),
//  2. constant crank speed raised until the linearised model becomes unstable, with two integrators,
//  3. 100 crank revolutions undamped: elastic energy per revolution against a reference,
//  4. a linkage close to its change point (near-toggle).
//   build/bench/stress_study > docs/bench/stress_study.txt
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <ctime>
#include <numbers>
#include <string>
#include <vector>

#include "core/DiagonalBlocks.hpp"
#include "core/Error.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/Stability.hpp"
#include "integrators/IntegratorRegistry.hpp"

using namespace flexlink;

namespace {

const std::string seed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";

struct Outcome {
  std::string status;  // ok | refused | exploded | kinematics
  Eigen::MatrixXd u;   // sampled deflections (DOFs x samples)
  std::vector<double> energy;
  double cpu = 0;
  std::string message;
};

// Runs the scene, sampling u (and the elastic energy 1/2 v'Mv + 1/2 u'K(t)u) every `every` steps.
Outcome run(std::vector<std::string> o, long every, bool check_bound = true) {
  o.push_back("output={fields: [deflection]}");
  Outcome r;
  const Scene scene = load_scene(seed, o);
  if (check_bound) {
    try {
      require_stable_step(scene);
    } catch (const InputError& e) {
      r.status = "refused";
      r.message = e.what();
      return r;
    }
  }
  const double t0 = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
  try {
    Model model = build_model(scene);
    std::vector<Vector> cols;
    long n = 0;
    Vector Mv, Ku;
    simulate(scene, model, [&](const State& s, const RigidState&) {
      if (n > 0 && n % every == 0) {
        cols.push_back(s.u);
        model.system->apply(1.0, 0.0, 0.0, s.v, Mv);
        model.system->apply(0.0, 0.0, 1.0, s.u, Ku);
        r.energy.push_back(0.5 * s.v.dot(Mv) + 0.5 * s.u.dot(Ku));
      }
      ++n;
    });
    r.u.resize(cols.empty() ? 0 : cols[0].size(), static_cast<long>(cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k) r.u.col(static_cast<long>(k)) = cols[k];
    r.status = "ok";
  } catch (const NumericalError& e) {
    r.status = "exploded";
    r.message = e.what();
  } catch (const KinematicsError& e) {
    r.status = "kinematics";
    r.message = e.what();
  }
  r.cpu = static_cast<double>(std::clock()) / CLOCKS_PER_SEC - t0;
  return r;
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

std::string type_of(const std::string& key) { return "integrator={type: " + key + "}"; }

// Smallest eigenvalue of (K(t), M) over the blocks and over `samples` instants of the scene.
double lowest_eigenvalue(const std::vector<std::string>& o, int samples) {
  const Scene scene = load_scene(seed, o);
  Model model = build_model(scene);
  double lowest = 1e300;
  for (int k = 0; k <= samples; ++k) {
    model.system->set_time(scene.t_end * k / samples);
    SparseMatrix M = model.system->pattern(), K = model.system->pattern();
    model.system->assemble(1.0, 0.0, 0.0, M);
    model.system->assemble(0.0, 0.0, 1.0, K);
    for (const DiagonalBlock& b : diagonal_blocks(M)) {
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(dense_block(K, b), dense_block(M, b),
                                                                   Eigen::EigenvaluesOnly);
      lowest = std::min(lowest, es.eigenvalues().minCoeff());
    }
  }
  return lowest;
}

}  // namespace

int main() {
  const std::vector<std::string> keys = integrators().keys();

  // ---------------------------------------------------------------- 1. dt ladder
  fmt::print("## 1. Time step from 1e-6 s to 0.5 s\n\n");
  fmt::print("Horizon 3 s for dt >= 1e-4 s (error: max over t = 0.1, 0.2, ... 3 s), 0.03 s for the two\n"
             "smallest steps (error at t = 0.01, 0.02, 0.03 s); reference exponential_midpoint at dt = 1e-5 s\n"
             "(3 s) and 1e-7 s (0.03 s). dopri5 uses rtol 1e-8, atol 1e-13 m, atol_velocity 1e-11 m/s.\n\n");
  const Outcome ref3 = run({"time.steps=300000", type_of("exponential_midpoint")}, 10000);
  const Outcome ref003 = run({"time.end=0.03", "time.steps=300000", type_of("exponential_midpoint")}, 100000);
  fmt::print("| integrator |");
  const std::vector<double> dts = {1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.5};
  for (double dt : dts) fmt::print(" dt = {:g} |", dt);
  fmt::print("\n|---|");
  for (std::size_t k = 0; k < dts.size(); ++k) fmt::print("---|");
  fmt::print("\n");
  for (const std::string& key : keys) {
    const std::string type = key == "dopri5" ? "integrator={type: dopri5, rtol: 1.0e-8, atol: 1.0e-13, atol_velocity: 1.0e-11}"
                                             : type_of(key);
    fmt::print("| {} |", key);
    for (double dt : dts) {
      const bool short_run = dt < 1e-4;
      const double horizon = short_run ? 0.03 : 3.0, interval = short_run ? 0.01 : 0.1;
      const long steps = std::lround(horizon / dt);
      const long every = std::max(1L, std::lround(interval / dt));  // one sample per interval or step
      Outcome r = run({fmt::format("time.end={}", horizon), fmt::format("time.steps={}", steps), type}, every);
      if (r.status == "ok") {
        // Compare on the reference's sample times that the run hit.
        const Eigen::MatrixXd& ref = short_run ? ref003.u : ref3.u;
        Eigen::MatrixXd picked(ref.rows(), r.u.cols());
        for (long k = 0; k < r.u.cols(); ++k)
          picked.col(k) = ref.col(std::lround((k + 1) * every * dt / interval) - 1);
        fmt::print(" {:.1e} ({:.2g} s) |", rel(r.u, picked), r.cpu);
      } else {
        fmt::print(" {} |", r.status);
      }
      std::fflush(stdout);
    }
    fmt::print("\n");
  }

  // ---------------------------------------------------------------- 2. crank speed
  fmt::print("\n## 2. Constant crank speed raised until the linearised model is unstable\n\n"
             "5 revolutions at constant omega (alpha = 0, theta0 = 30 deg); lambda_min = smallest eigenvalue of\n"
             "(K(t), M) over the motion (negative: the frozen stiffness has lost definiteness); max |v| from\n"
             "exponential_midpoint (2000 steps per revolution) and generalized_alpha (20000 per revolution).\n\n");
  fmt::print("| omega (rad/s) | lambda_min (1/s^2) | max v, exponential (m) | max v, gen-alpha (m) | difference | where it stopped |\n"
             "|---:|---:|---:|---:|---:|---|\n");
  auto stopped = [](const Outcome& r) {
    const auto p = r.message.find("(t = ");
    return p == std::string::npos ? std::string() : r.message.substr(p + 1, r.message.find(')', p) - p - 1);
  };
  for (double w : {10.0, 20.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 90.0, 150.0, 250.0}) {
    const double T = 5 * 2 * std::numbers::pi / w;
    const std::vector<std::string> base = {"mechanism.drive.alpha=0", fmt::format("mechanism.drive.omega0={}", w),
                                           fmt::format("time.end={:.17g}", T)};
    auto with = [&](std::string a, std::string b) {
      auto o = base;
      o.push_back(a);
      o.push_back(b);
      return o;
    };
    const double lmin = lowest_eigenvalue(base, 400);
    const Outcome a = run(with("time.steps=10000", type_of("exponential_midpoint")), 10);
    const Outcome b = run(with("time.steps=100000", type_of("generalized_alpha")), 100);
    auto show = [](const Outcome& r) {
      return r.status == "ok" ? fmt::format("{:.3e}", r.u.cwiseAbs().maxCoeff()) : r.status;
    };
    fmt::print("| {:g} | {:.4g} | {} | {} | {} | {} |\n", w, lmin, show(a), show(b),
               a.status == "ok" && b.status == "ok" ? fmt::format("{:.1e}", rel(b.u, a.u)) : "",
               a.status == "ok" ? "" : fmt::format("exponential {}, gen-alpha {}", stopped(a), stopped(b)));
    std::fflush(stdout);
  }

  // ---------------------------------------------------------------- 3. 100 revolutions
  fmt::print("\n## 3. 100 crank revolutions undamped (omega = 10 rad/s constant, 62.8 s)\n\n"
             "Elastic energy E = v'Mv/2 + u'K(t)u/2 sampled at every revolution; drift = max over revolutions of\n"
             "|E - E_ref| / max E_ref, reference exponential_midpoint at 2000 steps per revolution; deflection\n"
             "error at the same instants.\n\n| integrator | steps per rev | energy drift | deflection error | CPU s |\n"
             "|---|---:|---:|---:|---:|\n");
  const double T100 = 100 * 2 * std::numbers::pi / 10.0;
  const std::vector<std::string> rev = {"mechanism.drive.alpha=0", "mechanism.drive.omega0=10",
                                        fmt::format("time.end={:.17g}", T100)};
  auto revs = [&](const std::string& type, long per_rev) {
    auto o = rev;
    o.push_back(fmt::format("time.steps={}", 100 * per_rev));
    o.push_back(type);
    return run(o, per_rev);
  };
  const Outcome eref = revs(type_of("exponential_midpoint"), 2000);
  double emax = 0;
  for (double e : eref.energy) emax = std::max(emax, e);
  for (auto [key, per_rev] : std::vector<std::pair<std::string, long>>{
           {"exponential_midpoint", 50}, {"exponential_midpoint", 200}, {"newmark", 1000}, {"hht", 1000},
           {"generalized_alpha", 1000}, {"wilson_theta", 1000}, {"central_difference", 4000}, {"rk4", 3000}}) {
    const Outcome r = revs(type_of(key), per_rev);
    if (r.status != "ok") {
      fmt::print("| {} | {} | {} | | |\n", key, per_rev, r.status);
      continue;
    }
    double drift = 0;
    for (std::size_t k = 0; k < r.energy.size(); ++k) drift = std::max(drift, std::abs(r.energy[k] - eref.energy[k]) / emax);
    fmt::print("| {} | {} | {:.2e} | {:.2e} | {:.2f} |\n", key, per_rev, drift, rel(r.u, eref.u), r.cpu);
    std::fflush(stdout);
  }

  // ---------------------------------------------------------------- 4. near toggle
  fmt::print("\n## 4. Close to the change point (ground 0.5 m is the change point: 0.3 + 0.8 = 0.6 + 0.5)\n\n"
             "One revolution at omega = 2 pi rad/s; exponential_midpoint 2000 steps and generalized_alpha 20000.\n\n"
             "| ground (m) | lambda_min | max v, exponential (m) | max v, gen-alpha (m) | difference | note |\n"
             "|---:|---:|---:|---:|---:|---|\n");
  for (double g : {0.7, 0.55, 0.51, 0.501, 0.5001, 0.499}) {
    const std::vector<std::string> base = {fmt::format("mechanism.ground_length={}", g), "mechanism.drive.alpha=0",
                                           "mechanism.drive.omega0=6.283185307179586", "time.end=1.0"};
    auto with = [&](std::string a, std::string b) {
      auto o = base;
      o.push_back(a);
      o.push_back(b);
      return o;
    };
    std::string note;
    double lmin = 0;
    try {
      lmin = lowest_eigenvalue(base, 400);
    } catch (const Error& e) {
      note = e.what();
    }
    const Outcome a = run(with("time.steps=2000", type_of("exponential_midpoint")), 10);
    const Outcome b = run(with("time.steps=20000", type_of("generalized_alpha")), 100);
    auto show = [](const Outcome& r) {
      return r.status == "ok" ? fmt::format("{:.3e}", r.u.cwiseAbs().maxCoeff()) : r.status;
    };
    if (note.empty() && a.status != "ok") note = a.message;
    fmt::print("| {:g} | {:.4g} | {} | {} | {} | {} |\n", g, lmin, show(a), show(b),
               a.status == "ok" && b.status == "ok" ? fmt::format("{:.1e}", rel(b.u, a.u)) : "", note);
    std::fflush(stdout);
  }
  return 0;
}
