// The general linkage against the closed-form four-bar, and its cost against the number of loops.
//   build/bench/bench_linkage [repetitions]
// 1. Whole runs (build, every step, CSV and summary written) of the dedicated scenes and their
//    `type: linkage` rewrites (input/linkage_*.yaml): the seed four-bar at 30 and 3000 steps, the
//    Ellenbroek slider-crank, the quick-return; alternated in one run: medians and the ratio.
// 2. Per-step cost against the number of loops: L four-bar loops (1..50) hung on one crank (the
//    seed's coupler and rocker, their ground pivots spread around the crank pivot), every link
//    flexible with 5 mass points; the rigid kinematics (Newton continuation, velocities,
//    accelerations, reactions) with the dense and the sparse Jacobian factor side by side, the
//    mechanism's evaluation as built and a whole Newmark step, medians over repeated blocks.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "analyses/Simulation.hpp"
#include "core/Scene.hpp"
#include "mechanisms/Linkage.hpp"

namespace {

using namespace flexlink;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double whole_run(const std::string& file, const std::string& steps, const std::filesystem::path& out) {
  const auto t0 = Clock::now();
  const Scene scene = load_scene(file, {"time.steps=" + steps});
  run_scene(scene, out);
  return seconds_since(t0);
}

// L four-bar loops on one crank O -> A: loop k has a coupler A -> B_k and a rocker P_k -> B_k, P_k
// the seed's O2 turned by 2 pi k / L about O.
std::string fan_scene(int loops) {
  const double pi = std::numbers::pi, th0 = 30 * pi / 180, r = 0.3, l2 = 0.8, l3 = 0.6, g = 0.7;
  std::string points = "    O: [0, 0]\n", links = "    crank: {points: [O, A], length: 0.3, mass_points: 5}\n";
  std::string joints = "    O: {type: revolute, links: [ground, crank]}\n";
  const double ax = r * std::cos(th0), ay = r * std::sin(th0);
  points += fmt::format("    A: [{}, {}]\n", ax, ay);
  for (int k = 0; k < loops; ++k) {
    const double beta = 2 * pi * k / loops;
    const double px = g * std::cos(beta), py = g * std::sin(beta);
    // B on the open branch of the loop turned by beta.
    const double dx = px - ax, dy = py - ay, d = std::hypot(dx, dy);
    const double phi = std::acos((l2 * l2 + d * d - l3 * l3) / (2 * l2 * d));
    const double th2 = std::atan2(dy, dx) + phi;
    points += fmt::format("    P{0}: [{1}, {2}]\n    B{0}: [{3}, {4}]\n", k, px, py, ax + l2 * std::cos(th2), ay + l2 * std::sin(th2));
    links += fmt::format("    coupler{0}: {{points: [A, B{0}], length: 0.8, mass_points: 5}}\n"
                         "    rocker{0}: {{points: [P{0}, B{0}], length: 0.6, mass_points: 5}}\n", k);
    joints += fmt::format("    A{0}: {{type: revolute, links: [crank, coupler{0}], at: A}}\n"
                          "    B{0}: {{type: revolute, links: [coupler{0}, rocker{0}]}}\n"
                          "    P{0}: {{type: revolute, links: [ground, rocker{0}]}}\n", k);
  }
  return "schema: 1\nmechanism:\n  type: linkage\n  material: {E: 200.0e9, density: 7800}\n"
         "  section: {I: 2.0e-10, area: 5.0e-5, fibre_distance: 0.004}\n  points:\n" + points + "  links:\n" + links +
         "  joints:\n" + joints + "  driven_joint: O\n  drive: {theta0_deg: 30, omega0: 0.1, alpha: 0.85}\n"
         "time: {end: 3.0, steps: 3000}\noutput: {fields: [deflection], every: 3000}\n";
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const auto tmp = std::filesystem::temp_directory_path() / fmt::format("bench_linkage_{}", ::getpid());
  std::filesystem::create_directories(tmp);
  const std::string four_bar = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";
  const std::string linkage = FLEXLINK_SOURCE_DIR "/input/linkage_vesal_fourbar.yaml";

  fmt::print("# whole run (load, build, run, CSV + summary), dedicated class vs type: linkage, {} alternated "
             "repetitions, medians\n", reps);
  fmt::print("{:<34} {:>12} {:>12} {:>8}\n", "scene", "dedicated_ms", "linkage_ms", "ratio");
  struct Pair {
    std::string label, dedicated, general, steps;
  };
  const std::string in = FLEXLINK_SOURCE_DIR "/input/";
  const Pair pairs[] = {{"seed four-bar, 30 steps", four_bar, linkage, "30"},
                        {"seed four-bar, 3000 steps", four_bar, linkage, "3000"},
                        {"Ellenbroek slider-crank, 2160 steps", in + "slider_crank_ellenbroek.yaml",
                         in + "linkage_slider_crank_ellenbroek.yaml", "2160"},
                        {"quick-return, 15000 steps", in + "quick_return_shaper.yaml",
                         in + "linkage_quick_return_shaper.yaml", "15000"}};
  for (const Pair& p : pairs) {
    std::vector<double> a, b;
    whole_run(p.dedicated, p.steps, tmp / "warm_a"), whole_run(p.general, p.steps, tmp / "warm_b");
    for (int r = 0; r < reps; ++r) {
      a.push_back(whole_run(p.dedicated, p.steps, tmp / "a"));
      b.push_back(whole_run(p.general, p.steps, tmp / "b"));
    }
    fmt::print("{:<34} {:>12.3f} {:>12.3f} {:>8.3f}\n", p.label, 1e3 * median(a), 1e3 * median(b), median(b) / median(a));
  }

  fmt::print("\n# L four-bar loops on one crank: per-step cost (median of {} blocks of steps)\n", reps);
  fmt::print("# kinematics_us: LinkageKinematics::pose + reactions at the run's instants, the dense LU and the\n"
             "# sparse KLU factor side by side (same spec, same instants); evaluate_us / newmark_step_us: the\n"
             "# model as built (automatic: dense up to {} rows); per_loop_us: sparse kinematics / L\n",
             kDenseJacobianRows);
  fmt::print("{:>5} {:>7} {:>6} {:>6} {:>12} {:>12} {:>12} {:>13} {:>16}\n", "loops", "bodies", "rows", "dofs",
             "dense_us", "sparse_us", "per_loop_us", "evaluate_us", "newmark_step_us");
  for (int loops : {1, 2, 3, 5, 10, 15, 20, 50}) {
    const auto file = tmp / fmt::format("fan_{}.yaml", loops);
    std::ofstream(file) << fan_scene(loops);
    const Scene scene = load_scene(file.string());
    Model m = build_model(scene);
    const double dt = scene.t_end / static_cast<double>(scene.steps);
    const int block = std::max(30, 300 / loops);  // steps per timed block
    const auto& linkage = dynamic_cast<const Linkage&>(*m.mechanism);
    const DriveLaw& drive = m.mechanism->drive();
    const LinkageKinematics dense(linkage.kinematics().spec(), drive.at(0.0), 0.0, JacobianKind::dense);
    const LinkageKinematics sparse(linkage.kinematics().spec(), drive.at(0.0), 0.0, JacobianKind::sparse);
    std::vector<double> kd, ks, eval, step;
    long nd = 0, ns = 0;
    auto kin = [&](const LinkageKinematics& k, long& n, std::vector<double>& out) {
      auto t0 = Clock::now();
      double sink = 0;
      for (int i = 0; i < block; ++i, ++n) {
        const double t = dt * static_cast<double>(n % scene.steps);
        const LinkagePose p = k.pose(drive.at(t), t);
        sink += k.reactions(p).drive_torque;
      }
      out.push_back(seconds_since(t0) / block);
      return sink;
    };
    for (int r = 0; r < reps; ++r) kin(dense, nd, kd), kin(sparse, ns, ks);
    RigidState rs;
    long n = 0;
    for (int r = 0; r < reps; ++r) {
      auto t0 = Clock::now();
      for (int i = 0; i < block; ++i, ++n) m.mechanism->evaluate(dt * static_cast<double>(n % scene.steps), rs);
      eval.push_back(seconds_since(t0) / block);
    }
    State st;
    st.u = Vector::Zero(m.system->size());
    st.v = st.u;
    m.integrator->start(*m.system, *m.solver, st, true);
    for (int r = 0; r < reps; ++r) {
      auto t0 = Clock::now();
      for (int i = 0; i < block; ++i) m.integrator->step(*m.system, *m.solver, dt, st);
      step.push_back(seconds_since(t0) / block);
    }
    fmt::print("{:>5} {:>7} {:>6} {:>6} {:>12.2f} {:>12.2f} {:>12.2f} {:>13.2f} {:>16.2f}\n", loops, 1 + 2 * loops,
               3 * (1 + 2 * loops), m.system->size(), 1e6 * median(kd), 1e6 * median(ks), 1e6 * median(ks) / loops,
               1e6 * median(eval), 1e6 * median(step));
  }
  std::filesystem::remove_all(tmp);
}
