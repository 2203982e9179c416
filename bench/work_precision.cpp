// Work-precision benchmark: every flexlink integrator over a ladder of steps or tolerances, and
// SUNDIALS CVODE over ladders of tolerances in its three direct-solver configurations: BDF dense,
// BDF banded, and Adams-Moulton with Newton iteration and the banded solver (all with the analytic
// Jacobian, v and v' interleaved). The seed scene runs undamped and with stiffness-proportional
// Rayleigh damping C = b K_e, b = 2 zeta / omega_1 = 2 * 0.02 / 155.0 s (2 % at the coupler's
// first mode at t = 0). Error = max over 300 sample times (every 0.01 s) and all mass points of
// |v - v_ref| / max |v_ref|; the reference is computed here and its convergence shown by two
// refinements. CPU seconds: std::clock, median of 5 or more repetitions (at least 0.3 s in total).
//
// SciPy's solve_ivp (RK45, DOP853) runs the undamped scene through bench/scipy_peer.py when
// /usr/bin/python3 has SciPy (its "steps" column is the number of right-hand-side evaluations).
//
//   build/bench/work_precision [--out DIR] [--quick] [--no-scipy] [--methods a,b,...]
// writes DIR/work_precision.csv, DIR/work_precision_<scene>.svg and DIR/work_precision.md
// (default DIR = docs/bench). --methods keeps only the named methods (the peers and the reference
// always run where needed).
//   build/bench/work_precision --single METHOD SETTING [--damped]
// runs one configuration once, without reference or timing, for whole-process comparisons
// (bench/whole_process.sh times such processes): METHOD is a flexlink integrator label of the
// table with SETTING = steps (e.g. modal_exponential_4 600), or cvode_bdf_band, cvode_adams_band,
// cvode_bdf_dense, cvode_adams_dense with SETTING = rtol.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <tuple>
#include <string>
#include <vector>

#include "core/DiagonalBlocks.hpp"
#include "core/Error.hpp"
#include "analyses/Simulation.hpp"

using namespace flexlink;
namespace fs = std::filesystem;

