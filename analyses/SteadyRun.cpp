#include "analyses/SteadyRun.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <optional>
#include <thread>

#include "analyses/CycleChecks.hpp"
#include "analyses/Accuracy.hpp"
#include "analyses/HighestFrequency.hpp"
#include "analyses/LowestModes.hpp"
#include "analyses/RoundingGuard.hpp"
#include "core/Error.hpp"
#include "output/CsvField.hpp"
#include "output/JsonText.hpp"
#include "integrators/IntegratorRegistry.hpp"
#include "integrators/Newmark.hpp"
#include "output/OutputDirectory.hpp"
#include "output/Recorder.hpp"

namespace flexlink {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;

// A JSON number (the shortest text that reads back exactly, no -0), or null for a value that is
// not finite (never NaN or Inf in an output).
std::string num(double x) { return std::isfinite(x) ? fmt::format("{}", x == 0 ? 0.0 : x) : "null"; }
// A CSV field in the same text: empty for a value that is not finite.
std::string csv(double x) { return std::isfinite(x) ? fmt::format("{}", x == 0 ? 0.0 : x) : ""; }

// No cycle, so no peak (a resonant speed, or a sweep's speed whose cycle does not close): NaN, written
// null in JSON and empty in CSV; the stations 0 (null).
void no_peaks(std::vector<LinkCycle>& links) {
  for (LinkCycle& l : links) {
    l.peak_deflection = l.peak_stress = l.peak_deflection_deg = l.peak_stress_deg = std::numeric_limits<double>::quiet_NaN();
    l.peak_deflection_point = l.peak_stress_point = 0;
  }
}

// A 1-based station, or null when there is no peak.
std::string point(int p) { return p > 0 ? std::to_string(p) : "null"; }

// The scene's scheme with a call before every step (CycleOptions::between_steps): the steps and
// their statistics are the scheme's own.
class WatchedIntegrator final : public Integrator {
 public:
  WatchedIntegrator(std::unique_ptr<Integrator> inner, std::function<void()> before)
      : inner_(std::move(inner)), before_(std::move(before)) {}
  std::string name() const override { return inner_->name(); }
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) override {
    inner_->start(sys, solver, s, consistent);
    stats_ = inner_->statistics();
  }
  void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) override {
    before_();
    inner_->step(sys, solver, dt, s);
    stats_ = inner_->statistics();
  }
  double stability_limit() const override { return inner_->stability_limit(); }

 private:
  std::unique_ptr<Integrator> inner_;
  std::function<void()> before_;
};

Propagator propagator_for(const Scene& scene, const Model& model, const CycleOptions& o) {
  const LinearSolver* prototype = model.solver.get();
  // The steady state's own scheme, chosen from the scene's physics (analyses/Accuracy), not its
  // transient scheme; consistent steps decided from it, the same with or without the wrapper.
  auto scheme = [&scene]() -> std::unique_ptr<Integrator> { return make_floquet_integrator(scene); };
  const bool consistent = floquet_scheme(scene).consistent;
  return {[scheme, before = o.between_steps]() -> std::unique_ptr<Integrator> {
            std::unique_ptr<Integrator> inner = scheme();
            if (!before) return inner;
            return std::make_unique<WatchedIntegrator>(std::move(inner), before);
          },
          [prototype] { return prototype->clone(); }, consistent};
}

std::vector<LinkCycle> link_list(const ElasticModel& m) {
  std::vector<LinkCycle> links;
  for (int k = 0; k < m.element_count(); ++k) {
    LinkCycle l;
    l.name = m.element(k).name();
    l.rigid = m.element(k).dofs() == 0;
    l.has_stress = !l.rigid && (m.element(k).output_fields() & kStress) && m.element(k).stress_per_moment() > 0;
    links.push_back(std::move(l));
  }
  return links;
}

void fill_floquet(const ElasticModel& m, const SteadyState& st, CycleSummary& s) {
  s.rho = st.rho;
  s.verdict = to_string(st.verdict);
  s.residual = st.residual;
  s.copies = st.copies;
  s.krylov_iterations = st.krylov_iterations;
  // Every link of a block (several when finite-element links share hinges) gets the block's verdict.
  for (const BlockFloquet& b : st.blocks)
    for (int k : m.elements_in(b.block.offset, b.block.size)) {
      s.links[k].rho = b.rho;
      s.links[k].verdict = to_string(b.verdict);
    }
}

struct FileEntry {
  std::string name;
  std::size_t bytes = 0;
  long rows = -1;  // data rows of a CSV file; -1: not a table
};

// "files": every other file of the set with its bytes (and rows), as run's summary lists them.
void write_file_list(fmt::memory_buffer& b, const std::vector<FileEntry>& files) {
  auto out = std::back_inserter(b);
  fmt::format_to(out, "  \"files\": [");
  for (std::size_t i = 0; i < files.size(); ++i) {
    fmt::format_to(out, "{}\n    {{\"name\": \"{}\", \"bytes\": {}", i ? "," : "", json_escape(files[i].name),
                   files[i].bytes);
    if (files[i].rows >= 0) fmt::format_to(out, ", \"rows\": {}", files[i].rows);
    fmt::format_to(out, "}}");
  }
  fmt::format_to(out, "{}]\n}}\n", files.empty() ? "" : "\n  ");
}

