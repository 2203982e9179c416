#include "analyses/Simulation.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iterator>

#include "analyses/Integrate.hpp"
#include "analyses/MotionWatch.hpp"
#include "analyses/SceneChecks.hpp"
#include "analyses/Stability.hpp"
#include "analyses/Warnings.hpp"
#include "core/Error.hpp"
#include "output/JsonText.hpp"
#include "output/OutputDirectory.hpp"
#include "output/Report.hpp"
#include "analyses/Accuracy.hpp"
#include "analyses/RunAccuracy.hpp"
#include "integrators/IntegratorRegistry.hpp"
#include "mechanisms/MechanismRegistry.hpp"
#include "model/HingeCoupling.hpp"

namespace flexlink {

namespace fs = std::filesystem;

std::unique_ptr<MechanismParts> build_mechanism(const Scene& scene) {
  const bool fe = scene.model.element == "hermite_fe";
  return mechanisms().make(scene.mechanism, fe ? "hermite_fe" : scene.model.form);
}

Model build_model(const Scene& scene) {
  Model m;
  const bool fe = scene.model.element == "hermite_fe";
  std::unique_ptr<MechanismParts> parts = build_mechanism(scene);
  check_start(*parts->mechanism, scene.mechanism);  // a linkage that cannot start is an error in the file
  int dofs = 0;
  for (const auto& e : parts->elements) dofs += e->dofs();
  if (dofs == 0) scene.mechanism.at("links").fail("every link is rigid: there is no elastic motion to compute");
  parts->mechanism->set_gravity(Eigen::Vector2d(scene.gravity[0], scene.gravity[1]));
  if (scene.mechanism.has("loads") || scene.mechanism.has("springs")) {  // loads/LoadSet.hpp
    RigidState start;
    parts->mechanism->evaluate(0.0, start);
    parts->mechanism->set_loads(read_load_set(scene.mechanism, parts->mechanism->load_bodies(), start.body));
  }
  m.mechanism = std::shared_ptr<const Mechanism>(std::move(parts->mechanism));
  if (fe) {  // finite-element links share their hinge translations (model/HingeCoupling.hpp)
    RigidState start;  // its chord frames decide which ends meeting a rigid member stay held
    m.mechanism->evaluate(0.0, start);
    DofMap map = couple_hinges(parts->elements, m.mechanism->topology(),
                               {.crank_clamped = scene.model.crank_root == "clamped", .lumped_mass = scene.model.mass == "lumped", .slots = {}, .start = &start,
                                .end_forces = rigid_end_forces(*m.mechanism)});
    m.system = std::make_unique<ElasticModel>(m.mechanism, std::move(parts->elements), std::move(map),
                                              scene.damping.mass, scene.damping.stiffness,
                                              scene.model.geometric_stiffness);
  } else {
    m.system = std::make_unique<ElasticModel>(m.mechanism, std::move(parts->elements), scene.damping.mass,
                                              scene.damping.stiffness, scene.model.geometric_stiffness);
  }
  m.integrator = scene.integrator ? integrators().make(integrators().parse(*scene.integrator)) : default_integrator(scene);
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
  const OutputSpec& o = scene.output;
  const MechanismTopology top = m.mechanism->topology();
  double columns = per_field * ((o.deflection ? 1 : 0) + (o.moment ? 1 : 0) + (o.stress ? 1 : 0) + (o.slope ? 1 : 0) +
                                      (o.axial ? 1 : 0) + (o.axial_stress ? 1 : 0) + (o.combined ? 2 : 0)) +
                         (o.hinges ? 2.0 * static_cast<double>(top.revolute.size() + top.slides.size()) : 0) +
                         (scene.output.reactions ? 2.0 * static_cast<double>(m.mechanism->hinge_names().size()) + 1 : 0);
  double load_columns = 0;  // loads.csv (output/Recorder: RecordRows::load_columns)
  if (const LoadSet* loads = m.mechanism->loads(); loads && scene.output.reactions) {
    load_columns = 5 + 2.0 * static_cast<double>(loads->springs().size());
    for (const ProcessLoad& l : loads->loads()) load_columns += l.torque ? 1 : 2;
  }
  columns += load_columns;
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

// The rigid-body loads of a step: a link mass of 1.7e308 gives an infinite drive torque and hinge
// forces, which must stop the run rather than reach reactions.csv or the report.
void check_rigid(const RigidState& r, long step) {
  bool finite = std::isfinite(r.drive_torque) && std::isfinite(r.drive_angle);
  for (const auto& f : r.hinge_force) finite = finite && f.allFinite();
  for (const auto& m : r.motion) finite = finite && std::isfinite(m.theta) && m.origin.allFinite();
  if (!finite)
    throw NumericalError(fmt::format("step {} (t = {}): the rigid-body loads (drive torque {}, hinge forces) are not "
                                     "finite; check the link masses and the drive speed for values out of range",
                                     step, r.t, r.drive_torque));
}

// The shortest text that reads back as exactly x; -0 as 0 (the report's time line).
std::string num(double x) { return fmt::format("{}", x == 0 ? 0.0 : x); }

// An estimated relative error as the report prints it (as the CLI's, analyses/Analysis.cpp).
std::string estimate_text(double e) { return std::isfinite(e) ? fmt::format("{:.2g}", e) : std::string("n/a"); }

// The extremes of one set as members of `l`: value, 1-based point and time per field.
void extremes_doc(ResultDoc& l, const ExtremeSet& x, const LinkExtremes& link) {
  l["max_abs_deflection"] = x.max_deflection;
  l["point"] = x.max_deflection_point;
  l["t"] = x.max_deflection_t;
  l["max_abs_deflection_estimated_error"] = x.max_deflection_estimated_error;
  if (link.has_moment) {
    l["max_abs_moment"] = x.max_moment;
    l["max_abs_moment_estimated_error"] = x.max_moment_estimated_error;
    l["moment_point"] = x.max_moment_point;
    l["moment_t"] = x.max_moment_t;
  }
  if (link.has_stress) {
    l["max_abs_stress"] = x.max_stress;
    l["max_abs_stress_estimated_error"] = x.max_stress_estimated_error;
    l["stress_point"] = x.max_stress_point;
    l["stress_t"] = x.max_stress_t;
  }
}

// A linkage heading for a toggle or lock-up: its joint forces grow without bound before the
// singular position itself, and the elastic solution explodes a few steps short of it. The motion
// ahead of the failing step (at most 100000 steps, as validate walks it) names the toggle instead;
// returns when it is clear.
void explain_breakdown(const Scene& scene, const Mechanism& mechanism, long step, const NumericalError& e) {
  const double dt = scene.dt();
  MotionWatch toggles(mechanism);
  RigidState r;
  const long end = std::min(scene.steps, step + 100000);
  try {
    for (long n = std::max(0L, step - 1); n <= end; ++n) {
      mechanism.evaluate(dt * static_cast<double>(n), r);
      toggles.observe(r);
    }
  } catch (const KinematicsError& k) {
    throw KinematicsError(fmt::format("{}; the elastic solution broke down on the way there ({})", k.what(), e.what()));
  }
}

}  // namespace

ResultDoc run_document(const RunSummary& r) {
  ResultDoc d = ResultDoc::object();
  d["scene"] = r.scene;
  d["mechanism"] = r.mechanism;
  d["integrator"] = r.integrator;
  d["solver"] = r.solver;
  d["dofs"] = r.dofs;
  d["steps"] = r.steps;
  d["dt"] = r.dt;
  d["t_end"] = r.t_end;
  d["integrator_steps"] = r.integrator_steps;
  d["rejected_steps"] = r.rejected_steps;
  d["recorded_steps"] = r.recorded;
  d["factorizations"] = r.factorizations;
  d["wall_seconds"] = std::stod(fmt::format("{:.6g}", r.wall_seconds));
  if (r.extremes_after) d["extremes_after"] = *r.extremes_after;
  if (r.accuracy) {  // analyses/RunAccuracy
    ResultDoc& a = d["accuracy"] = ResultDoc::object();
    a["target"] = r.accuracy->target;
    a["steps"] = r.accuracy->automatic ? "automatic" : "given";
    if (r.accuracy->automatic) a["first_guess_steps"] = r.accuracy->first_guess;
    std::vector<double> runs;
    for (const auto& [steps, peaks] : r.accuracy->runs) runs.push_back(static_cast<double>(steps));
    a["estimate_runs_steps"] = runs;
    a["scheme_order"] = r.accuracy->scheme.order;
    a["highest_first_omega"] = r.accuracy->omega_first;
    a["highest_first_omega_dt"] = r.accuracy->omega_first * r.dt;
    if (!r.accuracy->not_estimated.empty()) a["not_estimated"] = r.accuracy->not_estimated;
  }
  ResultDoc& links = d["links"] = ResultDoc::object();
  for (const LinkExtremes& x : r.links) {
    ResultDoc& l = links[x.name] = ResultDoc::object();
    if (x.rigid) {
      l["rigid"] = true;
      continue;
    }
    extremes_doc(l, x, x);
    if (x.has_settled) extremes_doc(l["settled"] = ResultDoc::object(), x.settled, x);
  }
  d["warnings"] = r.warnings;
  return d;
}

std::vector<std::string> run_warnings(const Scene& scene, Model& model, const std::vector<LinkExtremes>& links) {
  std::vector<std::string> w = input_warnings(scene);
  // A conditionally stable scheme past its stable step gets here only when the caller chose to
  // (run --force, or the API without require_stable_step): say so in the results; and a step too
  // coarse for a link's lowest frequency. The stability walk of require_stable_step is reused.
  for (const std::string& x : model_warnings(scene, model)) w.push_back(x);
  std::vector<LinkDeflection> deflections;
  for (int k = 0; k < model.system->element_count(); ++k)
    deflections.push_back({links[k].name, model.system->element(k).length(), links[k].max_deflection,
                           links[k].max_deflection_t, links[k].has_stress ? links[k].max_stress : 0.0,
                           links[k].max_stress_t});
  for (std::string& x : result_warnings(deflections)) w.push_back(std::move(x));
  return w;
}

void simulate(const Scene& scene, Model& model,
              const std::function<void(const State&, const RigidState&)>& visit) {
  if (scene.steps <= 0)  // time.steps: auto, which only `run` chooses (analyses/RunAccuracy)
    scene.root.at("time").fail("time.steps: auto (or no count) is chosen by `flexlink run`; give time.steps here");
  State s;
  const Eigen::Index n = model.system->size();
  s.t = 0;
  s.u = Vector::Zero(n);
  s.v = Vector::Zero(n);
  model.integrator->start(*model.system, *model.solver, s, scene.model.initial_acceleration == "consistent");
  StateCheck check_state(*model.system);
  MotionWatch toggles(*model.mechanism);  // toggle or lock-up between the steps, not only at them
  check_state(s, 0);
  check_rigid(model.system->rigid(), 0);
  toggles.observe(model.system->rigid());
  visit(s, model.system->rigid());
  long last = 0;
  try {
    integrate(*model.system, *model.integrator, *model.solver, s, 0.0, scene.t_end, scene.steps,
              [&](long step, const State& state) {
                last = step;
                check_state(state, step);
                check_rigid(model.system->rigid(), step);
                toggles.observe(model.system->rigid());
                visit(state, model.system->rigid());
              });
  } catch (const NumericalError& e) {
    explain_breakdown(scene, *model.mechanism, last, e);
    throw;
  }
}

RunSummary run_scene(const Scene& scene, const fs::path& out_dir, const std::function<void(long)>& on_step,
                     bool report) {
  Model model = build_model(scene);
  return run_scene(scene, model, out_dir, on_step, report);
}

namespace {
RunSummary run_accurately(const Scene& scene, Model& model, const fs::path& out_dir,
                          const std::function<void(long)>& on_step, bool report);
}

RunSummary run_scene(const Scene& scene, Model& model, const fs::path& out_dir,
                     const std::function<void(long)>& on_step, bool report) {
  if (model.accuracy) return run_accurately(scene, model, out_dir, on_step, report);
  // The accuracy's coarser runs (and, for an automatic count, the choice of the step) first.
  Scene chosen = scene;
  prepare_run_accuracy(chosen, model);
  return run_accurately(chosen, model, out_dir, on_step, report);
}

namespace {

RunSummary run_accurately(const Scene& scene, Model& model, const fs::path& out_dir,
                          const std::function<void(long)>& on_step, bool report) {
  if (scene.steps <= 0) throw InputError(scene.file, "time.steps: auto: the step was not chosen (prepare_run_accuracy)");
  const auto start = std::chrono::steady_clock::now();
  // Everything is written into a staging directory and published as one set at the end
  // (output/OutputDirectory): a failure anywhere leaves the previous run's files as they were.
  OutputDirectory dir(out_dir);
  Recorder recorder(scene, *model.system, dir.staging());
  std::unique_ptr<Report> html;
  if (report) html = std::make_unique<Report>(scene, *model.system, dir.staging());
  RunSummary r;
  r.scene = scene.file;
  r.mechanism = model.mechanism->describe();
  r.integrator = model.integrator->name();
  r.dofs = static_cast<int>(model.system->size());
  r.steps = scene.steps;
  r.t_end = scene.t_end;
  r.dt = scene.dt();
  // The warnings about the model are found before the run (kept in the model: run_warnings()
  // after the run reuses them), those about the results after it.
  model_warnings(scene, model);
  r.extremes_after = scene.output.extremes_after;
  long step = 0;
  RunPeakTracker peaks(scene, *model.system);  // for the estimated errors (analyses/RunAccuracy)
  const long factorizations_before = model.solver->factorizations();
  simulate(scene, model, [&](const State& s, const RigidState& rigid) {
    peaks.observe(s);
    recorder.observe(rigid.t, s.u);  // the extremes see every computed step
    if (recorded_step(step, scene.steps, scene.output.every)) {
      recorder.record(rigid, s.u);
      if (html) html->observe(rigid, s.u);
      ++r.recorded;
    }
    if (on_step) on_step(step);
    ++step;
  });
  recorder.commit();
  r.solver = model.solver->used_name();
  r.factorizations = model.solver->factorizations() - factorizations_before;  // of this run, not the estimate's
  r.integrator_steps = model.integrator->statistics().steps;
  r.rejected_steps = model.integrator->statistics().rejected;
  r.links = recorder.extremes();
  r.warnings = run_warnings(scene, model, r.links);
  apply_run_accuracy(scene, model, peaks.peaks(), r.links, r.warnings);
  r.accuracy = model.accuracy;
  OutputSet files(dir);
  for (const std::string& path : recorder.files())
    files.add({fs::path(path).filename().string(), static_cast<std::size_t>(fs::file_size(path)), r.recorded});
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (html) {
    std::vector<std::pair<std::string, std::string>> lines{
        {"scene", r.scene},
        {"mechanism", r.mechanism},
        {"DOFs", std::to_string(r.dofs)},
        {"time", fmt::format("{} s in {} steps (dt = {:.6g} s)", num(r.t_end), r.steps, r.dt)},
        {"integrator", r.integrator},
        {"solver", r.solver}};
    for (const auto& l : r.links)
      lines.emplace_back(l.name, l.rigid ? std::string("rigid")
                                         : fmt::format("max |v| = {:.4e} m (est. error {}) at point {} (t = {:.4g} s){}", l.max_deflection,
                                                       estimate_text(l.max_deflection_estimated_error),
                                                       l.max_deflection_point, l.max_deflection_t,
                                                       l.has_stress ? fmt::format(", max |stress| = {:.4g} MPa (est. error {}, t = {:.4g} s)",
                                                                                  l.max_stress * 1e-6,
                                                                                  estimate_text(l.max_stress_estimated_error), l.max_stress_t)
                                                                    : ""));
    html->commit(lines);
    files.add({"report.html", static_cast<std::size_t>(fs::file_size(dir.staging() / "report.html")), -1});
  }
  const std::vector<std::string> published = files.publish(run_document(r));
  for (const std::string& p : published) r.files.push_back((out_dir / fs::path(p).filename()).string());
  return r;
}

}  // namespace

}  // namespace flexlink
