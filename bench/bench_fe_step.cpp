// hermite_fe against lumped_fd per DOF and Newmark step on the seed four-bar at matched DOFs:
// input/vesal_fourbar_fe.yaml with its elements (4, 8, 6) scaled by s (coupled through the hinges)
// against input/vesal_fourbar.yaml with its mass points (5, 13, 10) scaled to the same DOF count,
// both with the scene's solver (auto), dt = 1e-6 s (the cost does not depend on dt). Timings of the
// two models alternate; medians of `reps` blocks of `steps` steps.
//   build/bench/bench_fe_step [s=64] [steps=200] [reps=7] [fe|fd|both]
// Under valgrind --tool=callgrind --collect-atstart=no, only the timed steps are counted
// (CALLGRIND_START/STOP_INSTRUMENTATION around them): instruction counts per DOF-step that do not
// depend on the machine's load.
#include <fmt/format.h>
#include <valgrind/callgrind.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "analyses/Simulation.hpp"
#include "core/Scene.hpp"

namespace {

using namespace flexlink;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Timed {
  Model model;
  State state;
  explicit Timed(const Scene& scene) : model(build_model(scene)) {
    state.u = Vector::Zero(model.system->size());
    state.v = state.u;
    model.integrator->start(*model.system, *model.solver, state, true);
  }
  double block(int steps) {  // seconds per step
    const auto t0 = Clock::now();
    CALLGRIND_START_INSTRUMENTATION;
    for (int i = 0; i < steps; ++i) model.integrator->step(*model.system, *model.solver, 1e-6, state);
    CALLGRIND_STOP_INSTRUMENTATION;
    return std::chrono::duration<double>(Clock::now() - t0).count() / steps;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int s = argc > 1 ? std::max(1, std::atoi(argv[1])) : 64;
  const int steps = argc > 2 ? std::max(1, std::atoi(argv[2])) : 200;
  const int reps = argc > 3 ? std::max(1, std::atoi(argv[3])) : 7;
  const std::string which = argc > 4 ? argv[4] : "both";
  const std::string fe_file = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml";
  const std::string fd_file = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";
  const Scene fe_scene = load_scene(fe_file, {fmt::format("mechanism.links.crank.elements={}", 4 * s),
                                              fmt::format("mechanism.links.coupler.elements={}", 8 * s),
                                              fmt::format("mechanism.links.rocker.elements={}", 6 * s)});
  Timed fe(fe_scene);
  // lumped_fd with about as many DOFs: (5, 13, 10) p points, 28 p DOFs.
  const long n_fe = fe.model.system->size();
  const int p = std::max(1, static_cast<int>(std::lround(static_cast<double>(n_fe) / 28.0)));
  const Scene fd_scene = load_scene(fd_file, {fmt::format("mechanism.links.crank.mass_points={}", 5 * p),
                                              fmt::format("mechanism.links.coupler.mass_points={}", 13 * p),
                                              fmt::format("mechanism.links.rocker.mass_points={}", 10 * p)});
  Timed fd(fd_scene);
  const long n_fd = fd.model.system->size();
  std::vector<double> a, b;
  for (int r = 0; r < reps; ++r) {
    if (which != "fd") a.push_back(fe.block(steps));
    if (which != "fe") b.push_back(fd.block(steps));
  }
  fmt::print("# hermite_fe s = {} ({} DOFs, solver {}) against lumped_fd ({} DOFs, solver {}), {} x {} steps\n", s, n_fe,
             fe.model.solver->used_name(), n_fd, fd.model.solver->used_name(), reps, steps);
  const double ns_fe = a.empty() ? 0.0 : 1e9 * median(a) / static_cast<double>(n_fe);
  const double ns_fd = b.empty() ? 0.0 : 1e9 * median(b) / static_cast<double>(n_fd);
  fmt::print("hermite_fe {:.1f} ns/DOF/step, lumped_fd {:.1f} ns/DOF/step, ratio {:.2f}\n", ns_fe, ns_fd,
             ns_fd > 0 ? ns_fe / ns_fd : 0.0);
}
