// The scene-level analyses: steady refuses a drive law without a steady state, writes the cycle with
// run's columns; a sweep on several threads equals the serial one; speed ranges parse.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "TestSupport.hpp"
#include "analyses/SteadyRun.hpp"
#include "core/Error.hpp"

namespace flexlink {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kScene = FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml";
const std::vector<std::string> kDamped = {"damping.rayleigh_mass=40", "damping.rayleigh_stiffness=1e-6"};

TEST(AnalysesSweep, SteadyRefusesADriveLawWithoutSteadyState) {
  const Scene seed = load_scene(test::seed_scene_path());
  try {
    steady_scene(seed, fs::temp_directory_path() / "flexlink_tests" / "refused", {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("constant_speed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vesal_fourbar.yaml:"), std::string::npos) << e.what();
  }
}

TEST(AnalysesSweep, SteadyWritesTheCycleWithRunsColumns) {
  const fs::path dir = fs::temp_directory_path() / "flexlink_tests" / "steady_cycle";
  fs::remove_all(dir);
  const Scene scene = load_scene(kScene, kDamped);
  const CycleSummary s = steady_scene(scene, dir, {});
  EXPECT_EQ(s.verdict, "stable");
  EXPECT_EQ(s.steps, 720);
  const std::string deflection = slurp(dir / "deflection.csv");
  EXPECT_EQ(deflection.substr(0, deflection.find(',')), "t");
  EXPECT_NE(deflection.find("rod.11"), std::string::npos);
  const std::string summary = slurp(dir / "summary.json");
  EXPECT_NE(summary.find("\"verdict\": \"stable\""), std::string::npos);
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  EXPECT_GT(s.links[1].peak_deflection, 0.0);
}

TEST(AnalysesSweep, ParallelSweepEqualsSerial) {
  SweepOptions o;
  o.speeds = parse_speed_range("100:160:20");
  ASSERT_EQ(o.speeds.size(), 4u);
  o.cycle.steps_per_revolution = 120;
  o.cycle.angles = 8;
  const fs::path base = fs::temp_directory_path() / "flexlink_tests";
  o.jobs = 1;
  sweep_scene(kScene, kDamped, base / "sweep1", o);
  o.jobs = 3;
  sweep_scene(kScene, kDamped, base / "sweep3", o);
  const std::string a = slurp(base / "sweep1" / "sweep.csv"), b = slurp(base / "sweep3" / "sweep.csv");
  EXPECT_EQ(a, b);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 5);
}

TEST(AnalysesSweep, SpeedRanges) {
  const auto rpm = parse_speed_range("600:1200:300rpm");
  ASSERT_EQ(rpm.size(), 3u);
  EXPECT_NEAR(rpm[0], 600 * std::numbers::pi / 30, 1e-12);
  EXPECT_THROW(parse_speed_range("10:5:1"), InputError);
  EXPECT_THROW(parse_speed_range("10:x:1"), InputError);
  EXPECT_THROW(parse_speed_range("10:20"), InputError);
  EXPECT_THROW(parse_speed_range("0:20:1"), InputError);
}

}  // namespace
}  // namespace flexlink