// Publishes the staged set (summary.json last) and returns the paths as they are in out_dir.
std::vector<std::string> publish(OutputDirectory& dir, const std::vector<FileEntry>& files) {
  std::vector<std::string> names;
  for (const FileEntry& f : files) names.push_back(f.name);
  dir.publish(names, "summary.json");
  std::vector<std::string> paths;
  for (const std::string& n : names) paths.push_back((dir.path() / n).string());
  paths.push_back((dir.path() / "summary.json").string());
  return paths;
}

// "omega_min": [...], "omega_max": [...] of a mode set.
std::string frequency_lists(const ModeSet& set) {
  std::string t = "\"omega_min\": [";
  for (std::size_t i = 0; i < set.omega_min.size(); ++i) t += (i ? ", " : "") + num(set.omega_min[i]);
  t += "], \"omega_max\": [";
  for (std::size_t i = 0; i < set.omega_max.size(); ++i) t += (i ? ", " : "") + num(set.omega_max[i]);
  return t + "]";
}

void write_cycle_summary(const Scene& scene, const CycleSummary& s, const fs::path& dir, const std::string& analysis,
                         const std::vector<FileEntry>& files) {
  AtomicFile f(dir, "summary.json");
  auto out = std::back_inserter(f.buffer());
  fmt::format_to(out, "{{\n  \"analysis\": \"{}\",\n  \"scene\": \"{}\",\n", analysis, json_escape(scene.file));
  fmt::format_to(out, "  \"omega\": {},\n  \"rpm\": {},\n  \"period\": {},\n  \"steps_per_revolution\": {},\n",
                 num(s.omega), num(rpm_of(s.omega)), num(s.period), s.steps);
  if (analysis == "steady")
    fmt::format_to(out,
                   "  \"rho\": {},\n  \"verdict\": \"{}\",\n  \"residual\": {},\n  \"replicated_copies\": {},\n"
                   "  \"krylov_revolutions\": {},\n",
                   num(s.rho), s.verdict, num(s.residual), s.copies, s.krylov_iterations);
  if (analysis == "steady") {  // the accuracy of the steady state (analyses/Accuracy)
    fmt::format_to(out,
                   "  \"rho_estimated_error\": {},\n  \"accuracy\": {{\"target\": {}, \"steps\": \"{}\", "
                   "\"refinement_steps_per_revolution\": {}, \"scheme\": \"{}\", \"dt\": {}, \"resolved_omega\": {}, "
                   "\"lowest_first_omega\": {}, \"lowest_first_omega_dt\": {}, \"highest_first_omega\": {}, "
                   "\"highest_first_omega_dt\": {}}},\n  \"warnings\": [",
                   num(s.rho_estimated_error), num(s.accuracy_target), s.steps_automatic ? "automatic" : "given",
                   s.refinement_steps, json_escape(s.floquet_scheme), num(s.period / static_cast<double>(s.steps)),
                   num(s.resolved_omega), num(s.omega_matters), num(s.omega_matters * s.period / static_cast<double>(s.steps)),
                   num(s.omega_highest), num(s.omega_highest * s.period / static_cast<double>(s.steps)));
    for (std::size_t i = 0; i < s.warnings.size(); ++i)
      fmt::format_to(out, "{}\"{}\"", i ? ", " : "", json_escape(s.warnings[i]));
    fmt::format_to(out, "],\n");
  }
  fmt::format_to(out, "  \"wall_seconds\": {:.6g},\n  \"links\": {{", s.wall_seconds);
  const std::vector<int> own = own_mode_sets(s.links.size(), s.modes);
  for (std::size_t k = 0; k < s.links.size(); ++k) {
    const LinkCycle& l = s.links[k];
    fmt::format_to(out, "{}\n    \"{}\": {{", k ? "," : "", json_escape(l.name));
    if (l.rigid) {
      fmt::format_to(out, "\"rigid\": true}}");
      continue;
    }
    std::string sep;
    if (analysis == "steady") {
      fmt::format_to(out, "\"max_abs_deflection\": {}, \"max_abs_deflection_estimated_error\": {}, \"point\": {}, \"crank_deg\": {}",
                     num(l.peak_deflection), num(l.peak_deflection_estimated_error), point(l.peak_deflection_point),
                     num(l.peak_deflection_deg));
      if (l.has_stress)
        fmt::format_to(out, ", \"max_abs_stress\": {}, \"max_abs_stress_estimated_error\": {}, \"stress_point\": {}, \"stress_crank_deg\": {}",
                       num(l.peak_stress), num(l.peak_stress_estimated_error), point(l.peak_stress_point), num(l.peak_stress_deg));
      fmt::format_to(out, ", \"rho\": {}, \"verdict\": \"{}\"", num(l.rho), l.verdict);
      sep = ", ";
    }
    if (own[k] >= 0) fmt::format_to(out, "{}{}", sep, frequency_lists(s.modes[own[k]]));
    fmt::format_to(out, "}}");
  }
  fmt::format_to(out, "\n  }},\n");
  // The coupled systems' frequencies (links sharing DOFs), by the names of their links.
  bool first = true;
  for (const ModeSet& set : s.modes) {
    if (!set.coupled()) continue;
    fmt::format_to(out, "{}\n    \"{}\": {{\"links\": [", first ? "  \"coupled\": {" : ",", json_escape(set.name));
    for (std::size_t i = 0; i < set.links.size(); ++i)
      fmt::format_to(out, "{}\"{}\"", i ? ", " : "", json_escape(s.links[set.links[i]].name));
    fmt::format_to(out, "], {}}}", frequency_lists(set));
    first = false;
  }
  if (!first) fmt::format_to(out, "\n  }},\n");
  write_file_list(f.buffer(), files);
  f.commit();
}

