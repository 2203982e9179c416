// Cost per Newmark step against the number of mass points n, for each linear solver, with the
// seed's dense moment form (one dense LU of the whole system per step) as the baseline, in the
// same run. The seed scene's divisions (5, 13, 10) are scaled by s, so n = 28 s.
//   build/bench/bench_scaling --benchmark_counters_tabular=true
// Counter ns_per_dof_step = wall time of one step / n.
#include <benchmark/benchmark.h>

#include <string>

#include "core/Scene.hpp"
#include "analyses/Simulation.hpp"

namespace {

using namespace flexlink;

const std::string kSeed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";

void newmark_step(benchmark::State& state, const std::string& form, const std::string& solver) {
  const long s = state.range(0);
  // dt = 1e-6 s: with a0 M = 4 m / dt^2 dominating, H stays numerically positive definite up to
  // n = 1e6, where K_e alone (condition ~ N^4) is not; the cost per step does not depend on dt.
  const Scene scene = load_scene(kSeed, {"model.form=" + form, "solver.type=" + solver, "time.steps=30000", "time.end=0.03",
                                         "output.fields=[deflection]", "output.every=30000",  // nothing is written
                                         "mechanism.links.crank.mass_points=" + std::to_string(5 * s),
                                         "mechanism.links.coupler.mass_points=" + std::to_string(13 * s),
                                         "mechanism.links.rocker.mass_points=" + std::to_string(10 * s)});
  Model m = build_model(scene);
  State st;
  st.u = Vector::Zero(m.system->size());
  st.v = st.u;
  m.integrator->start(*m.system, *m.solver, st, true);
  const double dt = scene.dt();
  for (auto _ : state) {
    m.integrator->step(*m.system, *m.solver, dt, st);
    benchmark::DoNotOptimize(st.u.data());
    if (st.t > scene.t_end - dt) st.t = 0;  // stay inside the motion
  }
  const double n = static_cast<double>(m.system->size());
  state.counters["n"] = n;
  state.counters["ns_per_dof_step"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
  state.SetLabel(m.solver->used_name());
}

// s = n / 28: 28, 280 ... 1e6 mass points.
void sizes(benchmark::internal::Benchmark* b, long largest) {
  for (long s : {1L, 4L, 36L, 72L, 357L, 3572L, 35715L})
    if (s <= largest) b->Arg(s);
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK_CAPTURE(newmark_step, load_banded, "load", "banded")->Apply([](auto* b) { sizes(b, 35715); });
BENCHMARK_CAPTURE(newmark_step, load_cholmod, "load", "cholmod")->Apply([](auto* b) { sizes(b, 35715); });
BENCHMARK_CAPTURE(newmark_step, load_umfpack, "load", "umfpack")->Apply([](auto* b) { sizes(b, 35715); });
BENCHMARK_CAPTURE(newmark_step, load_sparse_lu, "load", "sparse_lu")->Apply([](auto* b) { sizes(b, 3572); });
BENCHMARK_CAPTURE(newmark_step, load_dense, "load", "dense")->Apply([](auto* b) { sizes(b, 72); });
// The moment form is capped at 2000 points per link (dense blocks: docs/cli.md).
BENCHMARK_CAPTURE(newmark_step, moment_banded, "moment", "banded")->Apply([](auto* b) { sizes(b, 72); });
BENCHMARK_CAPTURE(newmark_step, seed_dense_moment_form, "moment", "dense")->Apply([](auto* b) { sizes(b, 72); });

BENCHMARK_MAIN();
