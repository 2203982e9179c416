// output/Report: report.html is complete when a run succeeds, absent when it fails, bounded in size
// for long runs, and states the exaggeration factor it drew with.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/Error.hpp"
#include "analyses/Simulation.hpp"

namespace fs = std::filesystem;
using namespace flexlink;

namespace {

const std::string kSeed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("flexlink-test-report-" + name);
  fs::remove_all(dir);
  return dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

long count(const std::string& text, const std::string& what) {
  long n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(Report, SeedRunWritesEveryPlotAndStatesItsFactor) {
  const fs::path dir = fresh_dir("seed");
  const RunSummary r = run_scene(load_scene(kSeed), dir, {}, true);
  const std::string html = read(dir / "report.html");
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(count(html, "<svg class=\"plot deflection-time\""), 3);
  EXPECT_EQ(count(html, "<svg class=\"plot shape\""), 3);
  EXPECT_EQ(count(html, "<svg class=\"plot stress\""), 3);
  EXPECT_EQ(count(html, "<svg class=\"plot torque\""), 1);
  EXPECT_EQ(count(html, "nan"), 0);
  EXPECT_EQ(count(html, "inf,"), 0);
  EXPECT_EQ(count(html, "http://www.w3.org/2000/svg"), count(html, "<svg "));  // namespaces only, no fetch
  // 31 recorded steps: all kept, so the largest drawn deflection is the run's largest. The factor
  // is the largest 1-2-5 number not above a tenth of the shortest link (0.3 m) over it.
  double vmax = 0;
  for (const auto& l : r.links) vmax = std::max(vmax, l.max_deflection);
  const double target = 0.1 * 0.3 / vmax;
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  const double factor = target >= 5 * p ? 5 * p : target >= 2 * p ? 2 * p : p;
  EXPECT_NE(html.find("Deflection exaggerated " + std::to_string(static_cast<long>(factor)) + " times"),
            std::string::npos);
  EXPECT_NE(html.find("show 31 of 31 recorded steps"), std::string::npos);
  // summary.json is written after the report and lists it.
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(r.files.back(), (dir / "summary.json").string());
  EXPECT_NE(std::find(r.files.begin(), r.files.end(), (dir / "report.html").string()), r.files.end());
  fs::remove_all(dir);
}

TEST(Report, LongRunKeepsAtMost512EvenlySpacedFrames) {
  const fs::path dir = fresh_dir("long");
  run_scene(load_scene(kSeed, {"time.steps=3000", "output.fields=[deflection]"}), dir, {}, true);
  const std::string html = read(dir / "report.html");
  // 3001 recorded steps; the stride doubles each time more than 512 frames are held: 1 -> 8,
  // leaving steps 0, 8, ..., 3000 (3000 is a multiple of 8, so the last step is among them).
  EXPECT_NE(html.find("show 376 of 3001 recorded steps (every 8, plus the last)"), std::string::npos);
  const std::string frames = html.substr(html.find("\"frames\": ["));
  EXPECT_EQ(count(frames.substr(0, frames.find("]};")), "\n["), 376);  // one frame per line
  fs::remove_all(dir);
}

TEST(Report, FailedRunLeavesNoReport) {
  const fs::path dir = fresh_dir("failed");
  // A non-Grashof linkage that assembles at t = 0 but not later in the motion.
  const Scene s = load_scene(kSeed, {"mechanism.links.crank.length=0.5", "mechanism.links.coupler.length=0.4"});
  EXPECT_THROW(run_scene(s, dir, {}, true), KinematicsError);
  ASSERT_TRUE(fs::is_directory(dir));
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(Report, OptionsAreChecked) {
  const fs::path dir = fresh_dir("options");
  const Scene s = load_scene(kSeed, {"output.report.instants=[4.0]"});
  try {
    run_scene(s, dir, {}, true);
    FAIL() << "an instant after the end was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--set output.report.instants: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is after the end of the motion (3 s)"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}
