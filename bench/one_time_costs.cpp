// Where a short run's time goes: scene loading, model building, the integrator's start() (for
// modal_exponential the modal basis), the first step (for modal_exponential the propagators for
// the step size, computed once) and the following steps, and the whole simulate() call, on the
// seed scene. CPU time of the process (CLOCK_PROCESS_CPUTIME_ID), medians of 31 repetitions.
//   build/bench/one_time_costs [INTEGRATOR_YAML] [--undamped] [--steps N]
// default: {type: modal_exponential, order: 4}, damped (C = b K_e, b = 2.58e-4 s), 300 steps.
#include <fmt/format.h>

#include <algorithm>
#include <ctime>
#include <string>
#include <vector>

#include "analyses/Simulation.hpp"

using namespace flexlink;

namespace {

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median_us(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return 1e6 * v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string integrator = "{type: modal_exponential, order: 4}";
  bool damped = true;
  long steps = 300;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--undamped") damped = false;
    else if (a == "--steps" && i + 1 < argc) steps = std::stol(argv[++i]);
    else integrator = a;
  }
  const std::string seed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";
  std::vector<std::string> o = {"output={fields: [deflection]}", "time.steps=" + std::to_string(steps),
                                "integrator=" + integrator};
  if (damped) o.push_back("damping.rayleigh_stiffness=2.58e-4");
  std::vector<double> load, build, start, first, step, whole;
  for (int rep = 0; rep < 31; ++rep) {
    const double t0 = cpu_now();
    const Scene scene = load_scene(seed, o);
    const double t1 = cpu_now();
    Model m = build_model(scene);
    const double t2 = cpu_now();
    State st;
    st.u = Vector::Zero(m.system->size());
    st.v = st.u;
    m.system->set_time(0);
    m.integrator->start(*m.system, *m.solver, st, true);
    const double t3 = cpu_now();
    const double dt = scene.t_end / static_cast<double>(scene.steps);
    m.integrator->step(*m.system, *m.solver, dt, st);
    const double t4 = cpu_now();
    for (long k = 1; k < steps; ++k) m.integrator->step(*m.system, *m.solver, dt, st);
    const double t5 = cpu_now();
    Model m2 = build_model(scene);
    const double t6 = cpu_now();
    simulate(scene, m2, [](const State&, const RigidState&) {});
    const double t7 = cpu_now();
    load.push_back(t1 - t0), build.push_back(t2 - t1), start.push_back(t3 - t2), first.push_back(t4 - t3);
    step.push_back((t5 - t4) / static_cast<double>(steps - 1)), whole.push_back(t7 - t6);
  }
  fmt::print("{} {} steps, {}: load_scene {:.0f} us, build_model {:.0f} us, start {:.0f} us, first step {:.0f} us, "
             "later steps {:.2f} us each, simulate() {:.0f} us\n",
             integrator, steps, damped ? "damped" : "undamped", median_us(load), median_us(build), median_us(start),
             median_us(first), median_us(step), median_us(whole));
  return 0;
}
