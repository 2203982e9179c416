// The result pipeline's defects, each with the value that was wrong:
//  - a drive given as omega_rpm reached run but not steady/modes/sweep (the steady state re-read
//    the drive's YAML and wanted `omega`): the analyses read the typed drive (Scene::drive);
//  - steady and sweep had two rules for whether a link has a stress peak (sweep reported a stress
//    peak on a scene whose output asks only for deflection): one rule, output/Fields.hpp;
//  - a resonant speed has no periodic solution, so no peak: null in summary.json (steady wrote 0).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "TestSupport.hpp"
#include "analyses/SteadyRun.hpp"
#include "core/Error.hpp"
#include "output/ResultDoc.hpp"

namespace flexlink {
namespace {

namespace fs = std::filesystem;
const std::string kScene = FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml";
const std::string kRpm = "mechanism.drive={law: constant_speed, theta0_deg: 0, omega_rpm: 300}";

TEST(ResultPipeline, DriveGivenInRpmReachesTheConstantSpeedAnalyses) {
  const Scene rpm = load_scene(kScene, {kRpm});
  EXPECT_EQ(constant_speed(rpm), 300 * 2 * std::numbers::pi / 60.0);  // the mechanism's own conversion
  CycleOptions o;
  o.steps_per_revolution = 48;
  o.angles = 6;
  const fs::path dir = test::fresh_dir("rpm_steady");
  const CycleSummary s = steady_scene(rpm, dir / "steady", o);
  EXPECT_EQ(s.omega, 10 * std::numbers::pi);
  EXPECT_GT(s.links[1].peak_deflection, 0.0);
  // The same cycle as the drive given in rad/s with the very same double.
  const Scene rad = load_scene(kScene, {"mechanism.drive.omega=31.415926535897931"});
  ASSERT_EQ(constant_speed(rad), constant_speed(rpm));
  const CycleSummary r = steady_scene(rad, dir / "rad", o);
  EXPECT_EQ(r.links[1].peak_deflection, s.links[1].peak_deflection);
  EXPECT_EQ(r.rho, s.rho);
  const CycleSummary m = modes_scene(rpm, dir / "modes", o);
  ASSERT_FALSE(m.modes.empty());
  EXPECT_GT(m.modes.front().omega_min.front(), 0.0);
  // A sweep of an rpm scene sets each speed in rad/s (omega and omega_rpm exclude each other).
  SweepOptions so;
  so.speeds = {30.0, 31.0};
  so.cycle = o;
  const std::vector<CycleSummary> w = sweep_scene(kScene, {kRpm}, dir / "sweep", so);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].omega, 30.0);
  EXPECT_EQ(w[1].omega, 31.0);
}

TEST(ResultPipeline, SteadyAndSweepAgreeOnTheStressPeakRule) {
  const std::vector<std::string> deflection_only = {"output.fields=[deflection]"};
  CycleOptions o;
  o.steps_per_revolution = 64;
  o.angles = 6;
  const fs::path dir = test::fresh_dir("stress_rule");
  const CycleSummary steady = steady_scene(load_scene(kScene, deflection_only), dir / "steady", o);
  SweepOptions so;
  so.speeds = {150.0};
  so.cycle = o;
  const std::vector<CycleSummary> sweep = sweep_scene(kScene, deflection_only, dir / "sweep", so);
  ASSERT_EQ(sweep.size(), 1u);
  ASSERT_EQ(steady.links.size(), sweep[0].links.size());
  for (std::size_t k = 0; k < steady.links.size(); ++k) {
    const LinkCycle &a = steady.links[k], &b = sweep[0].links[k];
    EXPECT_FALSE(a.has_stress) << a.name;
    EXPECT_FALSE(b.has_stress) << b.name;  // was true: 2.47e8 Pa reported for the rod
    EXPECT_EQ(a.peak_deflection, b.peak_deflection) << a.name;
    EXPECT_EQ(a.peak_deflection_point, b.peak_deflection_point) << a.name;
    // The crank angle of the same step: steady takes the system's time, the sweep the step's
    // drift-free time, equal to rounding.
    EXPECT_NEAR(a.peak_deflection_deg, b.peak_deflection_deg, 1e-9) << a.name;
  }
  // With stress asked for, both report the same stress peak.
  const CycleSummary full = steady_scene(load_scene(kScene), dir / "steady_full", o);
  const std::vector<CycleSummary> wide = sweep_scene(kScene, {}, dir / "sweep_full", so);
  EXPECT_TRUE(full.links[1].has_stress);
  EXPECT_TRUE(wide[0].links[1].has_stress);
  EXPECT_EQ(full.links[1].peak_stress, wide[0].links[1].peak_stress);
  EXPECT_NEAR(full.links[1].peak_stress_deg, wide[0].links[1].peak_stress_deg, 1e-9);
  const YAML::Node sw = YAML::LoadFile((dir / "sweep" / "summary.json").string());
  EXPECT_TRUE(sw["links"]["rod"]["max_abs_deflection"]);
  EXPECT_FALSE(sw["links"]["rod"]["max_abs_stress"]);
}

TEST(ResultPipeline, NoPeakAtAResonantSpeedIsNull) {
  CycleSummary s;
  s.omega = 150;
  s.verdict = "resonant";
  LinkCycle l;
  l.name = "rod";
  l.has_stress = true;
  l.peak_deflection = l.peak_deflection_deg = l.peak_stress = l.peak_stress_deg = NAN;
  s.links.push_back(l);
  const YAML::Node d = YAML::Load(cycle_document("scene.yaml", s, "steady").json());
  for (const char* key : {"max_abs_deflection", "point", "crank_deg", "max_abs_stress", "stress_point", "stress_crank_deg"})
    EXPECT_TRUE(d["links"]["rod"][key].IsNull()) << key;  // steady wrote 0
}

TEST(ResultPipeline, DocumentNumbersReadBackExactly) {
  ResultDoc d = ResultDoc::object();
  d["third"] = 1.0 / 3.0;
  d["negative_zero"] = -0.0;
  d["inf"] = INFINITY;
  d["list"] = std::vector<double>{0.1, 2.5e-300};
  d["name"] = "a \"quoted\"\nname";
  d["nested"]["deeper"]["deepest"] = 7;
  const YAML::Node y = YAML::Load(d.json());
  EXPECT_EQ(y["third"].as<double>(), 1.0 / 3.0);
  EXPECT_EQ(d.json().find("-0"), std::string::npos);
  EXPECT_TRUE(y["inf"].IsNull());
  EXPECT_EQ(y["list"][1].as<double>(), 2.5e-300);
  EXPECT_EQ(y["name"].as<std::string>(), "a \"quoted\"\nname");
  EXPECT_EQ(y["nested"]["deeper"]["deepest"].as<int>(), 7);
}

}  // namespace
}  // namespace flexlink
