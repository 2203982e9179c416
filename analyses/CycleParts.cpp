#include "analyses/CycleParts.hpp"
#include "loads/LoadSet.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "analyses/Accuracy.hpp"
#include "analyses/CycleChecks.hpp"
#include "core/Error.hpp"
#include "integrators/IntegratorRegistry.hpp"
#include "output/Fields.hpp"

namespace flexlink {

namespace fs = std::filesystem;
using namespace cycle_parts;

namespace {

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
  bool ends_on_equilibrium() const override { return inner_->ends_on_equilibrium(); }

 private:
  std::unique_ptr<Integrator> inner_;
  std::function<void()> before_;
};

}  // namespace

namespace cycle_parts {

// A CSV field: the shortest text that reads back exactly, empty for a value that is not finite.
std::string csv(double x) { return csv_number(x); }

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

std::vector<LinkCycle> link_list(const Scene& scene, const ElasticModel& m) {
  std::vector<LinkCycle> links;
  for (int k = 0; k < m.element_count(); ++k) {
    LinkCycle l;
    l.name = m.element(k).name();
    l.rigid = m.element(k).dofs() == 0;
    l.has_stress = reports_stress(scene.output, m.element(k));  // the rule of run's and steady's extremes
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

// Each link's peaks from the reported cycle's (analyses/Accuracy's PeakTracker: between the steps
// too, the values the estimates are of); which link has a stress peak stays link_list's
// (output/Extremes' rule).
void set_peaks(CycleSummary& s, const std::vector<LinkCycle>& peaks) {
  for (std::size_t k = 0; k < s.links.size(); ++k) {
    const LinkCycle& x = peaks[k];
    LinkCycle& l = s.links[k];
    l.peak_deflection = x.peak_deflection;
    l.peak_deflection_point = x.peak_deflection_point;
    l.peak_deflection_deg = x.peak_deflection_deg;
    l.peak_stress = x.peak_stress;
    l.peak_stress_point = x.peak_stress_point;
    l.peak_stress_deg = x.peak_stress_deg;
  }
}

// A resonant speed has no periodic solution, so no peak: NaN, written null (summary.json) or an
// empty field (sweep.csv), never a number.
void no_peaks(CycleSummary& s) {
  constexpr double none = std::numeric_limits<double>::quiet_NaN();
  for (LinkCycle& l : s.links) {
    l.peak_deflection = l.peak_deflection_deg = l.peak_stress = l.peak_stress_deg = none;
    l.peak_deflection_point = l.peak_stress_point = 0;
  }
}

// "omega_min": [...], "omega_max": [...] of a mode set.
void frequency_lists(ResultDoc& x, const ModeSet& set) {
  x["omega_min"] = set.omega_min;
  x["omega_max"] = set.omega_max;
  if (!set.omega_min_estimated_error.empty()) {  // modes (analyses/ModesAccuracy)
    x["omega_min_estimated_error"] = set.omega_min_estimated_error;
    x["omega_max_estimated_error"] = set.omega_max_estimated_error;
  }
}

ReportLines cycle_lines(const Scene& scene, const CycleSummary& s) {
  return {{"scene", scene.file},
          {"mechanism", s.mechanism},
          {"crank speed", fmt::format("{:.6g} rad/s ({:.6g} rpm), period {:.6g} s", s.omega, rpm_of(s.omega), s.period)},
          {"DOFs", std::to_string(s.dofs)}};
}

}  // namespace cycle_parts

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
  const DriveSpec& drive = scene.drive;
  if (drive.law != "constant_speed") {
    const std::string why = fmt::format(
        "the steady state, frozen frequencies and sweeps need a crank at constant speed (drive.law: "
        "constant_speed); '{}' has no periodic steady state",
        drive.law);
    if (drive.law_node) drive.law_node->fail(why);
    if (drive.node) drive.node->fail(why);
    scene.mechanism.at("drive").fail(why);
  }
  if (!drive.omega) {  // the drive reader's own error (the mechanism reports it the same way)
    if (drive.node->has("omega_rpm")) drive.node->at("omega_rpm").number();
    drive.node->at("omega").number();
  }
  const double omega = *drive.omega;
  if (!(omega > 0)) drive.omega_node->fail("the crank speed must be positive for a steady state (rad/s)");
  if (const auto table = time_table(scene.mechanism))  // loads/LoadSet.hpp
    table->fail("a load given over time is not periodic in the crank angle: the steady state, frozen frequencies "
                "and sweeps need loads over the crank angle (angle_deg) or constant ones");
  return omega;
}

std::vector<std::string> at_speed(const Scene& scene, double omega) {
  // A scene that gives omega_rpm: the whole drive map, since omega and omega_rpm exclude each
  // other; the angle keeps its double exactly ({:.17g}).
  if (scene.drive.omega_in_rpm)
    return {fmt::format("mechanism.drive={{law: constant_speed, theta0_deg: {:.17g}, omega: {:.17g}}}",
                        scene.drive.theta0_deg.value_or(0.0), omega)};
  return {fmt::format("mechanism.drive.omega={:.17g}", omega)};
}

long steps_per_revolution(const Scene& scene, const CycleOptions& o) {
  if (o.steps_per_revolution > 0) return o.steps_per_revolution;
  return accuracy_spec(scene).steps_per_revolution;
}

ResultDoc cycle_document(const std::string& scene_file, const CycleSummary& s, const std::string& analysis) {
  ResultDoc d = ResultDoc::object();
  d["analysis"] = analysis;
  d["scene"] = scene_file;
  d["omega"] = s.omega;
  d["rpm"] = rpm_of(s.omega);
  d["period"] = s.period;
  // modes freezes the system at `angles` crank angles; it takes no time steps.
  d[analysis == "modes" ? "angles" : "steps_per_revolution"] = s.steps;
  const bool steady = analysis == "steady";
  if (steady) {
    d["rho"] = s.rho;
    d["verdict"] = s.verdict;
    d["residual"] = s.residual;
    d["replicated_copies"] = s.copies;
    d["krylov_revolutions"] = s.krylov_iterations;
    // The accuracy of the steady state (analyses/Accuracy).
    const double dt = s.period / static_cast<double>(s.steps);
    d["rho_estimated_error"] = s.rho_estimated_error;
    ResultDoc& a = d["accuracy"] = ResultDoc::object();
    a["target"] = s.accuracy_target;
    a["steps"] = s.steps_automatic ? "automatic" : "given";
    a["refinement_steps_per_revolution"] = s.refinement_steps;
    a["scheme"] = s.floquet_scheme;
    a["dt"] = dt;
    a["resolved_omega"] = s.resolved_omega;
    a["lowest_first_omega"] = s.omega_matters;
    a["lowest_first_omega_dt"] = s.omega_matters * s.period / static_cast<double>(s.steps);  // as main wrote it
    a["highest_first_omega"] = s.omega_highest;
    a["highest_first_omega_dt"] = s.omega_highest * s.period / static_cast<double>(s.steps);
    d["warnings"] = s.warnings;
  }
  d["wall_seconds"] = std::stod(fmt::format("{:.6g}", s.wall_seconds));
  ResultDoc& links = d["links"] = ResultDoc::object();
  const std::vector<int> own = own_mode_sets(s.links.size(), s.modes);
  for (std::size_t k = 0; k < s.links.size(); ++k) {
    const LinkCycle& l = s.links[k];
    ResultDoc& x = links[l.name] = ResultDoc::object();
    if (l.rigid) {
      x["rigid"] = true;
      continue;
    }
    if (steady) {
      // No peak at a resonant speed: null, and no station.
      x["max_abs_deflection"] = l.peak_deflection;
      x["max_abs_deflection_estimated_error"] = l.peak_deflection_estimated_error;
      x["point"] = l.peak_deflection_point > 0 ? ResultDoc(l.peak_deflection_point) : ResultDoc();
      x["crank_deg"] = l.peak_deflection_deg;
      if (l.has_stress) {
        x["max_abs_stress"] = l.peak_stress;
        x["max_abs_stress_estimated_error"] = l.peak_stress_estimated_error;
        x["stress_point"] = l.peak_stress_point > 0 ? ResultDoc(l.peak_stress_point) : ResultDoc();
        x["stress_crank_deg"] = l.peak_stress_deg;
      }
      x["rho"] = l.rho;
      x["verdict"] = l.verdict;
    }
    if (own[k] >= 0) frequency_lists(x, s.modes[own[k]]);
  }
  // The coupled systems' frequencies (links sharing DOFs), by the names of their links.
  ResultDoc coupled = ResultDoc::object();
  for (const ModeSet& set : s.modes) {
    if (!set.coupled()) continue;
    ResultDoc& x = coupled[set.name] = ResultDoc::object();
    std::vector<std::string> names;
    for (int k : set.links) names.push_back(s.links[k].name);
    x["links"] = names;
    frequency_lists(x, set);
  }
  if (!coupled.members().empty()) d["coupled"] = std::move(coupled);
  if (analysis == "modes") {  // the frequencies' estimate (analyses/ModesAccuracy)
    ResultDoc& a = d["accuracy"] = ResultDoc::object();
    a["frequencies"] = s.frequencies_not_estimated.empty() ? "estimated from 2 and 4 times the mass points (elements)"
                                                           : "not estimated: " + s.frequencies_not_estimated;
  }
  return d;
}

}  // namespace flexlink
