// Cost of the steady state against the transient a user would otherwise run, in one run:
//   1. the seed four-bar (constant 20 rad/s, damped) at 200 steps per revolution: shoot() against a
//      5-revolution transient at the same step (medians of interleaved repetitions, ratio);
//   2. a 100-speed sweep of it (steady state and 36 frozen-frequency instants per speed), serially and
//      on every core;
//   3. one lightly damped link of N mass points (N = 500 .. 4000), generalized-alpha (rho_inf 0.8):
//      shoot() (matrix-free) against the transient from rest until the change per revolution is
//      below 1e-6 relative ("states agree" -1: the shooting found no steady state).
//   build/bench/bench_steady [--quick | --seed]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <numbers>
#include <thread>
#include <vector>

#include "analyses/FrozenModes.hpp"
#include "analyses/Integrate.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/SteadyState.hpp"
#include "integrators/IntegratorRegistry.hpp"

namespace {

using namespace flexlink;
using Clock = std::chrono::steady_clock;

std::string seed_scene(double omega, int coupler_points = 13, double rayleigh_mass = 30.0, double rayleigh_stiffness = 1e-5,
                       bool rigid_ends = false, const std::string& integrator = "{type: newmark, beta: 0.25, gamma: 0.5}") {
  const std::string ends = rigid_ends ? "{length: 0.3, mass: 0.118, rigid: true}" : "{length: 0.3, mass: 0.118, mass_points: 5}";
  const std::string rocker = rigid_ends ? "{length: 0.6, mass: 0.235, rigid: true}" : "{length: 0.6, mass: 0.235, mass_points: 10}";
  return fmt::format(R"(schema: 1
mechanism:
  type: four_bar
  ground_length: 0.7
  branch: open
  material: {{E: 200.0e9, density: 7800}}
  section: {{I: 2.0e-10, fibre_distance: 0.004}}
  links:
    crank:   {}
    coupler: {{length: 0.8, mass: 0.314, mass_points: {}}}
    rocker:  {}
  drive: {{law: constant_speed, theta0_deg: 30, omega: {}}}
model: {{form: load, initial_acceleration: consistent}}
damping: {{rayleigh_mass: {}, rayleigh_stiffness: {}}}
time: {{end: 1.0, steps: 200}}
integrator: {}
solver: {{type: auto}}
)", ends, coupler_points, rocker, omega, rayleigh_mass, rayleigh_stiffness, integrator);
}

std::string write(const std::string& text, const std::string& name) {
  const std::string path = "/tmp/flexlink_bench_steady_" + name + ".yaml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of the calling thread (s): on a machine shared with other jobs the wall time of a
// millisecond-long task depends on when the scheduler preempts it; its CPU time does not.
double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Propagator propagator(const Scene& scene, const Model& model) {
  const bool sym = model.system->symmetric();
  return {[&scene] { return integrators().make(integrators().parse(*scene.integrator)); },
          [&scene, sym] { return make_linear_solver(scene.solver, sym); }};
}

struct SpeedResult {
  double rho = 0, peak = 0, omega1_min = 0, omega1_max = 0;
};

SpeedResult one_speed(double omega, long steps) {
  const Scene scene = load_scene(write(seed_scene(omega), fmt::format("speed_{}", omega)));
  Model model = build_model(scene);
  ShootingOptions o;
  o.period = 2 * std::numbers::pi / omega;
  o.steps = steps;
  SpeedResult r;
  const SteadyState st = shoot(*model.system, propagator(scene, model), o, [&](long, const State& s) {
    r.peak = std::max(r.peak, s.u.cwiseAbs().maxCoeff());
  });
  r.rho = st.rho;
  r.omega1_min = 1e300;
  for (int k = 0; k < 36; ++k) {
    model.system->set_time(o.period * k / 36.0);
    ModesOptions mo;
    mo.count = 3;
    const auto modes = frozen_modes(*model.system, mo);
    r.omega1_min = std::min(r.omega1_min, modes[1].omega[0]);
    r.omega1_max = std::max(r.omega1_max, modes[1].omega[0]);
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const bool seed_only = argc > 1 && std::strcmp(argv[1], "--seed") == 0;
  const int reps = quick ? 5 : 21;
  const long steps = 200;
  const double omega = 20;
  const double T = 2 * std::numbers::pi / omega;

  // 1. steady state against a 5-revolution transient, interleaved.
  {
    const Scene scene = load_scene(write(seed_scene(omega), "seed"));
    Model model = build_model(scene);
    ShootingOptions o;
    o.period = T;
    o.steps = steps;
    std::vector<double> steady, transient, steady_cpu, transient_cpu;
    SteadyState st;
    for (int r = 0; r < reps; ++r) {
      auto t0 = Clock::now();
      double c0 = thread_cpu();
      st = shoot(*model.system, propagator(scene, model), o);
      steady.push_back(seconds_since(t0));
      steady_cpu.push_back(thread_cpu() - c0);
      t0 = Clock::now();
      c0 = thread_cpu();
      auto integrator = integrators().make(integrators().parse(*scene.integrator));
      auto solver = make_linear_solver(scene.solver, model.system->symmetric());
      State s;
      s.u = Vector::Zero(model.system->size());
      s.v = s.u;
      integrator->start(*model.system, *solver, s, true);
      integrate(*model.system, *integrator, *solver, s, 0.0, 5 * T, 5 * steps);
      transient.push_back(seconds_since(t0));
      transient_cpu.push_back(thread_cpu() - c0);
    }
    fmt::print("seed four-bar, {} DOFs, {} steps/rev, {} copies: steady {:.3f} ms, 5-rev transient {:.3f} ms, "
               "ratio steady/transient5 = {:.2f} (rho = {:.4f}, residual {:.1e}; medians of {})\n",
               model.system->size(), steps, st.copies, 1e3 * median(steady), 1e3 * median(transient),
               median(steady) / median(transient), st.rho, st.residual, reps);
    fmt::print("  thread CPU time: steady {:.3f} ms, 5-rev transient {:.3f} ms, ratio {:.2f} (medians of {})\n",
               1e3 * median(steady_cpu), 1e3 * median(transient_cpu), median(steady_cpu) / median(transient_cpu), reps);
  }

  // 2. a 100-speed sweep, serial and parallel.
  if (!seed_only) {
    const int speeds = 100;
    std::vector<double> w(speeds);
    for (int i = 0; i < speeds; ++i) w[i] = 5.0 + 55.0 * i / (speeds - 1);
    std::vector<SpeedResult> serial(speeds), parallel(speeds);
    auto t0 = Clock::now();
    for (int i = 0; i < speeds; ++i) serial[i] = one_speed(w[i], steps);
    const double ts = seconds_since(t0);
    const unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
    t0 = Clock::now();
    std::vector<std::thread> pool;
    for (unsigned j = 0; j < jobs; ++j)
      pool.emplace_back([&, j] {
        for (int i = static_cast<int>(j); i < speeds; i += static_cast<int>(jobs)) parallel[i] = one_speed(w[i], steps);
      });
    for (auto& t : pool) t.join();
    const double tp = seconds_since(t0);
    bool same = true;
    for (int i = 0; i < speeds; ++i)
      same = same && serial[i].rho == parallel[i].rho && serial[i].peak == parallel[i].peak &&
             serial[i].omega1_min == parallel[i].omega1_min;
    fmt::print("sweep of {} speeds (5..60 rad/s, steady + 36 frozen instants each): serial {:.2f} s, {} jobs {:.2f} s "
               "(speed-up {:.2f}), results identical: {}\n",
               speeds, ts, jobs, tp, ts / tp, same ? "yes" : "NO");
  }

  // 3. one long lightly damped link: matrix-free steady state against the settling transient.
  if (!seed_only)
  for (const int n : quick ? std::vector<int>{500, 2000} : std::vector<int>{500, 1000, 2000, 4000}) {
    const Scene scene = load_scene(write(seed_scene(omega, n, 0.5, 2e-7, true, "{type: generalized_alpha, rho_inf: 0.8}"), fmt::format("long_{}", n)));
    Model model = build_model(scene);
    ShootingOptions o;
    o.period = T;
    o.steps = steps;
    auto t0 = Clock::now();
    const SteadyState st = shoot(*model.system, propagator(scene, model), o);
    const double t_steady = seconds_since(t0);
    t0 = Clock::now();
    auto integrator = integrators().make(integrators().parse(*scene.integrator));
    auto solver = make_linear_solver(scene.solver, model.system->symmetric());
    State s;
    s.u = Vector::Zero(model.system->size());
    s.v = s.u;
    integrator->start(*model.system, *solver, s, true);
    int revs = 0;
    double change = 1;
    while (change > 1e-6 && revs < 2000) {
      const Vector before = s.u;
      integrate(*model.system, *integrator, *solver, s, revs * T, (revs + 1) * T, steps);
      change = (s.u - before).norm() / s.u.norm();
      ++revs;
    }
    const double t_transient = seconds_since(t0);
    const double agree = st.start.u.size() ? (s.u - st.start.u).norm() / st.start.u.norm() : -1.0;
    fmt::print("link N = {}: steady {:.3f} s ({} GMRES revolutions, rho = {:.6f}, residual {:.1e}), transient to "
               "1e-6/rev {:.3f} s ({} revolutions), ratio transient/steady = {:.1f}, states agree to {:.1e}\n",
               n, t_steady, st.krylov_iterations, st.rho, st.residual, t_transient, revs, t_transient / t_steady, agree);
    std::fflush(stdout);
  }
  return 0;
}
