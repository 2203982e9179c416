#include "core/Simulation.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iterator>

#include "core/Error.hpp"
#include "integrators/IntegratorRegistry.hpp"
#include "integrators/Newmark.hpp"
#include "mechanisms/MechanismRegistry.hpp"

namespace flexlink {

namespace fs = std::filesystem;

Model build_model(const Scene& scene) {
  Model m;
  m.mechanism = mechanisms().make(scene.mechanism, scene.model.form);
  m.system = std::make_unique<ElasticSystem>(*m.mechanism, scene.damping.mass, scene.damping.stiffness);
  m.integrator = scene.integrator ? integrators().make(*scene.integrator)
                                  : std::make_unique<Newmark>(0.25, 0.5);
  m.solver = make_linear_solver(scene.solver, m.system->symmetric());
  return m;
}

namespace {

void check_state(const State& s, long step, const Mechanism& mech) {
  if (!s.u.allFinite() || !s.v.allFinite() || !s.a.allFinite())
    throw NumericalError(fmt::format("step {} (t = {:.9g} s): the state is not finite; the integration "
                                     "broke down, nothing of this step was written",
                                     step, s.t));
  for (int k = 0; k < mech.link_count(); ++k) {
    const LinkElement& e = mech.element(k);
    const double worst = s.u.segment(mech.offset(k), e.dofs()).cwiseAbs().maxCoeff();
    if (worst > e.length())
      throw NumericalError(fmt::format(
          "step {} (t = {:.9g} s): the {}'s deflection {:.3g} m exceeds its length {:.3g} m; the "
          "solution is exploding (unstable step or a linkage near its limits)",
          step, s.t, e.name(), worst, e.length()));
  }
}

void write_summary(const RunSummary& r, const fs::path& dir) {
  AtomicFile f(dir, "summary.json");
  auto out = std::back_inserter(f.buffer());
  fmt::format_to(out, "{{\n  \"scene\": \"{}\",\n  \"mechanism\": \"{}\",\n", r.scene, r.mechanism);
  fmt::format_to(out, "  \"integrator\": \"{}\",\n  \"solver\": \"{}\",\n", r.integrator, r.solver);
  fmt::format_to(out, "  \"dofs\": {},\n  \"steps\": {},\n  \"dt\": {:.17g},\n  \"t_end\": {:.17g},\n", r.dofs,
                 r.steps, r.dt, r.t_end);
  fmt::format_to(out, "  \"integrator_steps\": {},\n  \"rejected_steps\": {},\n", r.integrator_steps, r.rejected_steps);
  fmt::format_to(out, "  \"recorded_steps\": {},\n  \"factorizations\": {},\n  \"wall_seconds\": {:.6g},\n",
                 r.recorded, r.factorizations, r.wall_seconds);
  fmt::format_to(out, "  \"links\": {{");
  for (std::size_t k = 0; k < r.links.size(); ++k) {
    const LinkExtremes& x = r.links[k];
    fmt::format_to(out, "{}\n    \"{}\": {{\"max_abs_deflection\": {:.17g}, \"point\": {}, \"t\": {:.17g}, ",
                   k ? "," : "", x.name, x.max_deflection, x.max_deflection_point, x.max_deflection_t);
    fmt::format_to(out, "\"max_abs_moment\": {:.17g}", x.max_moment);
    if (x.has_stress)
      fmt::format_to(out, ", \"max_abs_stress\": {:.17g}, \"stress_point\": {}, \"stress_t\": {:.17g}",
                     x.max_stress, x.max_stress_point, x.max_stress_t);
    fmt::format_to(out, "}}");
  }
  fmt::format_to(out, "\n  }}\n}}\n");
  f.commit();
}

}  // namespace

void simulate(const Scene& scene, Model& model,
              const std::function<void(const State&, const RigidState&)>& visit) {
  State s;
  const Eigen::Index n = model.system->size();
  s.t = 0;
  s.u = Vector::Zero(n);
  s.v = Vector::Zero(n);
  model.integrator->start(*model.system, *model.solver, s, scene.model.initial_acceleration == "consistent");
  check_state(s, 0, *model.mechanism);
  visit(s, model.system->rigid());
  const double dt = scene.t_end / static_cast<double>(scene.steps);
  for (long step = 1; step <= scene.steps; ++step) {
    model.integrator->step(*model.system, *model.solver, dt, s);
    s.t = scene.t_end * static_cast<double>(step) / static_cast<double>(scene.steps);  // no drift
    check_state(s, step, *model.mechanism);
    visit(s, model.system->rigid());
  }
}

RunSummary run_scene(const Scene& scene, const fs::path& out_dir, const std::function<void(long)>& on_step) {
  const auto start = std::chrono::steady_clock::now();
  Model model = build_model(scene);
  Recorder recorder(scene, *model.mechanism, out_dir);
  RunSummary r;
  r.scene = scene.file;
  r.mechanism = model.mechanism->describe();
  r.integrator = model.integrator->name();
  r.dofs = static_cast<int>(model.system->size());
  r.steps = scene.steps;
  r.t_end = scene.t_end;
  r.dt = scene.t_end / static_cast<double>(scene.steps);
  long step = 0;
  simulate(scene, model, [&](const State& s, const RigidState& rigid) {
    if (step % scene.output.every == 0 || step == scene.steps) {
      recorder.record(rigid, s.u);
      ++r.recorded;
    }
    if (on_step) on_step(step);
    ++step;
  });
  recorder.commit();
  r.solver = model.solver->name();
  r.factorizations = model.solver->factorizations();
  r.integrator_steps = model.integrator->statistics().steps;
  r.rejected_steps = model.integrator->statistics().rejected;
  r.links = recorder.extremes();
  r.files = recorder.files();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_summary(r, out_dir);
  r.files.push_back((out_dir / "summary.json").string());
  return r;
}

}  // namespace flexlink