namespace {

const std::string seed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";
constexpr int kSamples = 300;  // sample times 0.01, 0.02, ..., 3.0 s

using Samples = Eigen::MatrixXd;  // DOFs x kSamples

struct Result {
  std::string scene, method, setting;
  double cpu = 0, error = 0;
  long steps = 0, rejected = 0;
  bool failed = false;
};

double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// Runs `once` at least 3 times and until 5 repetitions and 0.3 s in total (at most 25
// repetitions); returns the median CPU time. Runs over 1 s are repeated 3 times only.
double timed(const std::function<void()>& once) {
  std::vector<double> t;
  double total = 0;
  do {
    const double t0 = cpu_now();
    once();
    t.push_back(cpu_now() - t0);
    total += t.back();
  } while (t.size() < 3 || (t.back() < 1.0 && (t.size() < 5 || total < 0.3) && t.size() < 25));
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// ------------------------------------------------------------------ flexlink integrators

Samples run_flexlink(const std::vector<std::string>& base, const std::string& integrator, long steps,
                     IntegratorStats& stats) {
  std::vector<std::string> o = base;
  o.push_back("time.steps=" + std::to_string(steps));
  o.push_back("integrator=" + integrator);
  const Scene scene = load_scene(seed, o);
  Model model = build_model(scene);
  Samples out(model.system->size(), kSamples);
  const long every = steps / kSamples;
  long n = 0;
  simulate(scene, model, [&](const State& s, const RigidState&) {
    if (n > 0 && n % every == 0) out.col(n / every - 1) = s.u;
    ++n;
  });
  stats = model.integrator->statistics();
  return out;
}

// ------------------------------------------------------------------ CVODE on the same model

// First-order form in interleaved order y = (u_0, v_0, u_1, v_1, ...): the Jacobian is banded with
// half-bandwidth 5 (pentadiagonal K and C per link).
struct CvodeModel {
  Model model;
  Vector minv, u, v, F, r;
  SparseMatrix K, C;
  long rhs_calls = 0;
};

int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto& m = *static_cast<CvodeModel*>(data);
  const double* Y = N_VGetArrayPointer(y);
  double* D = N_VGetArrayPointer(ydot);
  const Eigen::Index n = m.u.size();
  for (Eigen::Index i = 0; i < n; ++i) m.u[i] = Y[2 * i], m.v[i] = Y[2 * i + 1];
  try {
    if (m.model.system->time() != t) m.model.system->set_time(t);
  } catch (const Error&) {
    return 1;
  }
  m.model.system->load(m.F);
  m.model.system->apply(0.0, 0.0, 1.0, m.u, m.r);
  m.F -= m.r;
  m.model.system->apply(0.0, 1.0, 0.0, m.v, m.r);
  m.F -= m.r;
  for (Eigen::Index i = 0; i < n; ++i) D[2 * i] = m.v[i], D[2 * i + 1] = m.minv[i] * m.F[i];
  ++m.rhs_calls;
  return 0;
}

template <bool Banded>
int cvode_jac(sunrealtype t, N_Vector, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  auto& m = *static_cast<CvodeModel*>(data);
  if (m.model.system->time() != t) m.model.system->set_time(t);
  m.model.system->assemble(0.0, 0.0, 1.0, m.K);
  m.model.system->assemble(0.0, 1.0, 0.0, m.C);
  SUNMatZero(J);
  auto set = [&](long i, long j, double x) {
    if constexpr (Banded)
      SM_ELEMENT_B(J, i, j) = x;
    else
      SM_ELEMENT_D(J, i, j) = x;
  };
  const long n = m.u.size();
  for (long i = 0; i < n; ++i) set(2 * i, 2 * i + 1, 1.0);
  for (long j = 0; j < n; ++j) {
    for (SparseMatrix::InnerIterator it(m.K, j); it; ++it) set(2 * it.row() + 1, 2 * j, -m.minv[it.row()] * it.value());
    for (SparseMatrix::InnerIterator it(m.C, j); it; ++it)
      set(2 * it.row() + 1, 2 * j + 1, -m.minv[it.row()] * it.value());
  }
  return 0;
}

enum class Peer { bdf_dense, bdf_band, adams_dense, adams_band };

Samples run_cvode(const std::vector<std::string>& base, double rtol, double atol, double atol_v, Peer peer,
                  IntegratorStats& stats) {
  const bool banded = peer == Peer::bdf_band || peer == Peer::adams_band;
  const Scene scene = load_scene(seed, base);
  CvodeModel m{build_model(scene), {}, {}, {}, {}, {}, {}, {}, 0};
  ElasticModel& sys = *m.model.system;
  const long n = sys.size();
  if (!sys.mass_is_diagonal()) throw Error("the CVODE peer needs the load form (diagonal mass)");
  sys.set_time(0.0);
  sys.mass_diagonal(m.minv);
  m.minv = m.minv.cwiseInverse();
  m.u = m.v = Vector::Zero(n);
  m.K = m.C = sys.pattern();

  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(2 * n, ctx), tol = N_VNew_Serial(2 * n, ctx);
  N_VConst(0.0, y);
  for (long i = 0; i < n; ++i) NV_Ith_S(tol, 2 * i) = atol, NV_Ith_S(tol, 2 * i + 1) = atol_v;
  // Adams-Moulton with the (default) Newton iteration once a linear solver is attached.
  void* mem = CVodeCreate(peer == Peer::adams_band || peer == Peer::adams_dense ? CV_ADAMS : CV_BDF, ctx);
  CVodeInit(mem, cvode_rhs, 0.0, y);
  CVodeSVtolerances(mem, rtol, tol);
  CVodeSetUserData(mem, &m);
  CVodeSetMaxNumSteps(mem, 100000000L);
  SUNMatrix A = banded ? SUNBandMatrix(2 * n, 5, 5, ctx) : SUNDenseMatrix(2 * n, 2 * n, ctx);
  SUNLinearSolver LS = banded ? SUNLinSol_Band(y, A, ctx) : SUNLinSol_Dense(y, A, ctx);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetJacFn(mem, banded ? cvode_jac<true> : cvode_jac<false>);
  Samples out(n, kSamples);
  bool ok = true;
  for (int k = 0; k < kSamples && ok; ++k) {
    const double tout = scene.t_end * (k + 1) / kSamples;
    double t = 0;
    ok = CVode(mem, tout, y, &t, CV_NORMAL) >= 0;
    for (long i = 0; i < n; ++i) out(i, k) = NV_Ith_S(y, 2 * i);
  }
  long nst = 0, netf = 0, nncf = 0;
  CVodeGetNumSteps(mem, &nst);
  CVodeGetNumErrTestFails(mem, &netf);
  CVodeGetNumNonlinSolvConvFails(mem, &nncf);
  stats = {nst, netf + nncf};
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  N_VDestroy(tol);
  CVodeFree(&mem);
  SUNContext_Free(&ctx);
  if (!ok) throw NumericalError("CVODE failed");
  return out;
}

// ------------------------------------------------------------------ SciPy solve_ivp (undamped only)

bool scipy_available() {
  return std::system("/usr/bin/python3 -c 'import scipy.integrate' >/dev/null 2>&1") == 0;
}

Samples run_scipy(const std::string& method, double rtol, const fs::path& work, IntegratorStats& stats, double& cpu) {
  const fs::path csv = work / "flexlink_scipy_samples.csv", log = work / "flexlink_scipy_log.txt";
  const std::string cmd = fmt::format("/usr/bin/python3 {}/bench/scipy_peer.py {} {:g} {} > {}", FLEXLINK_SOURCE_DIR,
                                      method, rtol, csv.string(), log.string());
  if (std::system(cmd.c_str()) != 0) throw Error("scipy_peer.py failed: " + cmd);
  std::ifstream in(log);
  long nfev = 0;
  in >> cpu >> nfev;
  stats = {nfev, 0};
  std::ifstream data(csv);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(data, line);) {
    std::vector<double> row;
    std::size_t pos = 0;
    while (pos <= line.size()) {
      const std::size_t end = std::min(line.find(',', pos), line.size());
      row.push_back(std::stod(line.substr(pos, end - pos)));
      pos = end + 1;
    }
    rows.push_back(row);
  }
  Samples out(static_cast<long>(rows.at(0).size()), static_cast<long>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (std::size_t i = 0; i < rows[k].size(); ++i) out(static_cast<long>(i), static_cast<long>(k)) = rows[k][i];
  return out;
}

double relative_error(const Samples& x, const Samples& ref) {
  return (x - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

// Stiffness-proportional b giving damping ratio zeta at the coupler's lowest mode at t = 0.
double coupler_damping(double zeta) {
  const Scene scene = load_scene(seed);
  Model model = build_model(scene);
  model.system->set_time(0.0);
  int k = 0;
  while (model.system->element(k).name() != "coupler") ++k;
  const DiagonalBlock b{model.system->offset(k), model.system->element(k).dofs()};
  SparseMatrix M = model.system->pattern(), K = model.system->pattern();
  model.system->assemble(1.0, 0.0, 0.0, M);
  model.system->assemble(0.0, 0.0, 1.0, K);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(dense_block(K, b), dense_block(M, b));
  const double w1 = std::sqrt(es.eigenvalues().minCoeff());
  fmt::print("coupler's first mode at t = 0: {:.6g} rad/s -> rayleigh_stiffness = {:.6g} s\n", w1, 2 * zeta / w1);
  return 2 * zeta / w1;
}

// ------------------------------------------------------------------ SVG

std::string svg_plot(const std::vector<Result>& rs, const std::string& title) {
  const double W = 820, H = 560, L = 80, R = 230, T = 40, B = 60;
  double x0 = 1e300, x1 = 0, y0 = 1e300, y1 = 0;
  for (const auto& r : rs)
    if (!r.failed) x0 = std::min(x0, r.cpu), x1 = std::max(x1, r.cpu), y0 = std::min(y0, r.error), y1 = std::max(y1, r.error);
  x0 = std::pow(10, std::floor(std::log10(x0))), x1 = std::pow(10, std::ceil(std::log10(x1)));
  y0 = std::pow(10, std::floor(std::log10(y0))), y1 = std::pow(10, std::ceil(std::log10(y1)));
  auto X = [&](double x) { return L + (W - L - R) * (std::log10(x) - std::log10(x0)) / (std::log10(x1) - std::log10(x0)); };
  auto Y = [&](double y) { return T + (H - T - B) * (std::log10(y1) - std::log10(y)) / (std::log10(y1) - std::log10(y0)); };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{}\" y=\"22\" font-size=\"15\">{}</text>\n",
      W, H, L, title);
  for (double x = x0; x <= x1 * 1.0001; x *= 10)
    s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\"/><text x=\"{0}\" y=\"{3}\" "
                     "text-anchor=\"middle\">{4:g}</text>\n",
                     X(x), T, H - B, H - B + 18, x);
  for (double y = y0; y <= y1 * 1.0001; y *= 10)
    s += fmt::format("<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\" stroke=\"#ddd\"/><text x=\"{3}\" y=\"{4}\" "
                     "text-anchor=\"end\">{5:.0e}</text>\n",
                     Y(y), L, W - R, L - 6, Y(y) + 4, y);
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">CPU seconds</text>\n", (L + W - R) / 2, H - 15);
  s += fmt::format("<text x=\"18\" y=\"{}\" transform=\"rotate(-90 18 {})\" text-anchor=\"middle\">max relative "
                   "error</text>\n", (T + H - B) / 2, (T + H - B) / 2);
  static const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                 "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#000000"};
  std::vector<std::string> methods;
  for (const auto& r : rs)
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  for (std::size_t k = 0; k < methods.size(); ++k) {
    const char* c = colors[k % 11];
    std::string pts;
    for (const auto& r : rs)
      if (r.method == methods[k] && !r.failed) {
        pts += fmt::format("{:.1f},{:.1f} ", X(r.cpu), Y(r.error));
        s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"/>\n", X(r.cpu), Y(r.error), c);
      }
    s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>\n", pts, c);
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"12\" height=\"12\" fill=\"{}\"/><text x=\"{}\" y=\"{}\">{}</text>\n",
                     W - R + 15, T + 18 * k, c, W - R + 32, T + 18 * k + 11, methods[k]);
  }
  return s + "</svg>\n";
}

