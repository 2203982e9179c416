// Finite-element links (hermite_fe, coupled, CHOLMOD) against the concentrated-mass links
// (lumped_fd, banded), in one run:
//  1. cost: ns per DOF per Newmark step on the seed four-bar, divisions scaled up to n ~ 1e5, the
//     median of 5 timings of `steps` steps each (factorization every step: K(t) changes);
//  2. accuracy per cost: the mid-span deflection peak of Simeon's slider-crank rod against each
//     model's own converged value, and the wall time per step, for k = 1..32 elements and
//     N = 5..641 mass points: the cheapest discretisation of each model that reaches a given error.
//   build/bench/fe_accuracy_cost [largest_n=100000]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analyses/Simulation.hpp"
#include "core/Scene.hpp"

namespace {

using namespace flexlink;
using Clock = std::chrono::steady_clock;

const std::string kSeedFe = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml";
const std::string kSeed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";
const std::string kSimeon = FLEXLINK_SOURCE_DIR "/input/slider_crank_simeon_fe.yaml";

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Median wall time of one Newmark step (s) and the DOF count.
std::pair<double, long> step_time(const Scene& scene, int steps) {
  Model m = build_model(scene);
  State st;
  st.u = Vector::Zero(m.system->size());
  st.v = st.u;
  m.integrator->start(*m.system, *m.solver, st, true);
  const double dt = 1e-6;  // cost does not depend on dt; keeps H well conditioned at every n
  std::vector<double> times;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = Clock::now();
    for (int i = 0; i < steps; ++i) m.integrator->step(*m.system, *m.solver, dt, st);
    times.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / steps);
  }
  return {median(times), static_cast<long>(m.system->size())};
}

struct Peak {
  double peak = 0, seconds_per_step = 0;
  long dofs = 0;
};
Peak midspan_peak(const Scene& scene) {
  Model m = build_model(scene);
  Peak p;
  p.dofs = static_cast<long>(m.system->size());
  Eigen::VectorXd local;
  StationOutput out;
  const auto t0 = Clock::now();
  simulate(scene, m, [&](const State& s, const RigidState&) {
    m.system->local_values(1, s.u, local);
    m.system->element(1).output(local, kDeflection, out);
    p.peak = std::max(p.peak, std::abs(out.deflection[out.deflection.size() / 2]));
  });
  p.seconds_per_step = std::chrono::duration<double>(Clock::now() - t0).count() / static_cast<double>(scene.steps);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const long largest = argc > 1 ? std::atol(argv[1]) : 100000;
  std::printf("# 1. cost per DOF per Newmark step, seed four-bar\n");
  std::printf("%-10s %-8s %10s %14s %s\n", "model", "scale", "n", "ns/DOF/step", "solver");
  for (long s : {1L, 4L, 16L, 64L, 256L, 1024L, 1852L}) {  // n up to 1e5
    const int steps = s <= 64 ? 200 : 20;
    // hermite_fe: (4, 8, 6) elements x s -> n = 54 s - 1 DOFs; lumped_fd: (5, 13, 10) x s -> 28 s.
    const Scene fe = load_scene(kSeedFe, {"solver.type=cholmod", "output.fields=[deflection]",
                                          "mechanism.links.crank.elements=" + std::to_string(4 * s),
                                          "mechanism.links.coupler.elements=" + std::to_string(8 * s),
                                          "mechanism.links.rocker.elements=" + std::to_string(6 * s)});
    const long sl = (54 * s) / 28;
    const Scene lf = load_scene(kSeed, {"solver.type=banded", "output.fields=[deflection]",
                                        "mechanism.links.crank.mass_points=" + std::to_string(5 * sl),
                                        "mechanism.links.coupler.mass_points=" + std::to_string(13 * sl),
                                        "mechanism.links.rocker.mass_points=" + std::to_string(10 * sl)});
    if (54 * s > largest) break;
    for (const auto& [name, scene] : {std::pair{"hermite_fe", &fe}, std::pair{"lumped_fd", &lf}}) {
      const auto [t, n] = step_time(*scene, steps);
      std::printf("%-10s %-8ld %10ld %14.1f %s\n", name, s, n, t * 1e9 / static_cast<double>(n),
                  name == std::string("hermite_fe") ? "cholmod" : "banded");
      std::fflush(stdout);
    }
  }

  std::printf("\n# 2. Simeon's rod: mid-span peak (m), error against the model's finest, time per step\n");
  std::vector<std::pair<int, Peak>> fe, lf;
  for (int k : {1, 2, 4, 8, 16, 32})
    fe.push_back({k, midspan_peak(load_scene(kSimeon, {"solver.type=cholmod", "mechanism.links.rod.elements=" + std::to_string(k)}))});
  for (int n : {5, 11, 21, 41, 81, 161, 321, 641})
    lf.push_back({n, midspan_peak(load_scene(kSimeon, {"model.element=lumped_fd", "solver.type=banded",
                                                       "mechanism.links.rod={length: 0.3, mass_points: " + std::to_string(n) + "}"}))});
  for (const auto* set : {&fe, &lf}) {
    const double ref = set->back().second.peak;
    for (const auto& [div, p] : *set)
      std::printf("%-10s %5d %6ld DOFs  peak %.9e  error %.3e  %.2f us/step\n", set == &fe ? "hermite_fe" : "lumped_fd",
                  div, p.dofs, p.peak, std::abs(p.peak - ref) / ref, p.seconds_per_step * 1e6);
  }
  std::printf("\nconverged peaks: hermite_fe %.9e, lumped_fd %.9e, ratio %.5f\n", fe.back().second.peak,
              lf.back().second.peak, fe.back().second.peak / lf.back().second.peak);
  return 0;
}
