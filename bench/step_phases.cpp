// Where one Newmark step of bench_scaling's load form goes at a given size: the step taken apart
// into its phases (the same calls and loops as integrators/Newmark.cpp, undamped), each timed on
// its own, ns per DOF of the thread's CPU time (a shared machine's wall time also counts waiting for
// a core), medians over R steps; then the integrator's own step() for comparison.
// For the time loop's memory traffic (docs/performance.md, "The time loop near the memory limit").
//   build/bench/step_phases [s = 35715 (n = 1e6)] [R = 15] [solver = banded]
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "analyses/Simulation.hpp"
#include "core/Scene.hpp"

using namespace flexlink;

namespace {

double now() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const long s = argc > 1 ? std::atol(argv[1]) : 35715;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 15;
  const std::string solver_type = argc > 3 ? argv[3] : "banded";
  if (s < 1 || reps < 1) {
    std::fprintf(stderr, "usage: step_phases [s >= 1] [R >= 1] [solver]\n");
    return 2;
  }
  // The scene of bench_scaling's newmark_step (load form, dt = 1e-6 s).
  const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml",
                                 {"model.form=load", "solver.type=" + solver_type, "time.steps=30000", "time.end=0.03",
                                  "output.fields=[deflection]", "output.every=30000",
                                  "mechanism.links.crank.mass_points=" + std::to_string(5 * s),
                                  "mechanism.links.coupler.mass_points=" + std::to_string(13 * s),
                                  "mechanism.links.rocker.mass_points=" + std::to_string(10 * s)});
  Model m = build_model(scene);
  ElasticModel& sys = *m.system;
  const Eigen::Index n = sys.size();
  const double dt = scene.dt();
  const double b = 0.25, g = 0.5;
  const double a0 = 1.0 / (b * dt * dt), a1 = 1.0 / (b * dt), a2 = 1.0 / (2 * b) - 1.0;
  const double c0 = g / (b * dt), c1 = 1.0 - g / b, c2 = dt * (1.0 - g / (2 * b));
  auto solver = m.solver->clone();
  SparseMatrix H = sys.pattern();
  solver->analyze(H);
  State st;
  st.u = Vector::Zero(n);
  st.v = st.u;
  st.a = st.u;
  Vector F, work, rhs(n), du;
  const char* names[] = {"set_time (kinematics, element update)", "assemble H", "factorize H", "load F",
                         "K u", "r = F - K u, w = a1 v + a2 a", "M w", "r += M w", "solve H du = r",
                         "u, v, a update", "sum of the phases", "Newmark::step() itself"};
  std::vector<std::vector<double>> t(12);
  double time = 0;
  for (int r = 0; r <= reps; ++r) {
    double t0 = now();
    std::vector<double> dts;
    auto lap = [&]() {
      const double t1 = now();
      dts.push_back(t1 - t0);
      t0 = t1;
    };
    time += dt;
    sys.set_time(time);
    lap();
    sys.assemble(a0, c0, 1.0, H);
    lap();
    solver->factorize(H);
    lap();
    sys.load(F);
    lap();
    sys.apply(0.0, 0.0, 1.0, st.u, work);
    lap();
    {
      double* rr = rhs.data();
      double* w = work.data();
      const double* v = st.v.data();
      const double* a = st.a.data();
      for (Eigen::Index i = 0; i < n; ++i) {
        rr[i] = F[i] - w[i];
        w[i] = a1 * v[i] + a2 * a[i];
      }
    }
    lap();
    sys.apply(1.0, 0.0, 0.0, work, du);
    lap();
    rhs += du;
    lap();
    solver->solve(rhs, du);
    lap();
    {
      double* u = st.u.data();
      double* vn = st.v.data();
      double* an = st.a.data();
      const double* d = du.data();
      for (Eigen::Index i = 0; i < n; ++i) {
        u[i] += d[i];
        const double next_a = a0 * d[i] - a1 * vn[i] - a2 * an[i];
        vn[i] = c0 * d[i] + c1 * vn[i] + c2 * an[i];
        an[i] = next_a;
      }
    }
    lap();
    if (r == 0) continue;  // first touch of the scratch vectors
    double sum = 0;
    for (std::size_t k = 0; k < dts.size(); ++k) t[k].push_back(dts[k]), sum += dts[k];
    t[10].push_back(sum);
  }
  // The integrator's own step, on its own state.
  State s2;
  s2.u = Vector::Zero(n);
  s2.v = s2.u;
  m.integrator->start(sys, *m.solver, s2, true);
  for (int r = 0; r <= reps; ++r) {
    const double t0 = now();
    m.integrator->step(sys, *m.solver, dt, s2);
    if (r > 0) t[11].push_back(now() - t0);
  }
  std::printf("n = %ld, %d steps, solver %s, c0 = %g, a1 = %g, c1 = %g, c2 = %g (median CPU ns per DOF)\n",
              static_cast<long>(n), reps, solver->used_name().c_str(), c0, a1, c1, c2);
  for (int k = 0; k < 12; ++k) std::printf("  %-40s %8.2f\n", names[k], median(t[k]) / static_cast<double>(n) * 1e9);
  return 0;
}