// Flexlink integrators of the table: label -> YAML.
const std::vector<std::pair<std::string, std::string>> kIntegrators = {
    {"newmark_average", "{type: newmark}"},
    {"wilson_theta", "{type: wilson_theta}"},
    {"hht", "{type: hht, alpha: -0.05}"},
    {"generalized_alpha", "{type: generalized_alpha, rho_inf: 0.8}"},
    {"central_difference", "{type: central_difference}"},
    {"rk4", "{type: rk4}"},
    {"exponential_midpoint", "{type: exponential_midpoint}"},
    {"modal_exponential_2", "{type: modal_exponential, order: 2}"},
    {"modal_exponential_4", "{type: modal_exponential, order: 4}"}};

std::vector<std::string> scene_overrides(bool damped, double b) {
  std::vector<std::string> o = {"output={fields: [deflection]}"};
  if (damped) o.push_back(fmt::format("damping.rayleigh_stiffness={:.17g}", b));
  return o;
}

// --single: one configuration, once; prints its CPU time and a checksum of the samples.
int run_single(const std::string& method, const std::string& setting, bool damped) {
  const double b = damped ? coupler_damping(0.02) : 0.0;
  const std::vector<std::string> base = scene_overrides(damped, b);
  IntegratorStats st;
  Samples x;
  const double t0 = cpu_now();
  const std::map<std::string, Peer> peers = {
      {"cvode_bdf_dense", Peer::bdf_dense}, {"cvode_bdf_band", Peer::bdf_band}, {"cvode_adams_dense", Peer::adams_dense},
      {"cvode_adams_band", Peer::adams_band}};
  if (const auto p = peers.find(method); p != peers.end()) {
    const double tol = std::stod(setting);
    x = run_cvode(base, tol, tol * 1e-5, tol * 1e-3, p->second, st);
  } else {
    const auto it = std::find_if(kIntegrators.begin(), kIntegrators.end(), [&](const auto& e) { return e.first == method; });
    if (it == kIntegrators.end()) {
      fmt::print(stderr, "work_precision --single: unknown method '{}'\n", method);
      return 2;
    }
    x = run_flexlink(base, it->second, std::stol(setting), st);
  }
  fmt::print("{} {} {}: cpu {:.4f} s, steps {}, max |v| {:.6e}\n", method, setting, damped ? "damped" : "undamped",
             cpu_now() - t0, st.steps, x.cwiseAbs().maxCoeff());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path out = FLEXLINK_SOURCE_DIR "/docs/bench";
  bool quick = false, scipy = true, damped_single = false;
  std::string methods, single_method, single_setting;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--quick") quick = true;
    else if (a == "--no-scipy") scipy = false;
    else if (a == "--methods" && i + 1 < argc) methods = "," + std::string(argv[++i]) + ",";
    else if (a == "--single" && i + 2 < argc) single_method = argv[++i], single_setting = argv[++i];
    else if (a == "--damped") damped_single = true;
    else {
      fmt::print(stderr,
                 "usage: work_precision [--out DIR] [--quick] [--no-scipy] [--methods a,b,...]\n"
                 "       work_precision --single METHOD SETTING [--damped]\n");
      return 2;
    }
  }
  if (!single_method.empty()) return run_single(single_method, single_setting, damped_single);
  auto wanted = [&](const std::string& m) { return methods.empty() || methods.find("," + m + ",") != std::string::npos; };
  fs::create_directories(out);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const double b = coupler_damping(0.02);
  const std::vector<std::pair<std::string, std::vector<std::string>>> scenes = {
      {"undamped", scene_overrides(false, b)}, {"damped", scene_overrides(true, b)}};

  std::vector<Result> all;
  std::string md;
  for (const auto& [scene_name, base] : scenes) {
    fmt::print("== {} ==\n", scene_name);
    IntegratorStats st;
    // Reference: dopri5 at two tight tolerances; their difference bounds the reference error.
    const std::string tight = "{type: dopri5, rtol: 1.0e-11, atol: 1.0e-17, atol_velocity: 1.0e-14}";
    const std::string tighter = "{type: dopri5, rtol: 1.0e-12, atol: 1.0e-18, atol_velocity: 1.0e-15}";
    const Samples ref1 = run_flexlink(base, tight, kSamples, st);
    const Samples ref = run_flexlink(base, tighter, kSamples, st);
    const double ref_err = relative_error(ref1, ref);
    IntegratorStats se;
    const Samples expo = run_flexlink(base, "{type: exponential_midpoint}", kSamples * 512, se);
    const double expo_err = relative_error(expo, ref);
    fmt::print("reference: dopri5 rtol 1e-12 ({} steps); rtol 1e-11 differs by {:.2e}; exponential_midpoint at "
               "153600 steps differs by {:.2e}\n",
               st.steps, ref_err, expo_err);
    md += fmt::format("\n### {} seed scene\n\nReference: dopri5 rtol 1e-12 ({} internal steps). Converged: "
                      "dopri5 rtol 1e-11 differs from it by {:.2e}, and the independent exponential_midpoint "
                      "at 153 600 steps by {:.2e} (max relative error over the samples).\n\n",
                      scene_name, st.steps, ref_err, expo_err);

    std::vector<Result> rs;
    auto add = [&](const std::string& method, const std::string& setting, const std::function<Samples(IntegratorStats&)>& f) {
      Result r{scene_name, method, setting};
      try {
        Samples x;
        r.cpu = timed([&] { x = f(st); });
        r.error = relative_error(x, ref);
        r.steps = st.steps, r.rejected = st.rejected;
      } catch (const Error& e) {
        r.failed = true;
        fmt::print("  {} {}: failed: {}\n", method, setting, e.what());
      }
      if (!r.failed) fmt::print("  {:<22} {:<18} cpu {:.4f} s  steps {:>8}  error {:.3e}\n", method, setting, r.cpu, r.steps, r.error);
      rs.push_back(r);
    };
    auto ladder = [&](const std::string& method, const std::string& yaml, std::vector<long> mults) {
      for (long m : mults) {
        if (quick && m > 64) continue;
        add(method, fmt::format("dt={:.3g}", 3.0 / (kSamples * m)),
            [&, m](IntegratorStats& s) { return run_flexlink(base, yaml, kSamples * m, s); });
      }
    };
    const std::map<std::string, std::vector<long>> mults = {
        {"newmark_average", {1, 4, 16, 64, 256}},    {"wilson_theta", {4, 16, 64, 256}},
        {"hht", {1, 4, 16, 64, 256}},                {"generalized_alpha", {1, 4, 16, 64, 256}},
        {"central_difference", {64, 128, 256}},      {"rk4", {48, 64, 128, 256}},
        {"exponential_midpoint", {1, 2, 4, 8, 16, 32, 64}},
        {"modal_exponential_2", {1, 2, 4, 8, 16, 32, 64}},
        {"modal_exponential_4", {1, 2, 3, 4, 6, 8, 12, 16}}};
    for (const auto& [label, yaml] : kIntegrators)
      if (wanted(label)) ladder(label, yaml, mults.at(label));
    if (wanted("dopri5"))
      for (double tol : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9}) {
        // Deflections are ~1e-5 m and velocities ~1e-3 m/s: absolute tolerances scaled to match.
        const std::string yaml = fmt::format("{{type: dopri5, rtol: {:g}, atol: {:g}, atol_velocity: {:g}}}", tol,
                                             tol * 1e-5, tol * 1e-3);
        add("dopri5", fmt::format("rtol={:g}", tol), [&](IntegratorStats& s) { return run_flexlink(base, yaml, kSamples, s); });
      }
    // CVODE: each configuration over its own tolerance ladder, so that the table's "best CVODE"
    // is the best of all four at every accuracy level.
    const std::vector<std::tuple<std::string, Peer, std::vector<double>>> peers = {
        {"cvode_bdf_dense", Peer::bdf_dense, {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9}},
        {"cvode_bdf_band", Peer::bdf_band, {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}},
        {"cvode_adams_dense", Peer::adams_dense, {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11}},
        {"cvode_adams_band", Peer::adams_band, {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11}}};
    for (const auto& [label, peer, tols] : peers) {
      if (!wanted(label)) continue;
      for (double tol : tols) {
        if (quick && tol < 1e-7) continue;
        add(label, fmt::format("rtol={:g}", tol),
            [&, peer, tol](IntegratorStats& s) { return run_cvode(base, tol, tol * 1e-5, tol * 1e-3, peer, s); });
      }
    }
    // SciPy's pure-Python right-hand side costs ~0.4 ms per call: two settings only (~4 min).
    if (scipy && wanted("scipy") && scene_name == "undamped" && scipy_available())
      for (auto [method, tol] : {std::pair{"RK45", 1e-4}, std::pair{"DOP853", 1e-7}}) {
        Result r{scene_name, std::string("scipy_") + method, fmt::format("rtol={:g}", tol)};
        try {
          const Samples x = run_scipy(method, tol, fs::temp_directory_path(), st, r.cpu);
          r.error = relative_error(x, ref);
          r.steps = st.steps;
          fmt::print("  {:<22} {:<18} cpu {:.4f} s  nfev {:>8}  error {:.3e}\n", r.method, r.setting, r.cpu, r.steps, r.error);
        } catch (const std::exception& e) {
          r.failed = true;
          fmt::print("  {} {}: failed: {}\n", r.method, r.setting, e.what());
        }
        rs.push_back(r);
      }

    // Table and Pareto front.
    md += "| method | setting | steps | rejected | CPU s | error |\n|---|---|---:|---:|---:|---:|\n";
    for (const auto& r : rs)
      md += r.failed ? fmt::format("| {} | {} | | | | failed |\n", r.method, r.setting)
                     : fmt::format("| {} | {} | {} | {} | {:.4f} | {:.2e} |\n", r.method, r.setting, r.steps, r.rejected,
                                   r.cpu, r.error);
    md += "\nFastest flexlink run and fastest CVODE run (any of its configurations) reaching each accuracy level:\n\n"
          "| error <= | best flexlink | setting | CPU s | best CVODE | CPU s | CVODE / flexlink |\n"
          "|---:|---|---|---:|---|---:|---:|\n";
    for (double level : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}) {
      if (level < 10 * ref_err) break;
      const Result *best = nullptr, *cv = nullptr;
      for (const auto& r : rs) {
        if (r.failed || r.error > level) continue;
        const bool cvode = r.method.rfind("cvode", 0) == 0, peer = cvode || r.method.rfind("scipy", 0) == 0;
        if (!peer && (!best || r.cpu < best->cpu)) best = &r;
        if (cvode && (!cv || r.cpu < cv->cpu)) cv = &r;
      }
      if (!best && !cv) continue;
      md += fmt::format("| {:.0e} | {} | {} | {} | {} | {} | {} |\n", level, best ? best->method : "none",
                        best ? best->setting : "", best ? fmt::format("{:.4f}", best->cpu) : "",
                        cv ? cv->method + " " + cv->setting : "none", cv ? fmt::format("{:.4f}", cv->cpu) : "",
                        best && cv ? fmt::format("{:.1f}", cv->cpu / best->cpu) : "");
    }
    md += fmt::format("\n![work-precision, {0}](bench/work_precision_{0}.svg)\n", scene_name);
    std::ofstream(out / ("work_precision_" + scene_name + ".svg"))
        << svg_plot(rs, "seed scene, " + scene_name + ": max relative error vs CPU time");
    all.insert(all.end(), rs.begin(), rs.end());
  }
  std::ofstream csv(out / "work_precision.csv");
  csv << "scene,method,setting,cpu_seconds,steps,rejected,error\n";
  for (const auto& r : all)
    csv << fmt::format("{},{},{},{:.6g},{},{},{}\n", r.scene, r.method, r.setting, r.cpu, r.steps, r.rejected,
                       r.failed ? std::string("failed") : fmt::format("{:.6e}", r.error));
  std::ofstream(out / "work_precision.md") << md;
  fmt::print("wrote {}\n", out.string());
  return 0;
}
