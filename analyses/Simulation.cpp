#include "analyses/Simulation.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iterator>

#include "analyses/Integrate.hpp"
#include "core/Error.hpp"
#include "output/Report.hpp"
#include "integrators/IntegratorRegistry.hpp"
#include "integrators/Newmark.hpp"
#include "mechanisms/MechanismRegistry.hpp"

namespace flexlink {

namespace fs = std::filesystem;

Model build_model(const Scene& scene) {
  Model m;
  std::unique_ptr<MechanismParts> parts = mechanisms().make(scene.mechanism, scene.model.form);
  int dofs = 0;
  for (const auto& e : parts->elements) dofs += e->dofs();
  if (dofs == 0) scene.mechanism.at("links").fail("every link is rigid: there is no elastic motion to compute");
  m.mechanism = std::shared_ptr<const Mechanism>(std::move(parts->mechanism));
  m.system = std::make_unique<ElasticModel>(m.mechanism, std::move(parts->elements), scene.damping.mass,
                                            scene.damping.stiffness, scene.model.geometric_stiffness);
  m.integrator = scene.integrator ? integrators().make(*scene.integrator)
                                  : std::make_unique<Newmark>(0.25, 0.5);
  m.solver = make_linear_solver(scene.solver, m.system->symmetric());
  bool any_stress = false;
  for (int k = 0; k < m.system->element_count(); ++k) any_stress |= (m.system->element(k).output_fields() & kStress) != 0;
  if (scene.output.stress && !any_stress) {
    std::optional<SceneNode> at;
    if (auto o = scene.root.find("output")) at = o->find("fields");
    if (!at) at = scene.mechanism.find("section");
    const std::string msg = "stress output needs an outer-fibre distance, but no link's section gives it "
                            "(section.fibre_distance, or a circle/rectangle section)";
    if (at) at->fail(msg);
    throw InputError(scene.file, msg);
  }
  // The CSV files grow with recorded steps x DOFs (about 24 bytes a number): refuse a scene that
  // would fill a disk before it starts rather than after hours.
  const double rows = std::floor(static_cast<double>(scene.steps) / static_cast<double>(scene.output.every)) + 2;
  double per_field = 0;  // output stations of all links
  for (int k = 0; k < m.system->element_count(); ++k) per_field += m.system->element(k).station_count();
  const double columns = per_field * ((scene.output.deflection ? 1 : 0) + (scene.output.moment ? 1 : 0) +
                                      (scene.output.stress ? 1 : 0)) +
                         (scene.output.reactions ? 2.0 * static_cast<double>(m.mechanism->hinge_names().size()) + 1 : 0);
  const double bytes = rows * (columns + 1) * 24.0;
  if (bytes > kMaxOutputBytes) {
    const SceneNode time = scene.root.at("time");
    std::optional<SceneNode> every;
    if (auto o = scene.root.find("output")) every = o->find("every");
    const std::string msg = fmt::format(
        "the CSV output would be about {:.3g} GB ({:.0f} recorded steps x {:.0f} columns); the limit is {:.0f} GB: "
        "record fewer steps (output.every) or fewer fields (output.fields)",
        bytes * 1e-9, rows - 1, columns + 1, kMaxOutputBytes * 1e-9);
    (every ? *every : time.at("steps")).fail(msg);
  }
  return m;
}

namespace {

// Every link's deflection (through its output mapping) within its length, and v, a finite: a NaN
// fails every comparison. Elements without a deflection field are checked for finite DOF values.
class StateCheck {
 public:
  explicit StateCheck(const ElasticModel& model) : model_(model) {}
  void operator()(const State& s, long step) {
    auto not_finite = [&] {
      return NumericalError(fmt::format("step {} (t = {:.9g} s): the state is not finite; the integration "
                                        "broke down, nothing of this step was written",
                                        step, s.t));
    };
    if (!std::isfinite(s.v.sum() + s.a.sum())) throw not_finite();
    for (int k = 0; k < model_.element_count(); ++k) {
      const LinkElement& e = model_.element(k);
      if (e.dofs() == 0) continue;
      model_.local_values(k, s.u, local_);
      const bool has_deflection = (e.output_fields() & kDeflection) != 0;
      if (has_deflection) e.output(local_, kDeflection, out_);
      const Eigen::VectorXd& v = has_deflection ? out_.deflection : local_;
      bool bounded = true;
      for (Eigen::Index j = 0; j < v.size(); ++j) bounded &= has_deflection ? std::abs(v[j]) <= e.length() : std::isfinite(v[j]);
      if (bounded) continue;
      double worst = 0;
      for (Eigen::Index j = 0; j < v.size(); ++j) {
        if (!std::isfinite(v[j])) throw not_finite();
        worst = std::max(worst, std::abs(v[j]));
      }
      throw NumericalError(fmt::format(
          "step {} (t = {:.9g} s): the {}'s deflection {:.3g} m exceeds its length {:.3g} m; the "
          "solution is exploding (unstable step or a linkage near its limits)",
          step, s.t, e.name(), worst, e.length()));
    }
  }

