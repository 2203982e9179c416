// output/Report: report.html is complete when a run succeeds, absent when it fails, bounded in size
// for long runs, and states the exaggeration factor it drew with.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "TestSupport.hpp"
#include "core/Error.hpp"
#include "analyses/Simulation.hpp"
#include "output/MinMaxEnvelope.hpp"
#include "output/ReportSvg.hpp"

namespace fs = std::filesystem;
using namespace flexlink;

namespace {

using test::fresh_dir;
using test::read_file;

const std::string kSeed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";

long count(const std::string& text, const std::string& what) {
  long n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(Report, SeedRunWritesEveryPlotAndStatesItsFactor) {
  const fs::path dir = fresh_dir("seed");
  const RunSummary r = run_scene(load_scene(kSeed), dir, {}, true);
  const std::string html = read_file(dir / "report.html");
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
  EXPECT_NE(html.find("shows 31 of 31 recorded steps"), std::string::npos);
  EXPECT_NE(html.find("Time plots draw every recorded step."), std::string::npos);
  // summary.json is written after the report and lists it.
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(r.files.back(), (dir / "summary.json").string());
  EXPECT_NE(std::find(r.files.begin(), r.files.end(), (dir / "report.html").string()), r.files.end());
  fs::remove_all(dir);
}

TEST(Report, LongRunKeepsAtMost512EvenlySpacedFrames) {
  const fs::path dir = fresh_dir("long");
  run_scene(load_scene(kSeed, {"time.steps=3000", "output.fields=[deflection]"}), dir, {}, true);
  const std::string html = read_file(dir / "report.html");
  // 3001 recorded steps; the stride doubles each time more than 512 frames are held: 1 -> 8,
  // leaving steps 0, 8, ..., 3000 (3000 is a multiple of 8, so the last step is among them).
  EXPECT_NE(html.find("shows 376 of 3001 recorded steps (every 8, plus the last)"), std::string::npos);
  EXPECT_NE(html.find("each run of 8 recorded steps, so no peak is lost"), std::string::npos);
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

TEST(MinMaxEnvelope, ASingleStepSpikeSurvivesDecimation) {
  // 100 001 samples of a slow sine with one step at +5 and one at -7: 512 buckets of 256 samples
  // remain, and both spikes are drawn at full height at their own time. Keeping every 256th sample
  // (what the animation frames do) would have missed both.
  MinMaxEnvelope e(512);
  const long n = 100001, up = 54321, down = 77777;
  for (long i = 0; i < n; ++i) {
    const double t = 1e-4 * static_cast<double>(i);
    e.add(t, i == up ? 5.0 : i == down ? -7.0 : std::sin(t));
  }
  EXPECT_EQ(e.samples(), n);
  EXPECT_LE(e.buckets(), 512u);
  EXPECT_EQ(e.per_bucket(), 256);
  std::vector<double> x, y;
  e.points(x, y);
  EXPECT_LE(x.size(), 2 * e.buckets());
  ASSERT_EQ(x.size(), y.size());
  const auto hi = std::max_element(y.begin(), y.end()), lo = std::min_element(y.begin(), y.end());
  EXPECT_EQ(*hi, 5.0);
  EXPECT_DOUBLE_EQ(x[hi - y.begin()], 1e-4 * up);
  EXPECT_EQ(*lo, -7.0);
  EXPECT_DOUBLE_EQ(x[lo - y.begin()], 1e-4 * down);
  EXPECT_TRUE(std::is_sorted(x.begin(), x.end()));
  EXPECT_NE(up % 256, 0);  // not on the kept grid of a stride-256 sampling
}

TEST(ReportSvg, LengthUnitFollowsTheMagnitude) {
  EXPECT_STREQ(svg::length_unit(0.012).name, "mm");
  EXPECT_STREQ(svg::length_unit(1e-3).name, "mm");
  EXPECT_STREQ(svg::length_unit(4.2e-5).name, "µm");
  EXPECT_EQ(svg::length_unit(4.2e-5).scale, 1e6);
  EXPECT_STREQ(svg::length_unit(3e-8).name, "nm");
  EXPECT_STREQ(svg::length_unit(0.0).name, "mm");
}

namespace {

// The crank angles of the animation's frames (the second number of each frame line).
std::vector<double> frame_angles(const std::string& html) {
  std::vector<double> out;
  const std::string frames = html.substr(html.find("\"frames\": ["));
  static const std::regex line("\n\\[[-0-9.e+]+,([-0-9.e+]+),");
  for (auto it = std::sregex_iterator(frames.begin(), frames.end(), line); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod((*it)[1]));
  return out;
}

}  // namespace

TEST(Report, CrankAngleIsWrappedAndDeflectionUnitsAreLabelled) {
  const fs::path dir = fresh_dir("wrap");
  // 10 s of the seed's acceleration: the crank turns about 7 times.
  run_scene(load_scene(kSeed, {"time.end=10", "time.steps=400"}), dir, {}, true);
  const std::string html = read_file(dir / "report.html");
  const std::vector<double> angles = frame_angles(html);
  ASSERT_GT(angles.size(), 300u);
  double previous = -1;
  int wraps = 0;
  for (double a : angles) {
    EXPECT_GE(a, 0.0);
    EXPECT_LT(a, 360.0);
    wraps += a < previous;
    previous = a;
  }
  EXPECT_GE(wraps, 5);
  EXPECT_EQ(angles.front(), 30.0);
  // Every deflection axis (3 against time, 3 shapes) names its unit; the coupler's millimetres
  // show in mm, the short crank's micrometres in µm.
  const long mm = count(html, "deflection (mm)"), um = count(html, "deflection (µm)");
  EXPECT_EQ(mm + um, 6);
  EXPECT_GE(mm, 1);
  EXPECT_GE(um, 1);
  // 1e4 times stiffer: nothing reaches a millimetre any more.
  run_scene(load_scene(kSeed, {"mechanism.material.E=2e15"}), dir, {}, true);
  const std::string stiff = read_file(dir / "report.html");
  EXPECT_EQ(count(stiff, "deflection (mm)"), 0);
  EXPECT_EQ(count(stiff, "deflection (µm)") + count(stiff, "deflection (nm)"), 6);
  fs::remove_all(dir);
}

TEST(Report, AnimationDrawsGroundGuidesAndBlocksOfEveryMechanismType) {
  struct Case {
    const char* scene;
    long pivots, guides, blocks;
  };
  const Case cases[] = {
      {"vesal_fourbar.yaml", 2, 0, 0},
      {"slider_crank_ellenbroek.yaml", 1, 1, 1},
      {"quick_return_shaper.yaml", 2, 1, 2},  // the ram on its guide, the block in the slotted rocker
      {"linkage_vesal_fourbar.yaml", 2, 0, 0},
      {"linkage_slider_crank_ellenbroek.yaml", 1, 1, 1},
      {"linkage_quick_return_shaper.yaml", 2, 1, 2},
  };
  for (const Case& c : cases) {
    const fs::path dir = fresh_dir("deco");
    run_scene(load_scene(std::string(FLEXLINK_SOURCE_DIR "/input/") + c.scene, {"time.steps=40"}), dir, {}, true);
    const std::string html = read_file(dir / "report.html");
    EXPECT_EQ(count(html, "<path class=\"ground\""), c.pivots) << c.scene;
    EXPECT_EQ(count(html, "<line class=\"guide\""), c.guides) << c.scene;
    EXPECT_EQ(count(html, "<rect class=\"block\""), c.blocks) << c.scene;
    EXPECT_EQ(count(html, "nan"), 0) << c.scene;
    fs::remove_all(dir);
  }
}

// A rigid body of a linkage (the Stephenson six-bar's ternary coupler A, B, E) is drawn as the
// polygon of its points: its outline in its frame (origin A, x towards B) and its pose at every
// frame, which at t = 0 (crank angle 0, as drawn) is A = [0.1, 0] and the angle of A -> B.
TEST(Report, AnimationDrawsTheRigidBodiesOfALinkage) {
  const fs::path dir = fresh_dir("plates");
  run_scene(load_scene(FLEXLINK_SOURCE_DIR "/input/stephenson_sixbar.yaml", {"time.steps=40"}), dir, {}, true);
  const std::string html = read_file(dir / "report.html");
  EXPECT_EQ(count(html, "<polygon class=\"plate\""), 1);
  EXPECT_NE(html.find("<title>coupler</title>"), std::string::npos);
  // The outline: A at the origin, B on the x axis at |AB|, E where the drawing puts it.
  const double ax = 0.1, ay = 0.0, bx = 0.35, by = 0.244948974278, ex = 0.050210266082, ey = 0.193703336049;
  const double phi = std::atan2(by - ay, bx - ax), c = std::cos(phi), s = std::sin(phi);
  const double elx = c * (ex - ax) + s * (ey - ay), ely = -s * (ex - ax) + c * (ey - ay);
  const std::size_t at = html.find("\"plates\": [[");
  ASSERT_NE(at, std::string::npos);
  std::istringstream outline(html.substr(at + 12));
  double v[6];
  char comma;
  for (int i = 0; i < 6; ++i) outline >> v[i] >> comma;
  EXPECT_NEAR(v[0], 0, 1e-9);
  EXPECT_NEAR(v[1], 0, 1e-9);
  EXPECT_NEAR(v[2], std::hypot(bx - ax, by - ay), 1e-8);
  EXPECT_NEAR(v[3], 0, 1e-9);
  EXPECT_NEAR(v[4], elx, 1e-8);
  EXPECT_NEAR(v[5], ely, 1e-8);
  // Frame 0: t, angle, the five links' [ox, oy, theta, [v]], then the plate's [x, y, phi].
  const std::string frames = html.substr(html.find("\"frames\": [\n") + 12);
  const std::string first = frames.substr(0, frames.find('\n'));
  const std::size_t last = first.rfind(",[");
  ASSERT_NE(last, std::string::npos);
  std::istringstream pose(first.substr(last + 2));
  double x = 0, y = 0, angle = 0;
  pose >> x >> comma >> y >> comma >> angle;
  EXPECT_NEAR(x, ax, 1e-6);
  EXPECT_NEAR(y, ay, 1e-6);
  EXPECT_NEAR(angle, phi, 1e-6);
  // The script moves the polygon with the pose.
  EXPECT_NE(html.find("polygon.plate"), std::string::npos);
  EXPECT_EQ(count(html, "nan"), 0);
  fs::remove_all(dir);
}
