// `flexlink steady`: the periodic cycle by shooting, its CSV files, report and summary.
#include "analyses/CycleParts.hpp"
#include "analyses/Accuracy.hpp"
#include "analyses/CycleChecks.hpp"
#include "analyses/RoundingGuard.hpp"
#include "analyses/SceneChecks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>

#include "core/Error.hpp"
#include "output/AnalysisReport.hpp"
#include "output/OutputDirectory.hpp"
#include "output/Recorder.hpp"

namespace flexlink {

namespace fs = std::filesystem;
using namespace cycle_parts;

namespace {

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

CycleSummary steady_cycle(const Scene& scene, const CycleOptions& o, CycleRecording& recording) {
  const auto start = std::chrono::steady_clock::now();
  const double omega = constant_speed(scene);
  Model model = build_model(scene);
  require_rounding(scene, model, o.between_steps);  // analyses/RoundingGuard
  CycleSummary s;
  s.omega = omega;
  s.period = 2 * kPi / omega;
  s.theta0 = model.mechanism->drive().at(0.0).theta;
  s.links = link_list(scene, *model.system);
  s.mechanism = model.mechanism->describe();
  s.dofs = model.system->size();
  recording.start(scene, *model.system);
  // The steps for the accuracy target, the reported cycle last (analyses/Accuracy): only its
  // closing revolution is recorded.
  const StepChoice choice = accurate_cycle(scene, model, propagator_for(scene, model, o), omega, s.theta0, s.links,
                                           steps_per_revolution(scene, o), [&](long k, long steps, const State& x) {
    recording.observe(model.system->rigid().t, x.u);  // the cycle's extremes over every computed step
    if (recorded_step(k, steps, scene.output.every)) recording.record(model.system->rigid(), x.u);
  });
  const SteadyState& st = choice.cycle.state;
  apply_choice(choice, scene, s);
  fill_floquet(*model.system, st, s);
  if (st.verdict != Verdict::resonant) require_closed_cycle("steady", omega, choice.steps, st.residual);
  for (const BlockFloquet& b : st.blocks)
    s.floquet.push_back({.name = model.system->elements_name(b.block.offset, b.block.size), .rho = b.rho, .verdict = to_string(b.verdict),
                         .ritz = b.krylov, .multipliers = b.multipliers});
  // The peaks between the steps too (analyses/Accuracy's PeakTracker), the values the estimates are of.
  if (st.verdict == Verdict::resonant) no_peaks(s);
  else set_peaks(s, choice.cycle.links);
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
  OutputSet files(dir);
  if (!resonant) {
    recording.recorder().commit();
    for (const std::string& path : recording.recorder().files())
      files.add({fs::path(path).filename().string(), static_cast<std::size_t>(fs::file_size(path)),
                       recording.recorded()});
  }
  if (o.report) {
    SteadyReport rep;
    rep.scene_name = scene.name;
    rep.summary = cycle_lines(scene, s);
    rep.summary.emplace_back("steps per revolution", fmt::format("{} ({} recorded)", s.steps, recording.recorded()));
    auto est = [](double e) { return std::isfinite(e) ? fmt::format("{:.2g}", e) : std::string("n/a"); };
    rep.summary.emplace_back("accuracy", fmt::format("target {:g}; {} steps per revolution ({}), estimated errors from the "
                                                     "cycles at {} and fewer steps; scheme {}",
                                                     s.accuracy_target, s.steps, s.steps_automatic ? "chosen" : "given",
                                                     s.refinement_steps, s.floquet_scheme));
    rep.summary.emplace_back("Floquet", fmt::format("rho = {:.8g} (est. error {}), {}; closing residual {:.2e}", s.rho,
                                                    est(s.rho_estimated_error), s.verdict, s.residual));
    for (const LinkCycle& l : s.links)
      if (!l.rigid && !resonant)
        rep.summary.emplace_back(
            l.name, fmt::format("max |v| = {:.4e} m (est. error {}) at point {} ({:.1f} deg){}", l.peak_deflection,
                                est(l.peak_deflection_estimated_error), l.peak_deflection_point, l.peak_deflection_deg,
                                l.has_stress ? fmt::format(", max |stress| = {:.4g} MPa (est. error {}) at point {} ({:.1f} deg)",
                                                           l.peak_stress * 1e-6, est(l.peak_stress_estimated_error),
                                                           l.peak_stress_point, l.peak_stress_deg)
                                             : ""));
    rep.verdict = s.verdict;
    rep.rho = s.rho;
    if (!resonant) rep.links = recording.curves(s.theta0, s.omega);
    rep.blocks = s.floquet;
    files.add({"report.html", write_steady_report(dir.staging(), rep), -1});
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.files = files.publish(cycle_document(scene.file, s, "steady"));
  if (resonant)
    throw NumericalError(resonance_message(s.omega) +
                         "; summary.json has the multipliers' verdict per link, no cycle was written");
  return s;
}

}  // namespace flexlink
