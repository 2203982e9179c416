// The analysis registry (analyses/Analysis): steady, modes and sweep as entries the CLI iterates;
// check() refuses what cannot run before any output exists; run() through the registry gives the
// numbers of the analysis called directly; the cancel token stops modes between frozen instants.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <stdexcept>

#include "TestSupport.hpp"
#include "analyses/Analysis.hpp"
#include "core/Error.hpp"

namespace flexlink {
namespace {

namespace fs = std::filesystem;
const std::string kScene = FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml";

TEST(AnalysisRegistry, TheConstantSpeedAnalysesInTheOrderOfTheHelp) {
  std::vector<std::string> names;
  for (const auto& a : analyses()) names.push_back(a->name());
  EXPECT_EQ(names, (std::vector<std::string>{"steady", "modes", "sweep"}));
  ASSERT_NE(find_analysis("modes"), nullptr);
  EXPECT_FALSE(find_analysis("modes")->shooting());
  EXPECT_TRUE(find_analysis("steady")->shooting());
  EXPECT_EQ(find_analysis("fatigue-not-yet"), nullptr);
}

TEST(AnalysisRegistry, CheckRefusesAnotherDriveLawBeforeAnyOutput) {
  const Scene seed = load_scene(test::seed_scene_path());
  const fs::path dir = test::fresh_dir("refused");
  AnalysisContext c{.scene = seed, .scene_file = seed.file, .overrides = {}, .out_dir = dir, .cycle = {},
                    .sweep = {}, .cancel = {}, .progress = {}};
  for (const auto& a : analyses()) EXPECT_THROW(a->check(c), InputError) << a->name();
  EXPECT_FALSE(fs::exists(dir));
}

TEST(AnalysisRegistry, SteadyThroughTheRegistryEqualsTheDirectCall) {
  const Scene scene = load_scene(kScene);
  const fs::path dir = test::fresh_dir("steady");
  CycleOptions o;
  o.steps_per_revolution = 48;
  AnalysisContext c{.scene = scene, .scene_file = scene.file, .overrides = {}, .out_dir = dir / "registry",
                    .cycle = o, .sweep = {}, .cancel = {}, .progress = {}};
  const Analysis& steady = *find_analysis("steady");
  steady.check(c);
  const AnalysisResult r = steady.run(c);
  ASSERT_FALSE(r.files.empty());
  EXPECT_EQ(r.files.back(), (dir / "registry" / "summary.json").string());
  const CycleSummary direct = steady_scene(scene, dir / "direct", o);
  const YAML::Node a = YAML::LoadFile((dir / "registry" / "summary.json").string());
  EXPECT_EQ(a["links"]["rod"]["max_abs_deflection"].as<double>(), direct.links[1].peak_deflection);
  EXPECT_EQ(a["rho"].as<double>(), direct.rho);
  // The CLI's lines: the speed, then the rod's peaks, then where it wrote.
  ASSERT_EQ(r.lines.size(), 3u);
  EXPECT_NE(r.lines[1].find("rod"), std::string::npos);
  EXPECT_NE(r.lines[2].find("wrote"), std::string::npos);
}

TEST(AnalysisRegistry, CancelStopsModesBetweenFrozenInstantsAndPublishesNothing) {
  const Scene scene = load_scene(kScene);
  const fs::path dir = test::fresh_dir("modes");
  CycleOptions o;
  o.angles = 50;
  int asked = 0;
  AnalysisContext c{.scene = scene, .scene_file = scene.file, .overrides = {}, .out_dir = dir, .cycle = o,
                    .sweep = {},
                    .cancel = CancelToken([&asked] { return ++asked > 3; },
                                          [](const std::string& where) { throw std::runtime_error(where); }),
                    .progress = {}};
  try {
    find_analysis("modes")->run(c);
    FAIL() << "not cancelled";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "during the modes analysis");
  }
  EXPECT_EQ(asked, 4);  // asked once per frozen instant, stopped at the fourth
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "modes.csv"));
}

}  // namespace
}  // namespace flexlink