ReportLines cycle_lines(const Scene& scene, const CycleSummary& s) {
  return {{"scene", scene.file},
          {"mechanism", s.mechanism},
          {"crank speed", fmt::format("{:.6g} rad/s ({:.6g} rpm), period {:.6g} s", s.omega, s.omega * 30 / kPi, s.period)},
          {"DOFs", std::to_string(s.dofs)}};
}

// steady_scene's recording: the Recorder's CSV files in the (staging) directory and, for the
// report, per elastic link the largest |value| over its stations of each field at every recorded step.
class FileRecording : public CycleRecording {
 public:
  FileRecording(fs::path dir, bool curves) : dir_(std::move(dir)), keep_curves_(curves) {}
  void start(const Scene& scene, const ElasticModel& model) override {
    fs::create_directories(dir_);
    recorder_.emplace(scene, model, dir_);
    model_ = &model;
    if (!keep_curves_) return;
    for (int k = 0; k < model.element_count(); ++k) {
      if (model.element(k).dofs() > 0) {
        curve_of_.push_back(static_cast<int>(curves_.size()));
        curves_.push_back({.name = model.element(k).name(), .crank_deg = {}, .deflection = {}, .moment = {},
                           .stress = {}, .deflection_point = {}, .moment_point = {}, .stress_point = {}});
      } else {
        curve_of_.push_back(-1);
      }
    }
  }
  void record(const RigidState& rigid, const Vector& u) override {
    recorder_->record(rigid, u);
    ++recorded_;
    if (!keep_curves_) return;
    t_.push_back(rigid.t);
    for (int e = 0; e < model_->element_count(); ++e) {
      if (curve_of_[e] < 0) continue;
      CycleCurves& c = curves_[curve_of_[e]];
      const unsigned fields = model_->element(e).output_fields() & (kDeflection | kMoment | kStress);
      model_->local_values(e, u, local_);
      model_->element(e).output(local_, fields, station_);
      if (fields & kDeflection) envelope(station_.deflection, c.deflection, c.deflection_point);
      if (fields & kMoment) envelope(station_.moment, c.moment, c.moment_point);
      if (fields & kStress) envelope(station_.stress, c.stress, c.stress_point);
    }
  }
  void observe(double t, const Vector& u) override { recorder_->observe(t, u); }
  const std::vector<LinkExtremes>& extremes() const override { return recorder_->extremes(); }
  Recorder& recorder() { return *recorder_; }
  long recorded() const { return recorded_; }
  // The curves with their crank angles (theta0 + omega t, degrees in [0, 360)).
  std::vector<CycleCurves> curves(double theta0, double omega) const {
    std::vector<CycleCurves> out = curves_;
    for (CycleCurves& c : out)
      for (double t : t_) c.crank_deg.push_back(crank_deg(theta0, omega, t));
    return out;
  }

 private:
  static void envelope(const Eigen::VectorXd& v, std::vector<double>& value, std::vector<int>& point) {
    if (v.size() == 0) return;
    Eigen::Index i = 0;
    value.push_back(v.cwiseAbs().maxCoeff(&i));
    point.push_back(static_cast<int>(i) + 1);
  }
  fs::path dir_;
  bool keep_curves_;
  std::optional<Recorder> recorder_;
  const ElasticModel* model_ = nullptr;
  long recorded_ = 0;
  std::vector<int> curve_of_;
  std::vector<CycleCurves> curves_;
  std::vector<double> t_;
  Eigen::VectorXd local_;
  StationOutput station_;
};

}  // namespace

double crank_deg(double theta0, double omega, double t) {
  double d = std::fmod((theta0 + omega * t) * 180.0 / kPi, 360.0);
  return d < 0 ? d + 360.0 : d;
}

std::string resonance_message(double omega) {
  return fmt::format(
      "resonance at omega = {:.6g} rad/s: a Floquet multiplier is 1 to working precision (I - Phi singular), "
      "so there is no periodic steady state",
      omega);
}

double constant_speed(const Scene& scene) {
  const SceneNode drive = scene.mechanism.at("drive");
  const std::string law = drive.has("law") ? drive.at("law").text() : "constant_acceleration";
  if (law != "constant_speed") {
    const std::string why = fmt::format(
        "the steady state, frozen frequencies and sweeps need a crank at constant speed (drive.law: "
        "constant_speed); '{}' has no periodic steady state",
        law);
    if (drive.has("law")) drive.at("law").fail(why);
    drive.fail(why);
  }
  const double omega = drive.at("omega").number();
  if (!(omega > 0)) drive.at("omega").fail("the crank speed must be positive for a steady state (rad/s)");
  return omega;
}

long steps_per_revolution(const Scene& scene, const CycleOptions& o) {
  if (o.steps_per_revolution > 0) return o.steps_per_revolution;
  return accuracy_spec(scene).steps_per_revolution;
}

// A first frequency that rounding in K alone moves by more than 1 % (analyses/HighestFrequency's
// eigenvalue_resolution; a very fine lumped_fd link: lambda_max / lambda_1 grows like N^4) is
// refused, not written.
void require_resolved(const SecondOrderSystem& sys, const BlockModes& b, const std::string& link) {
  const double lambda1 = b.omega[0] * std::abs(b.omega[0]);
  const double resolution = eigenvalue_resolution(sys, b.block);
  if (!(std::abs(lambda1) >= resolution))
    throw NumericalError(fmt::format(
        "modes: the first frequency of link {} is not resolved in double precision (rounding in K moves it by up "
        "to about {:.3g} rad/s: lambda_max / |lambda_1| is above 4.5e13 with {} DOFs); use fewer mass points",
        link, std::sqrt(resolution / 100), b.block.size));
}

