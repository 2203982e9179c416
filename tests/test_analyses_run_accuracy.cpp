// Accuracy of `run` and of `modes` (analyses/RunAccuracy, analyses/ModesAccuracy; docs/analyses.md
// "Accuracy of run and modes"): the estimated errors of run's peaks and of the frozen frequencies
// are honest against much finer references, an automatic step meets its target, a given count that
// misses it gets one warning.
#include <gtest/gtest.h>

#include <cmath>

#include "TestSupport.hpp"
#include "analyses/RunAccuracy.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/SteadyRun.hpp"

namespace flexlink {
namespace {

const std::string kSeed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";
const std::string kSeedFe = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml";
const std::string kRod = FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml";

RunSummary run_at(const std::string& file, std::vector<std::string> set, const std::string& name) {
  return run_scene(load_scene(file, set), test::fresh_dir(name));
}

struct Counter {
  int checked = 0;
  // The estimate within a factor 3 of the true relative error of `value` against `truth`.
  void check(double value, double truth, double estimate, const std::string& what) {
    const double true_error = std::abs(value - truth) / std::abs(truth);
    ::testing::Test::RecordProperty(what, fmt::format("true {:.3g} estimated {:.3g}", true_error, estimate));
    // Both below a hundredth of the default target: the reference's own error and rounding are
    // then a large part of the "true" one (the seed's crank peaks at the run's end, sampled exactly).
    if (true_error < 1e-5 && estimate < 1e-5) return;
    ASSERT_TRUE(std::isfinite(estimate)) << what;
    EXPECT_LE(estimate, 3 * true_error) << what << ": true " << true_error;
    EXPECT_GE(estimate, true_error / 3) << what << ": true " << true_error;
    ++checked;
  }
};

// run: every link's max |deflection|, |moment| and |stress| at a given count against the run at 16
// times the steps, on three scenes (the damped seed four-bar, the coupled finite-element seed, the
// Ellenbroek rod at constant speed), at steps that resolve the modes carrying the peaks (docs:
// below them Richardson is outside its asymptotic range, and the estimate can be 3x off).
TEST(RunAccuracy, EstimatedErrorsAreWithinAFactorThreeOfTheTrueOnes) {
  struct Case {
    std::string file;
    std::vector<std::string> set;
    long steps;
  };
  const std::vector<Case> cases = {
      {kSeed, {"damping.rayleigh_mass=5", "damping.rayleigh_stiffness=2e-5", "time.end=0.1"}, 3200},
      {kSeedFe, {"damping.rayleigh_mass=5", "damping.rayleigh_stiffness=2e-5", "time.end=0.5"}, 4000},
      {kRod, {"damping.rayleigh_stiffness=2e-5"}, 2000},
  };
  Counter c;
  for (const Case& k : cases) {
    std::vector<std::string> coarse = k.set, fine = k.set;
    coarse.push_back(fmt::format("time.steps={}", k.steps));
    fine.push_back(fmt::format("time.steps={}", 16 * k.steps));
    const RunSummary s = run_at(k.file, coarse, "coarse"), ref = run_at(k.file, fine, "fine");
    ASSERT_TRUE(s.accuracy);
    EXPECT_EQ(s.accuracy->runs.size(), 2u);  // the runs at half and a quarter of the steps
    for (std::size_t i = 0; i < s.links.size(); ++i) {
      const LinkExtremes &l = s.links[i], &r = ref.links[i];
      if (l.rigid) continue;
      const std::string what = k.file.substr(k.file.rfind('/') + 1) + " " + l.name;
      c.check(l.max_deflection, r.max_deflection, l.max_deflection_estimated_error, what + " deflection");
      if (l.has_moment) c.check(l.max_moment, r.max_moment, l.max_moment_estimated_error, what + " moment");
      if (l.has_stress) c.check(l.max_stress, r.max_stress, l.max_stress_estimated_error, what + " stress");
    }
  }
  EXPECT_GE(c.checked, 15);
}

// time.steps: auto: the step chosen meets the target, its estimate says so, and the peaks are within
// the target of the run at 16 times the chosen steps.
TEST(RunAccuracy, AutomaticStepMeetsItsTarget) {
  const std::vector<std::string> set = {"damping.rayleigh_mass=5", "damping.rayleigh_stiffness=2e-5", "time.end=0.1",
                                        "time.steps=auto"};
  Scene scene = load_scene(kSeed, set);
  ASSERT_TRUE(scene.steps_automatic);
  const RunSummary s = run_scene(scene, test::fresh_dir("auto"));
  ASSERT_TRUE(s.accuracy);
  EXPECT_TRUE(s.accuracy->automatic);
  EXPECT_GT(s.steps, 0);
  EXPECT_EQ(s.steps % 8, 0);
  for (const std::string& w : s.warnings) EXPECT_EQ(w.find("accuracy target"), std::string::npos) << w;
  std::vector<std::string> fine = set;
  fine.back() = fmt::format("time.steps={}", 16 * s.steps);
  const RunSummary ref = run_at(kSeed, fine, "fine");
  for (std::size_t i = 0; i < s.links.size(); ++i) {
    const LinkExtremes &l = s.links[i], &r = ref.links[i];
    EXPECT_LE(l.max_deflection_estimated_error, 1e-3) << l.name;
    EXPECT_LE(l.max_stress_estimated_error, 1e-3) << l.name;
    EXPECT_NEAR(l.max_deflection, r.max_deflection, 1e-3 * r.max_deflection) << l.name;
    EXPECT_NEAR(l.max_stress, r.max_stress, 1e-3 * r.max_stress) << l.name;
  }
  RecordProperty("steps", std::to_string(s.steps));
  RecordProperty("first_guess", std::to_string(s.accuracy->first_guess));
}

// The seed's own 30 steps over 3 s: far from the target. One warning for the step, which takes in
// the steps-per-period one (not repeated beside it) and asks for a count.
TEST(RunAccuracy, AGivenCountThatMissesTheTargetWarnsOnce) {
  const RunSummary s = run_at(kSeed, {}, "seed");
  int step_warnings = 0;
  std::string line;
  for (const std::string& w : s.warnings)
    if (w.find("steps per period") != std::string::npos || w.find("accuracy target") != std::string::npos)
      ++step_warnings, line = w;
  EXPECT_EQ(step_warnings, 1);
  EXPECT_NE(line.find("above the accuracy target 0.001"), std::string::npos) << line;
  EXPECT_NE(line.find("fewer than 10 steps per period"), std::string::npos) << line;
  EXPECT_NE(line.find("use time.steps >= "), std::string::npos) << line;
}

// modes: the first three frequencies' range over the revolution at the scene's points (elements)
// against the frozen cycle at 16 times them, on three scenes.
TEST(ModesAccuracy, FrequencyEstimatesAreWithinAFactorThreeOfTheTrueOnes) {
  struct Case {
    std::string file;
    std::vector<std::string> set;
  };
  const std::string cs = "mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 20}";
  const std::vector<Case> cases = {{kSeed, {cs}}, {kSeedFe, {cs}}, {kRod, {}}};
  Counter c;
  for (const Case& k : cases) {
    const Scene scene = load_scene(k.file, k.set);
    CycleOptions o;
    o.angles = 6;
    o.modes = 3;
    o.refined = [&](int factor) {
      std::vector<std::string> s = k.set;
      for (std::string& x : refined_overrides(scene, factor)) s.push_back(x);
      return load_scene(k.file, s);
    };
    ModesTable table, fine_table;
    const CycleSummary s = modes_cycle(scene, o, table);
    ASSERT_TRUE(s.frequencies_not_estimated.empty()) << s.frequencies_not_estimated;
    CycleOptions plain = o;
    plain.refined = {};
    const CycleSummary ref = modes_cycle(o.refined(16), plain, fine_table);
    ASSERT_EQ(s.modes.size(), ref.modes.size());
    for (std::size_t b = 0; b < s.modes.size(); ++b)
      for (std::size_t i = 0; i < s.modes[b].omega_min.size(); ++i) {
        const std::string what = fmt::format("{} {} omega{}", k.file.substr(k.file.rfind('/') + 1), s.modes[b].name, i + 1);
        c.check(s.modes[b].omega_min[i], ref.modes[b].omega_min[i], s.modes[b].omega_min_estimated_error[i], what + " min");
        c.check(s.modes[b].omega_max[i], ref.modes[b].omega_max[i], s.modes[b].omega_max_estimated_error[i], what + " max");
      }
  }
  EXPECT_GE(c.checked, 20);
}

}  // namespace
}  // namespace flexlink
