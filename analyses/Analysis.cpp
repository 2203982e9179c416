#include "analyses/Analysis.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "analyses/CycleChecks.hpp"
#include "core/Error.hpp"

namespace flexlink {

namespace {

constexpr double kPi = std::numbers::pi;

CycleOptions with_cancel(const AnalysisContext& c, const std::string& what) {
  CycleOptions o = c.cycle;
  if (c.cancel)
    o.between_steps = [cancel = c.cancel, what] {
      cancel.check([&what] { return fmt::format("during the {} analysis", what); });
    };
  return o;
}

std::string head_line(const AnalysisContext& c, const CycleSummary& r) {
  return fmt::format("{}: omega = {:.6g} rad/s ({:.6g} rpm)", c.scene_file, r.omega, r.omega * 30 / kPi);
}

// An estimated relative error as the CLI prints it: "1.2e-05", or "n/a" when not estimated.
std::string estimate_text(double e) { return std::isfinite(e) ? fmt::format("{:.2g}", e) : std::string("n/a"); }

class Steady final : public Analysis {
 public:
  std::string name() const override { return "steady"; }
  std::string help() const override { return "periodic steady state at the scene's constant speed, Floquet stability"; }
  AnalysisResult run(AnalysisContext& c) const override {
    const CycleSummary r = steady_scene(c.scene, c.out_dir, with_cancel(c, "steady"));
    AnalysisResult out{.files = r.files, .lines = {}};
    out.lines.push_back(head_line(c, r) +
                        fmt::format(", {} steps/rev ({}), rho = {:.6g} ({}, est. error {}), residual {:.2e}", r.steps,
                                    r.steps_automatic ? "chosen for accuracy " + fmt::format("{:g}", r.accuracy_target) : "given",
                                    r.rho, r.verdict, estimate_text(r.rho_estimated_error), r.residual));
    for (const LinkCycle& l : r.links)
      if (!l.rigid)
        out.lines.push_back(fmt::format(
            "  {:<8} max |v| = {:.6e} m (est. error {}) at point {} ({:.1f} deg){}", l.name, l.peak_deflection,
            estimate_text(l.peak_deflection_estimated_error), l.peak_deflection_point, l.peak_deflection_deg,
            l.has_stress ? fmt::format(", max |stress| = {:.6e} Pa (est. error {}) at point {} ({:.1f} deg)", l.peak_stress,
                                       estimate_text(l.peak_stress_estimated_error), l.peak_stress_point, l.peak_stress_deg)
                         : ""));
    out.warnings = r.warnings;  // the accuracy's (analyses/Accuracy)
    out.lines.push_back(fmt::format("  wrote {}", c.out_dir.string()));
    return out;
  }
};

class Modes final : public Analysis {
 public:
  std::string name() const override { return "modes"; }
  std::string help() const override { return "natural frequencies frozen at crank angles over one revolution"; }
  bool shooting() const override { return false; }
  AnalysisResult run(AnalysisContext& c) const override {
    CycleOptions o = with_cancel(c, "modes");
    // The frequencies' estimated errors: the scene read again at 2 and 4 times its points.
    o.refined = [&c](int factor) {
      std::vector<std::string> set = c.overrides;
      for (std::string& x : refined_overrides(c.scene, factor)) set.push_back(std::move(x));
      return load_scene(c.scene_file, set);
    };
    const CycleSummary r = modes_scene(c.scene, c.out_dir, o);
    AnalysisResult out{.files = r.files, .lines = {head_line(c, r)}, .warnings = {}};
    // The first frequency's range of every link, or of the coupled system of links that share hinges.
    auto est = [](const std::vector<double>& e) { return estimate_text(e.empty() ? std::nan("") : e[0]); };
    for (const ModeSet& set : r.modes)
      if (!set.omega_min.empty())
        out.lines.push_back(fmt::format("  {:<8} omega1 {:.6g}..{:.6g} rad/s (est. error {} .. {})", set.name, set.omega_min[0],
                                        set.omega_max[0], est(set.omega_min_estimated_error), est(set.omega_max_estimated_error)));
    if (!r.frequencies_not_estimated.empty())
      out.warnings.push_back("the frequencies have no estimated error: " + r.frequencies_not_estimated);
    out.lines.push_back(fmt::format("  wrote {}", c.out_dir.string()));
    return out;
  }
};

class Sweep final : public Analysis {
 public:
  std::string name() const override { return "sweep"; }
  std::string help() const override { return "steady state, stability and frequencies over a range of speeds"; }
  AnalysisResult run(AnalysisContext& c) const override {
    SweepOptions o = c.sweep;
    o.cycle = with_cancel(c, "sweep");
    const std::vector<CycleSummary> results = sweep_scene(c.scene_file, c.overrides, c.out_dir, o, c.progress);
    int unstable = 0;
    for (const CycleSummary& r : results) unstable += r.verdict != "stable";
    const auto crossings = campbell_crossings(results, o.harmonics);
    AnalysisResult out;
    out.lines.push_back(fmt::format("{}: {} speeds, {} not stable, {} Campbell crossings (k = 1..{}); wrote {}",
                                    c.scene_file, results.size(), unstable, crossings.size(), o.harmonics,
                                    c.out_dir.string()));
    int open = 0;  // cycles that do not close: no peaks (sweep.csv's residual column)
    for (const CycleSummary& r : results) open += r.verdict != "resonant" && !(r.residual <= kMaxClosingResidual);
    if (open)
      out.warnings.push_back(fmt::format("{} of {} speeds have a cycle that does not close (residual above {:.0e}): "
                                         "sweep.csv leaves their peaks empty; use more --steps-per-rev",
                                         open, results.size(), kMaxClosingResidual));
    return out;
  }
};

}  // namespace

const std::vector<std::unique_ptr<const Analysis>>& analyses() {
  static const std::vector<std::unique_ptr<const Analysis>> list = [] {
    std::vector<std::unique_ptr<const Analysis>> l;
    l.push_back(std::make_unique<Steady>());
    l.push_back(std::make_unique<Modes>());
    l.push_back(std::make_unique<Sweep>());
    return l;
  }();
  return list;
}

const Analysis* find_analysis(const std::string& name) {
  for (const auto& a : analyses())
    if (a->name() == name) return a.get();
  return nullptr;
}

}  // namespace flexlink