std::vector<int> own_mode_sets(std::size_t links, const std::vector<ModeSet>& sets) {
  std::vector<int> own(links, -1);
  for (std::size_t i = 0; i < sets.size(); ++i)
    if (!sets[i].coupled()) own[sets[i].links.front()] = static_cast<int>(i);
  return own;
}

ModesTable frozen_cycle(Model& model, double omega, const CycleOptions& o, std::vector<ModeSet>& sets) {
  ModesTable table;
  const ElasticModel& m = *model.system;
  const double T = 2 * kPi / omega;
  const double theta0 = model.mechanism->drive().at(0.0).theta;
  ModesOptions mo;
  mo.count = o.modes;
  sets.clear();
  for (int j = 0; j < o.angles; ++j) {
    if (o.between_steps) o.between_steps();
    const double t = T * j / o.angles;
    model.system->set_time(t);
    table.t.push_back(t);
    table.theta_deg.push_back(crank_deg(theta0, omega, t));
    // The same blocks at every instant; Ctrl-C inside the eigen solves and between the angles.
    const std::vector<BlockModes> blocks = frozen_modes(m, mo, ModesRun{o.between_steps, false});
    if (j == 0)
      for (const BlockModes& b : blocks) {
        ModeSet set{.name = m.elements_name(b.block.offset, b.block.size),
                    .links = m.elements_in(b.block.offset, b.block.size),
                    .omega_min = std::vector<double>(b.omega.size(), std::numeric_limits<double>::infinity()),
                    .omega_max = std::vector<double>(b.omega.size(), -std::numeric_limits<double>::infinity())};
        require_resolved(m, b, set.name);
        sets.push_back(std::move(set));
      }
    std::vector<std::vector<double>> row(sets.size());
    for (std::size_t k = 0; k < blocks.size() && k < sets.size(); ++k) {
      const Eigen::VectorXd& w = blocks[k].omega;
      row[k].assign(w.data(), w.data() + std::min<Eigen::Index>(w.size(), sets[k].omega_min.size()));
      for (std::size_t i = 0; i < row[k].size(); ++i) {
        sets[k].omega_min[i] = std::min(sets[k].omega_min[i], row[k][i]);
        sets[k].omega_max[i] = std::max(sets[k].omega_max[i], row[k][i]);
      }
    }
    table.omega.push_back(std::move(row));
  }
  return table;
}

