// Cost per Newmark step against the number of mass points n, for each linear solver, with the
// seed's dense moment form (one dense LU of the whole system per step) as the baseline, in the
// same run. The seed scene's divisions (5, 13, 10) are scaled by s, so n = 28 s. Every benchmark
// runs for at least 1 s (MinTime), so that at n = 1e6 the first-touch page faults of the first
// step are amortised over 10 or more steps; the setup (scene, model, start()) is outside the timing.
// seed_step: the cost of one step of each scheme on the seed scene itself (dt = 0.01 s), damped
// (C = b K_e, b = 2.58e-4 s) and undamped, for the per-step comparison with Newmark.
//   build/bench/bench_scaling --benchmark_counters_tabular=true
//   build/bench/bench_scaling --quick     # one small size (s = 10, n = 280) per variant, 0.02 s each
// Counter ns_per_dof_step = CPU time of one step / n.
// A case whose model cannot be built or whose step throws (a solver refusing H, say) is reported as
// that case's error and the others run; the program then lists the failed cases on stderr and
// exits 1 (ctest runs the quick form: bench.scaling_quick).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "core/Scene.hpp"
#include "analyses/Simulation.hpp"

namespace {

using namespace flexlink;

const std::string kSeed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";

std::vector<std::string> failures;  // "case: error", for the summary at the end

// Reports the case as failed (Google Benchmark prints the message in its row) and remembers it.
void fail(benchmark::State& state, const std::string& name, const std::exception& e) {
  state.SkipWithError(e.what());
  failures.push_back(name + ": " + e.what());
}

void newmark_step(benchmark::State& state, const std::string& variant, const std::string& form,
                  const std::string& solver) {
  const long s = state.range(0);
  const std::string name = "newmark_step/" + variant + "/" + std::to_string(s);
  // dt = 1e-6 s: with a0 M = 4 m / dt^2 dominating, H stays numerically positive definite up to
  // n = 1e6, where K_e alone (condition ~ N^4) is not; the cost per step does not depend on dt.
  Model m;
  State st;
  double dt = 0, t_end = 0;
  try {
    const Scene scene = load_scene(kSeed, {"model.form=" + form, "solver.type=" + solver, "time.steps=30000", "time.end=0.03",
                                           "output.fields=[deflection]", "output.every=30000",  // nothing is written
                                           "mechanism.links.crank.mass_points=" + std::to_string(5 * s),
                                           "mechanism.links.coupler.mass_points=" + std::to_string(13 * s),
                                           "mechanism.links.rocker.mass_points=" + std::to_string(10 * s)});
    m = build_model(scene);
    st.u = Vector::Zero(m.system->size());
    st.v = st.u;
    m.integrator->start(*m.system, *m.solver, st, true);
    dt = scene.dt();
    t_end = scene.t_end;
  } catch (const std::exception& e) {
    fail(state, name, e);
    return;
  }
  for (auto _ : state) {
    try {
      m.integrator->step(*m.system, *m.solver, dt, st);
    } catch (const std::exception& e) {
      fail(state, name, e);
      break;
    }
    benchmark::DoNotOptimize(st.u.data());
    if (st.t > t_end - dt) st.t = 0;  // stay inside the motion
  }
  const double n = static_cast<double>(m.system->size());
  state.counters["n"] = n;
  state.counters["ns_per_dof_step"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
  state.SetLabel(m.solver->used_name());
}

// s = n / 28: 28, 280 ... 1e6 mass points; the quick form one size, s = 10 (n = 280).
bool quick = false;
void sizes(benchmark::internal::Benchmark* b, long largest) {
  if (quick) {
    b->Arg(10)->Unit(benchmark::kMicrosecond)->MinTime(0.02);
    return;
  }
  for (long s : {1L, 4L, 36L, 72L, 357L, 3572L, 35715L})
    if (s <= largest) b->Arg(s);
  b->Unit(benchmark::kMicrosecond)->MinTime(1.0);
}

void seed_step(benchmark::State& state, const std::string& name, const std::string& integrator, bool damped) {
  std::vector<std::string> o = {"integrator=" + integrator, "time.steps=300", "output.fields=[deflection]",
                                "output.every=300"};
  if (damped) o.push_back("damping.rayleigh_stiffness=2.58e-4");
  Model m;
  State st;
  double dt = 0, t_end = 0;
  try {
    const Scene scene = load_scene(kSeed, o);
    m = build_model(scene);
    st.u = Vector::Zero(m.system->size());
    st.v = st.u;
    m.integrator->start(*m.system, *m.solver, st, true);
    dt = scene.t_end / static_cast<double>(scene.steps);
    t_end = scene.t_end;
  } catch (const std::exception& e) {
    fail(state, name, e);
    return;
  }
  for (auto _ : state) {
    try {
      m.integrator->step(*m.system, *m.solver, dt, st);
      benchmark::DoNotOptimize(st.u.data());
      if (st.t > t_end - dt) {  // stay inside the motion: restart (outside the timing)
        state.PauseTiming();
        st.t = 0;
        st.u.setZero();
        st.v.setZero();
        m.integrator->start(*m.system, *m.solver, st, true);
        state.ResumeTiming();
      }
    } catch (const std::exception& e) {
      fail(state, name, e);
      break;
    }
  }
  state.SetLabel(m.integrator->name());
}

void register_all() {
  auto newmark = [](const char* name, const char* form, const char* solver, long largest) {
    sizes(benchmark::RegisterBenchmark((std::string("newmark_step/") + name).c_str(),
                                       [name, form, solver](benchmark::State& s) { newmark_step(s, name, form, solver); }),
          largest);
  };
  newmark("load_banded", "load", "banded", 35715);
  newmark("load_cholmod", "load", "cholmod", 35715);
  newmark("load_umfpack", "load", "umfpack", 35715);
  newmark("load_sparse_lu", "load", "sparse_lu", 3572);
  newmark("load_dense", "load", "dense", 72);
  // The moment form is capped at 2000 points per link (dense blocks: docs/cli.md).
  newmark("moment_banded", "moment", "banded", 72);
  newmark("seed_dense_moment_form", "moment", "dense", 72);

  auto seed = [](const char* name, const char* integrator, bool damped) {
    benchmark::RegisterBenchmark((std::string("seed_step/") + name).c_str(),
                                 [name, integrator, damped](benchmark::State& s) {
                                   seed_step(s, std::string("seed_step/") + name, integrator, damped);
                                 })
        ->MinTime(quick ? 0.02 : 1.0);
  };
  seed("newmark_undamped", "{type: newmark}", false);
  seed("modal_exponential_2_undamped", "{type: modal_exponential}", false);
  seed("modal_exponential_4_undamped", "{type: modal_exponential, order: 4}", false);
  seed("exponential_midpoint_undamped", "{type: exponential_midpoint}", false);
  seed("newmark_damped", "{type: newmark}", true);
  seed("modal_exponential_2_damped", "{type: modal_exponential}", true);
  seed("modal_exponential_4_damped", "{type: modal_exponential, order: 4}", true);
  seed("exponential_midpoint_damped", "{type: exponential_midpoint}", true);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::string(argv[i]) == "--quick")
      quick = true;
    else
      args.push_back(argv[i]);
  }
  int count = static_cast<int>(args.size());
  register_all();
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (failures.empty()) return 0;
  std::fprintf(stderr, "bench_scaling: %zu case(s) failed:\n", failures.size());
  for (const std::string& f : failures) std::fprintf(stderr, "  %s\n", f.c_str());
  return 1;
}