 private:
  const ElasticModel& model_;
  Eigen::VectorXd local_;
  StationOutput out_;
};

// A JSON string literal's contents: quotes, backslashes and control characters escaped.
std::string json(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", static_cast<int>(c));
    else out += c;
  }
  return out;
}

void write_summary(const RunSummary& r, const fs::path& dir) {
  AtomicFile f(dir, "summary.json");
  auto out = std::back_inserter(f.buffer());
  fmt::format_to(out, "{{\n  \"scene\": \"{}\",\n  \"mechanism\": \"{}\",\n", json(r.scene), json(r.mechanism));
  fmt::format_to(out, "  \"integrator\": \"{}\",\n  \"solver\": \"{}\",\n", json(r.integrator), json(r.solver));
  fmt::format_to(out, "  \"dofs\": {},\n  \"steps\": {},\n  \"dt\": {:.17g},\n  \"t_end\": {:.17g},\n", r.dofs,
                 r.steps, r.dt, r.t_end);
  fmt::format_to(out, "  \"integrator_steps\": {},\n  \"rejected_steps\": {},\n", r.integrator_steps, r.rejected_steps);
  fmt::format_to(out, "  \"recorded_steps\": {},\n  \"factorizations\": {},\n  \"wall_seconds\": {:.6g},\n",
                 r.recorded, r.factorizations, r.wall_seconds);
  fmt::format_to(out, "  \"links\": {{");
  for (std::size_t k = 0; k < r.links.size(); ++k) {
    const LinkExtremes& x = r.links[k];
    if (x.rigid) {
      fmt::format_to(out, "{}\n    \"{}\": {{\"rigid\": true}}", k ? "," : "", x.name);
      continue;
    }
    fmt::format_to(out, "{}\n    \"{}\": {{\"max_abs_deflection\": {:.17g}, \"point\": {}, \"t\": {:.17g}",
                   k ? "," : "", x.name, x.max_deflection, x.max_deflection_point, x.max_deflection_t);
    if (x.has_moment) fmt::format_to(out, ", \"max_abs_moment\": {:.17g}", x.max_moment);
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
  StateCheck check_state(*model.system);
  check_state(s, 0);
  visit(s, model.system->rigid());
  integrate(*model.system, *model.integrator, *model.solver, s, 0.0, scene.t_end, scene.steps,
            [&](long step, const State& state) {
              check_state(state, step);
              visit(state, model.system->rigid());
            });
}

RunSummary run_scene(const Scene& scene, const fs::path& out_dir, const std::function<void(long)>& on_step,
                     bool report) {
  Model model = build_model(scene);
  return run_scene(scene, model, out_dir, on_step, report);
}

RunSummary run_scene(const Scene& scene, Model& model, const fs::path& out_dir,
                     const std::function<void(long)>& on_step, bool report) {
  const auto start = std::chrono::steady_clock::now();
  Recorder recorder(scene, *model.system, out_dir);
  std::unique_ptr<Report> html;
  if (report) html = std::make_unique<Report>(scene, *model.system, out_dir);
  RunSummary r;
  r.scene = scene.file;
  r.mechanism = model.mechanism->describe();
  r.integrator = model.integrator->name();
  r.dofs = static_cast<int>(model.system->size());
  r.steps = scene.steps;
  r.t_end = scene.t_end;
  r.dt = scene.dt();
  long step = 0;
  simulate(scene, model, [&](const State& s, const RigidState& rigid) {
    if (step % scene.output.every == 0 || step == scene.steps) {
      recorder.record(rigid, s.u);
      if (html) html->observe(rigid, s.u);
      ++r.recorded;
    }
    if (on_step) on_step(step);
    ++step;
  });
  recorder.commit();
  r.solver = model.solver->used_name();
  r.factorizations = model.solver->factorizations();
  r.integrator_steps = model.integrator->statistics().steps;
  r.rejected_steps = model.integrator->statistics().rejected;
  r.links = recorder.extremes();
  r.files = recorder.files();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (html) {
    std::vector<std::pair<std::string, std::string>> lines{
        {"scene", r.scene},
        {"mechanism", r.mechanism},
        {"DOFs", std::to_string(r.dofs)},
        {"time", fmt::format("{:.6g} s in {} steps (dt = {:.6g} s)", r.t_end, r.steps, r.dt)},
        {"integrator", r.integrator},
        {"solver", r.solver}};
    for (const auto& l : r.links)
      lines.emplace_back(l.name, fmt::format("max |v| = {:.4e} m at point {} (t = {:.4g} s){}", l.max_deflection,
                                             l.max_deflection_point, l.max_deflection_t,
                                             l.has_stress ? fmt::format(", max |stress| = {:.4g} MPa (t = {:.4g} s)",
                                                                        l.max_stress * 1e-6, l.max_stress_t)
                                                          : ""));
    html->commit(lines);
    r.files.push_back((out_dir / "report.html").string());
  }
  write_summary(r, out_dir);
  r.files.push_back((out_dir / "summary.json").string());
  return r;
}

}  // namespace flexlink