CycleSummary steady_cycle(const Scene& scene, const CycleOptions& o, CycleRecording& recording) {
  const auto start = std::chrono::steady_clock::now();
  const double omega = constant_speed(scene);
  Model model = build_model(scene);
  require_rounding(scene, model, o.between_steps);  // analyses/RoundingGuard
  CycleSummary s;
  s.omega = omega;
  s.period = 2 * kPi / omega;
  s.theta0 = model.mechanism->drive().at(0.0).theta;
  s.links = link_list(*model.system);
  s.mechanism = model.mechanism->describe();
  s.dofs = model.system->size();
  recording.start(scene, *model.system);
  // The steps for the accuracy target, the reported cycle last (analyses/Accuracy): only its
  // closing revolution is recorded.
  const StepChoice choice = accurate_cycle(scene, model, propagator_for(scene, model, o), omega, s.theta0, s.links,
                                           steps_per_revolution(scene, o), [&](long k, long steps, const State& x) {
    recording.observe(model.system->rigid().t, x.u);  // the cycle's peaks over every computed step
    if (k % scene.output.every == 0 || k == steps) recording.record(model.system->rigid(), x.u);
  });
  const SteadyState& st = choice.cycle.state;
  apply_choice(choice, scene, s);
  fill_floquet(*model.system, st, s);
  if (st.verdict != Verdict::resonant) require_closed_cycle("steady", omega, choice.steps, st.residual);
  for (const BlockFloquet& b : st.blocks)
    s.floquet.push_back({.name = model.system->elements_name(b.block.offset, b.block.size), .rho = b.rho, .verdict = to_string(b.verdict),
                         .ritz = b.krylov, .multipliers = b.multipliers});
  // The peaks between the steps too (analyses/Accuracy's PeakTracker), the values the estimates are of.
  if (st.verdict != Verdict::resonant)
    for (std::size_t k = 0; k < s.links.size(); ++k) {
      const LinkCycle& x = choice.cycle.links[k];
      LinkCycle& l = s.links[k];
      l.peak_deflection = x.peak_deflection;
      l.peak_deflection_point = x.peak_deflection_point;
      l.peak_deflection_deg = x.peak_deflection_deg;
      l.has_stress = l.has_stress && recording.extremes()[k].has_stress;  // as the scene's output asks
      l.peak_stress = x.peak_stress;
      l.peak_stress_point = x.peak_stress_point;
      l.peak_stress_deg = x.peak_stress_deg;
    }
  else
    no_peaks(s.links);
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

CycleSummary steady_scene(const Scene& scene, const fs::path& out_dir, const CycleOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  // Everything is staged and published as one set at the end (output/OutputDirectory), as run does.
  OutputDirectory dir(out_dir);
  FileRecording recording(dir.staging(), o.report);
  CycleSummary s = steady_cycle(scene, o, recording);
  const bool resonant = s.verdict == to_string(Verdict::resonant);
  std::vector<FileEntry> files;
  if (!resonant) {
    recording.recorder().commit();
    for (const std::string& path : recording.recorder().files())
      files.push_back({fs::path(path).filename().string(), static_cast<std::size_t>(fs::file_size(path)),
                       recording.recorded()});
  }
  if (o.report) {
    SteadyReport rep;
    rep.scene_name = scene.name;
    rep.summary = cycle_lines(scene, s);
    rep.summary.emplace_back("steps per revolution", fmt::format("{} ({} recorded)", s.steps, recording.recorded()));
    rep.summary.emplace_back("Floquet", fmt::format("rho = {:.8g}, {}; closing residual {:.2e}", s.rho, s.verdict, s.residual));
    for (const LinkCycle& l : s.links)
      if (!l.rigid && !resonant)
        rep.summary.emplace_back(
            l.name, fmt::format("max |v| = {:.4e} m at point {} ({:.1f} deg){}", l.peak_deflection, l.peak_deflection_point,
                                l.peak_deflection_deg,
                                l.has_stress ? fmt::format(", max |stress| = {:.4g} MPa at point {} ({:.1f} deg)",
                                                           l.peak_stress * 1e-6, l.peak_stress_point, l.peak_stress_deg)
                                             : ""));
    rep.verdict = s.verdict;
    rep.rho = s.rho;
    if (!resonant) rep.links = recording.curves(s.theta0, s.omega);
    rep.blocks = s.floquet;
    files.push_back({"report.html", write_steady_report(dir.staging(), rep), -1});
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_cycle_summary(scene, s, dir.staging(), "steady", files);
  s.files = publish(dir, files);
  if (resonant)
    throw NumericalError(resonance_message(s.omega) +
                         "; summary.json has the multipliers' verdict per link, no cycle was written");
  return s;
}

CycleSummary modes_cycle(const Scene& scene, const CycleOptions& o, ModesTable& table) {
  const auto start = std::chrono::steady_clock::now();
  const double omega = constant_speed(scene);
  Model model = build_model(scene);
  CycleSummary s;
  s.omega = omega;
  s.period = 2 * kPi / omega;
  s.steps = o.angles;
  s.theta0 = model.mechanism->drive().at(0.0).theta;
  s.links = link_list(*model.system);
  s.mechanism = model.mechanism->describe();
  s.dofs = model.system->size();
  table = frozen_cycle(model, omega, o, s.modes);
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

CycleSummary modes_scene(const Scene& scene, const fs::path& out_dir, const CycleOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  OutputDirectory dir(out_dir);
  ModesTable table;
  CycleSummary s = modes_cycle(scene, o, table);
  std::vector<FileEntry> files;
  {
    AtomicFile f(dir.staging(), "modes.csv");
    auto out = std::back_inserter(f.buffer());
    fmt::format_to(out, "crank_deg,t");
    for (const ModeSet& set : s.modes)
      for (std::size_t i = 0; i < set.omega_min.size(); ++i)
        fmt::format_to(out, ",{}", csv_field(fmt::format("{}.omega{}", set.name, i + 1)));
    fmt::format_to(out, "\n");
    for (std::size_t j = 0; j < table.t.size(); ++j) {
      fmt::format_to(out, "{},{}", csv(table.theta_deg[j]), csv(table.t[j]));
      for (std::size_t k = 0; k < s.modes.size(); ++k)
        for (std::size_t i = 0; i < s.modes[k].omega_min.size(); ++i)
          fmt::format_to(out, ",{}", csv(i < table.omega[j][k].size() ? table.omega[j][k][i] : NAN));
      fmt::format_to(out, "\n");
    }
    f.commit();
    files.push_back({"modes.csv", f.bytes(), static_cast<long>(table.t.size())});
  }
  if (o.report) {
    ModesReport rep;
    rep.scene_name = scene.name;
    rep.summary = cycle_lines(scene, s);
    rep.summary.emplace_back("frozen instants", std::to_string(o.angles));
    rep.crank_deg = table.theta_deg;
    for (std::size_t k = 0; k < s.modes.size(); ++k) {
      const ModeSet& set = s.modes[k];
      if (set.omega_min.empty()) continue;
      ModesReport::Link rl{.name = set.name, .omega = {}};
      for (std::size_t i = 0; i < set.omega_min.size(); ++i) {
        std::vector<double> w;
        for (std::size_t j = 0; j < table.t.size(); ++j) w.push_back(i < table.omega[j][k].size() ? table.omega[j][k][i] : NAN);
        rl.omega.push_back(std::move(w));
      }
      rep.summary.emplace_back(set.name, fmt::format("omega1 {:.6g} .. {:.6g} rad/s over the revolution{}", set.omega_min[0],
                                                     set.omega_max[0], set.coupled() ? " (the coupled links)" : ""));
      rep.links.push_back(std::move(rl));
    }
    files.push_back({"report.html", write_modes_report(dir.staging(), rep), -1});
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_cycle_summary(scene, s, dir.staging(), "modes", files);
  s.files = publish(dir, files);
  return s;
}

CycleSummary cycle_at_speed(const Scene& scene, const CycleOptions& o) {
  const double omega = constant_speed(scene);
  Model model = build_model(scene);
  require_rounding(scene, model, o.between_steps);  // analyses/RoundingGuard
  CycleSummary s;
  s.omega = omega;
  s.period = 2 * kPi / omega;
  s.links = link_list(*model.system);
  const double theta0 = s.theta0 = model.mechanism->drive().at(0.0).theta;
  // The steps for the accuracy target (analyses/Accuracy); the peaks are the reported cycle's.
  const StepChoice choice =
      accurate_cycle(scene, model, propagator_for(scene, model, o), omega, theta0, s.links, steps_per_revolution(scene, o));
  const SteadyState& st = choice.cycle.state;
  s.links = choice.cycle.links;
  apply_choice(choice, scene, s);
  fill_floquet(*model.system, st, s);
  // A cycle that does not close is no result: its peaks are left empty, its residual column says why.
  if (st.verdict == Verdict::resonant || !(st.residual <= kMaxClosingResidual)) no_peaks(s.links);
  frozen_cycle(model, omega, o, s.modes);
  return s;
}

std::vector<double> parse_speed_range(const std::string& text) {
  std::string body = text;
  double unit = 1;
  if (body.size() > 3 && body.compare(body.size() - 3, 3, "rpm") == 0) {
    body.resize(body.size() - 3);
    unit = kPi / 30;
  }
  double v[3];
  std::size_t at = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t colon = i < 2 ? body.find(':', at) : body.size();
    if (colon == std::string::npos) throw InputError("--speed", fmt::format("'{}' is not FROM:TO:STEP", text));
    const std::string part = body.substr(at, colon - at);
    std::size_t used = 0;
    try {
      v[i] = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || !std::isfinite(v[i]))
      throw InputError("--speed", fmt::format("'{}' in '{}' is not a number", part, text));
    at = colon + 1;
  }
  if (!(v[0] > 0) || !(v[1] >= v[0]) || !(v[2] > 0))
    throw InputError("--speed", fmt::format("'{}': need 0 < FROM <= TO and STEP > 0", text));
  const long count = std::lround(std::floor((v[1] - v[0]) / v[2] * (1 + 1e-12))) + 1;
  if (count > 100000) throw InputError("--speed", fmt::format("'{}' gives {} speeds (at most 100000)", text, count));
  std::vector<double> speeds;
  for (long k = 0; k < count; ++k) speeds.push_back(unit * (v[0] + v[2] * static_cast<double>(k)));
  return speeds;
}

std::vector<CampbellCrossing> campbell_crossings(const std::vector<CycleSummary>& results, int harmonics) {
  std::vector<CampbellCrossing> out;
  if (results.empty()) return out;
  const std::vector<ModeSet>& sets = results.front().modes;
  for (std::size_t l = 0; l < sets.size(); ++l) {
    std::size_t modes = 0;
    for (const CycleSummary& r : results) modes = std::max(modes, l < r.modes.size() ? r.modes[l].omega_min.size() : 0);
    for (std::size_t m = 0; m < modes; ++m)
      for (int k = 1; k <= harmonics; ++k) {
        auto at = [&](std::size_t i, double& lo, double& hi) {
          if (l >= results[i].modes.size()) return lo = hi = NAN;
          const ModeSet& c = results[i].modes[l];
          lo = m < c.omega_min.size() ? c.omega_min[m] : NAN;
          hi = m < c.omega_max.size() ? c.omega_max[m] : NAN;
          return k * results[i].omega - (lo + hi) / 2;  // NaN when the mode is missing
        };
        for (std::size_t i = 0; i < results.size(); ++i) {
          double lo0, hi0, lo1 = NAN, hi1 = NAN;
          const double g0 = at(i, lo0, hi0);
          const double g1 = i + 1 < results.size() ? at(i + 1, lo1, hi1) : NAN;
          CampbellCrossing c{.link = sets[l].name, .mode = static_cast<int>(m) + 1, .k = k, .omega = 0, .frequency = 0,
                             .band_min = 0, .band_max = 0};
          if (g0 == 0) {
            c.omega = results[i].omega, c.band_min = lo0, c.band_max = hi0;
          } else if (std::isfinite(g0) && std::isfinite(g1) && g1 != 0 && (g0 < 0) != (g1 < 0)) {
            const double f = g0 / (g0 - g1);
            c.omega = results[i].omega + f * (results[i + 1].omega - results[i].omega);
            c.band_min = lo0 + f * (lo1 - lo0), c.band_max = hi0 + f * (hi1 - hi0);
          } else {
            continue;
          }
          c.frequency = k * c.omega;
          out.push_back(std::move(c));
        }
      }
  }
  return out;
}

std::vector<std::pair<double, double>> unstable_zones(const std::vector<CycleSummary>& results) {
  std::vector<std::pair<double, double>> zones;
  bool open = false;
  for (const CycleSummary& r : results) {
    const bool bad = r.verdict == to_string(Verdict::unstable) || r.verdict == to_string(Verdict::resonant);
    if (bad && open) zones.back().second = r.omega;
    if (bad && !open) zones.emplace_back(r.omega, r.omega);
    open = bad;
  }
  return zones;
}

int sweep_jobs(int speeds, int jobs) {
  return std::max(1, std::min(speeds, jobs > 0 ? jobs : static_cast<int>(std::thread::hardware_concurrency())));
}

std::vector<CycleSummary> sweep_cycles(const std::function<Scene(double)>& scene_at, const SweepOptions& o,
                                       const std::function<void(int, int)>& on_done) {
  const int n = static_cast<int>(o.speeds.size());
  std::vector<CycleSummary> results(n);
  const int jobs = sweep_jobs(n, o.jobs);
  std::atomic<int> next{0}, done{0};
  std::mutex report;
  std::exception_ptr failure;
  auto work = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        results[i] = cycle_at_speed(scene_at(o.speeds[i]), o.cycle);
        const int d = ++done;
        std::lock_guard<std::mutex> lock(report);
        if (!failure && on_done) on_done(d, n);
      } catch (...) {
        std::lock_guard<std::mutex> lock(report);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

std::vector<SweepColumn> sweep_columns(const CycleSummary& first) {
  std::vector<SweepColumn> c;
  const std::vector<int> own = own_mode_sets(first.links.size(), first.modes);
  // The closing residual of the cycle (empty at a resonant speed: no cycle was computed).
  c.push_back({"residual", [](const CycleSummary& r) { return r.verdict == "resonant" ? double(NAN) : r.residual; }});
  auto frequencies = [&c, &first](std::size_t set) {
    for (std::size_t i = 0; i < first.modes[set].omega_min.size(); ++i)
      for (const bool lo : {true, false})
        c.push_back({fmt::format("{}.omega{}_{}", first.modes[set].name, i + 1, lo ? "min" : "max"),
                     [set, i, lo](const CycleSummary& r) {
                       if (set >= r.modes.size()) return double(NAN);
                       const std::vector<double>& w = lo ? r.modes[set].omega_min : r.modes[set].omega_max;
                       return i < w.size() ? w[i] : NAN;
                     }});
  };
  for (std::size_t k = 0; k < first.links.size(); ++k) {
    const LinkCycle& l = first.links[k];
    if (l.rigid) continue;
    c.push_back({l.name + ".max_abs_deflection", [k](const CycleSummary& r) { return r.links[k].peak_deflection; }});
    c.push_back({l.name + ".max_abs_deflection_estimated_error",
                 [k](const CycleSummary& r) { return r.links[k].peak_deflection_estimated_error; }});
    c.push_back({l.name + ".deflection_crank_deg", [k](const CycleSummary& r) { return r.links[k].peak_deflection_deg; }});
    if (l.has_stress) {
      c.push_back({l.name + ".max_abs_stress", [k](const CycleSummary& r) { return r.links[k].peak_stress; }});
      c.push_back({l.name + ".max_abs_stress_estimated_error",
                   [k](const CycleSummary& r) { return r.links[k].peak_stress_estimated_error; }});
      c.push_back({l.name + ".stress_crank_deg", [k](const CycleSummary& r) { return r.links[k].peak_stress_deg; }});
    }
    c.push_back({l.name + ".rho", [k](const CycleSummary& r) { return r.links[k].rho; }});
    if (own[k] >= 0) frequencies(own[k]);
  }
  for (std::size_t set = 0; set < first.modes.size(); ++set)
    if (first.modes[set].coupled()) frequencies(set);
  return c;
}

std::vector<CycleSummary> sweep_scene(const std::string& scene_file, const std::vector<std::string>& overrides,
                                      const fs::path& out_dir, const SweepOptions& o,
                                      const std::function<void(int, int)>& on_done) {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(o.speeds.size());
  if (n == 0) throw InputError("--speed", "no speed to sweep");
  const Scene first = load_scene(scene_file, overrides);
  constant_speed(first);  // refuses another drive law before any work
  // Locked before the first speed: a second writer is refused at once, not after the sweep.
  OutputDirectory dir(out_dir);
  const int jobs = sweep_jobs(n, o.jobs);
  const std::vector<CycleSummary> results = sweep_cycles(
      [&](double omega) {
        std::vector<std::string> ov = overrides;
        ov.push_back(fmt::format("mechanism.drive.omega={:.17g}", omega));
        return load_scene(scene_file, ov);
      },
      o, on_done);

  std::vector<FileEntry> files;
  const std::vector<LinkCycle>& links = results.front().links;
  {
    AtomicFile f(dir.staging(), "sweep.csv");
    auto out = std::back_inserter(f.buffer());
    const std::vector<SweepColumn> columns = sweep_columns(results.front());
    fmt::format_to(out, "omega,rpm,rho,verdict,rho_estimated_error,steps_per_revolution");
    for (const SweepColumn& c : columns) fmt::format_to(out, ",{}", csv_field(c.name));
    fmt::format_to(out, "\n");
    for (const CycleSummary& r : results) {
      fmt::format_to(out, "{},{},{},{},{},{}", csv(r.omega), csv(rpm_of(r.omega)), csv(r.rho), r.verdict,
                     csv(r.rho_estimated_error), r.steps);
      for (const SweepColumn& c : columns) fmt::format_to(out, ",{}", csv(c.value(r)));
      fmt::format_to(out, "\n");
    }
    f.commit();
    files.push_back({"sweep.csv", f.bytes(), n});
  }
  const std::vector<CampbellCrossing> crossings = campbell_crossings(results, o.harmonics);
  const std::vector<std::pair<double, double>> zones = unstable_zones(results);
  int unstable = 0, resonant = 0;
  double rho_max = 0, rho_max_at = 0;
  for (const CycleSummary& r : results) {
    unstable += r.verdict == "parametrically unstable";
    resonant += r.verdict == "resonant";
    if (r.rho > rho_max) rho_max = r.rho, rho_max_at = r.omega;
  }
  if (o.cycle.report) {
    SweepReport rep;
    rep.scene_name = first.name;
    rep.summary = {{"scene", first.file},
                   {"speeds", fmt::format("{} from {:.6g} to {:.6g} rad/s ({:.6g} to {:.6g} rpm)", n, o.speeds.front(),
                                          o.speeds.back(), o.speeds.front() * 30 / kPi, o.speeds.back() * 30 / kPi)},
                   {"stability", fmt::format("{} parametrically unstable, {} resonant; max rho = {:.8g} at {:.6g} rad/s",
                                             unstable, resonant, rho_max, rho_max_at)},
                   {"Campbell", fmt::format("{} crossings of k omega, k = 1..{}", crossings.size(), o.harmonics)}};
    for (const CycleSummary& r : results) rep.omega.push_back(r.omega), rep.rho.push_back(r.rho);
    // Shaded half a speed step beyond the unstable speeds, so a single one shows.
    const double half = n > 1 ? 0.5 * (o.speeds.back() - o.speeds.front()) / (n - 1) : 0.5;
    for (const auto& [a, z] : zones)
      rep.unstable_zones.emplace_back(std::max(o.speeds.front(), a - half), std::min(o.speeds.back(), z + half));
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (links[k].rigid) continue;
      SweepReport::Link l{.name = links[k].name, .has_stress = links[k].has_stress, .peak = {}};
      for (const CycleSummary& r : results) l.peak.push_back(l.has_stress ? r.links[k].peak_stress : r.links[k].peak_deflection);
      rep.links.push_back(std::move(l));
    }
    const std::vector<ModeSet>& sets = results.front().modes;
    for (std::size_t k = 0; k < sets.size(); ++k) {
      SweepReport::Campbell c{.name = sets[k].name, .omega_min = {}, .omega_max = {}};
      c.omega_min.resize(sets[k].omega_min.size());
      c.omega_max.resize(sets[k].omega_min.size());
      for (const CycleSummary& r : results)
        for (std::size_t i = 0; i < c.omega_min.size(); ++i) {
          const ModeSet* x = k < r.modes.size() ? &r.modes[k] : nullptr;
          c.omega_min[i].push_back(x && i < x->omega_min.size() ? x->omega_min[i] : NAN);
          c.omega_max[i].push_back(x && i < x->omega_max.size() ? x->omega_max[i] : NAN);
        }
      rep.campbell.push_back(std::move(c));
    }
    rep.harmonics = o.harmonics;
    rep.crossings = crossings;
    files.push_back({"report.html", write_sweep_report(dir.staging(), rep), -1});
  }
  // summary.json: the speed range, the stability chart's zones, the Campbell crossings and, per
  // link, the worst speed for stress.
  AtomicFile js(dir.staging(), "summary.json");
  auto j = std::back_inserter(js.buffer());
  fmt::format_to(j, "{{\n  \"analysis\": \"sweep\",\n  \"scene\": \"{}\",\n  \"speeds\": {},\n", json_escape(first.file), n);
  fmt::format_to(j, "  \"omega_from\": {},\n  \"omega_to\": {},\n  \"jobs\": {},\n", num(o.speeds.front()),
                 num(o.speeds.back()), jobs);
  fmt::format_to(j, "  \"unstable_speeds\": {},\n  \"resonant_speeds\": {},\n  \"rho_max\": {},\n  \"rho_max_omega\": {},\n",
                 unstable, resonant, num(rho_max), num(rho_max_at));
  fmt::format_to(j, "  \"unstable_zones\": [");
  for (std::size_t i = 0; i < zones.size(); ++i)
    fmt::format_to(j, "{}{{\"omega_from\": {}, \"omega_to\": {}}}", i ? ", " : "", num(zones[i].first), num(zones[i].second));
  fmt::format_to(j, "],\n  \"harmonics\": {},\n  \"crossings\": [", o.harmonics);
  for (std::size_t i = 0; i < crossings.size(); ++i) {
    const CampbellCrossing& c = crossings[i];
    fmt::format_to(j,
                   "{}\n    {{\"link\": \"{}\", \"mode\": {}, \"k\": {}, \"omega\": {}, \"rpm\": {}, \"frequency\": {}, "
                   "\"band_min\": {}, \"band_max\": {}}}",
                   i ? "," : "", json_escape(c.link), c.mode, c.k, num(c.omega), num(rpm_of(c.omega)), num(c.frequency),
                   num(c.band_min), num(c.band_max));
  }
  fmt::format_to(j, "{}],\n", crossings.empty() ? "" : "\n  ");
  fmt::format_to(j, "  \"wall_seconds\": {:.6g},\n",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  fmt::format_to(j, "  \"links\": {{");
  bool first_link = true;
  for (std::size_t k = 0; k < links.size(); ++k) {
    if (links[k].rigid) continue;
    // NaN (written null) when no speed has a steady peak: every one resonant.
    double peak = NAN, at = NAN;
    for (const CycleSummary& r : results) {
      const double v = links[k].has_stress ? r.links[k].peak_stress : r.links[k].peak_deflection;
      if (std::isfinite(v) && !(v <= peak)) peak = v, at = r.omega;
    }
    fmt::format_to(j, "{}\n    \"{}\": {{\"{}\": {}, \"omega\": {}}}", first_link ? "" : ",", json_escape(links[k].name),
                   links[k].has_stress ? "max_abs_stress" : "max_abs_deflection", num(peak), num(at));
    first_link = false;
  }
  fmt::format_to(j, "\n  }},\n");
  write_file_list(js.buffer(), files);
  js.commit();
  publish(dir, files);
  return results;
}

}  // namespace flexlink
