// output/ReportLoads: the animation of report.html draws the springs, dampers and process loads at
// the positions and values of the run's rigid state, checked against closed-form kinematics and the
// scenes' load tables; a scene without loads draws none of it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "TestSupport.hpp"
#include "analyses/Simulation.hpp"

namespace fs = std::filesystem;
using namespace flexlink;

namespace {

constexpr double kPi = std::numbers::pi;

long count(const std::string& text, const std::string& what) {
  long n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A nested list of numbers as the report writes a frame: [t, angle, [link...], ..., [loads...]].
struct Item {
  double value = 0;
  std::vector<Item> items;
};
Item parse(const std::string& s, std::size_t& at) {
  Item it;
  if (s[at] != '[') {
    std::size_t used = 0;
    it.value = std::stod(s.substr(at, 40), &used);
    at += used;
    return it;
  }
  ++at;
  while (s[at] != ']') {
    it.items.push_back(parse(s, at));
    if (s[at] == ',') ++at;
  }
  ++at;
  return it;
}

// Every frame of the animation data.
std::vector<Item> frames_of(const std::string& html) {
  std::vector<Item> out;
  std::size_t at = html.find("\"frames\": [\n");
  if (at == std::string::npos) return out;
  at += 12;
  while (html[at] == '[') {
    out.push_back(parse(html, at));
    if (html[at] != ',') break;
    at += 2;  // ",\n"
  }
  return out;
}

// The press force of input/slider_crank_press.yaml at crank angle a (deg): its table, periodic.
double press_force(double a) {
  a = std::fmod(a, 360.0);
  if (a < 0) a += 360.0;
  if (a <= 300) return 0;
  if (a <= 330) return -1500 * (a - 300) / 30;
  if (a <= 355) return -1500;
  return -1500 * (360 - a) / 5;  // back to the first row (0 deg, 0 N) a turn later
}

}  // namespace

// The press: the return spring between the ram (the slider) and the ground point (-0.1, 0), the
// press force on the ram. Offset 0, crank r = 0.05 m, rod l = 0.2 m, theta = 60 t: the ram is at
// x = r cos(theta) + sqrt(l^2 - r^2 sin^2(theta)), y = 0 at every frame.
TEST(ReportLoads, PressDrawsItsSpringAndForceWhereTheRunPutsThem) {
  const fs::path dir = test::fresh_dir("press");
  run_scene(load_scene(FLEXLINK_SOURCE_DIR "/input/slider_crank_press.yaml"), dir, {}, true);
  const std::string html = test::read_file(dir / "report.html");
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(count(html, "<polyline class=\"spring\""), 1);
  EXPECT_EQ(count(html, "<circle class=\"anchor\" cx=\"-0.1\" cy=\"0\""), 1);
  EXPECT_EQ(count(html, "<path class=\"force\""), 1);
  EXPECT_EQ(count(html, "<path class=\"torque\""), 0);
  EXPECT_NE(html.find("\"springs\": [1], \"loads\": [0]"), std::string::npos);
  // The largest force shown is the table's 1500 N (frames every 2 deg reach its flat top); the
  // legend's arrow is the 1-2-5 number below it.
  EXPECT_NE(html.find("= 1000 N (largest 1500 N)"), std::string::npos);
  EXPECT_EQ(count(html, "nan"), 0);
  EXPECT_EQ(count(html, "inf,"), 0);

  std::smatch m;
  ASSERT_TRUE(std::regex_search(html, m, std::regex("shows (\\d+) of (\\d+) recorded steps \\(every (\\d+)")));
  const long shown = std::stol(m[1]), stride = std::stol(m[3]);
  EXPECT_EQ(std::stol(m[2]), 1441);
  const std::vector<Item> frames = frames_of(html);
  ASSERT_EQ(static_cast<long>(frames.size()), shown);
  const double t_end = 0.20943951023931953, dt = t_end / 1440, r = 0.05, l = 0.2;
  int loaded = 0, full = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Item& f = frames[i];
    const double t = i + 1 == frames.size() ? t_end : static_cast<double>(i) * stride * dt;
    ASSERT_NEAR(f.items[0].value, t, 5e-6 * t) << i;  // written with 6 significant digits
    ASSERT_EQ(f.items.size(), 2u + 2u + 1u) << i;  // t, angle, crank, rod, the loads
    const std::vector<Item>& q = f.items.back().items;
    ASSERT_EQ(q.size(), 8u) << i;  // spring a (ram), b (ground); the force's point and components
    const double theta = 60 * t, s = r * std::sin(theta);
    const double x = r * std::cos(theta) + std::sqrt(l * l - s * s);
    EXPECT_NEAR(q[0].value, x, 1e-6) << i;
    EXPECT_NEAR(q[1].value, 0.0, 1e-9) << i;
    EXPECT_EQ(q[2].value, -0.1) << i;
    EXPECT_EQ(q[3].value, 0.0) << i;
    EXPECT_NEAR(q[4].value, x, 1e-6) << i;
    EXPECT_NEAR(q[5].value, 0.0, 1e-9) << i;
    const double F = press_force(theta * 180 / kPi);
    EXPECT_NEAR(q[6].value, F, 1e-3) << i << " at " << theta * 180 / kPi << " deg";
    EXPECT_EQ(q[7].value, 0.0) << i;
    loaded += F != 0;
    full += F == -1500;
  }
  EXPECT_GT(loaded, 20);  // the press stroke is in the frames, not only zeros
  EXPECT_GT(full, 10);
  fs::remove_all(dir);
}

// A torque on the seed's rocker (a table over the crank angle) and a spring from a station of the
// coupler to the ground: the torque drawn at the rocker's middle, the spring's end at the station,
// both from the link's pose in the same frame; the torque's value from its table at the frame's
// crank angle.
TEST(ReportLoads, TorqueAtTheMiddleOfItsLinkAndSpringAtItsStation) {
  const fs::path dir = test::fresh_dir("torque");
  run_scene(load_scene(test::seed_scene_path(),
                       {"mechanism.loads={brake: {link: rocker, torque: {angle_deg: [0, 180], values: [2, -3]}}}",
                        "mechanism.springs={tie: {between: [{link: coupler, at: 0.4}, {ground: [0.35, 0.5]}], "
                        "stiffness: 100}}"}),
            dir, {}, true);
  const std::string html = test::read_file(dir / "report.html");
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(count(html, "<polyline class=\"spring\""), 1);
  EXPECT_EQ(count(html, "<path class=\"torque\""), 1);
  EXPECT_EQ(count(html, "<text class=\"torque\""), 1);
  EXPECT_EQ(count(html, "<path class=\"force\""), 0);
  EXPECT_NE(html.find("\"springs\": [1], \"loads\": [1]"), std::string::npos);
  const std::vector<Item> frames = frames_of(html);
  ASSERT_EQ(frames.size(), 31u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Item& f = frames[i];
    ASSERT_EQ(f.items.size(), 2u + 3u + 1u) << i;
    const std::vector<Item>& coupler = f.items[3].items;
    const std::vector<Item>& rocker = f.items[4].items;
    const std::vector<Item>& q = f.items.back().items;
    ASSERT_EQ(q.size(), 4u + 3u) << i;
    const double ct = coupler[2].value, rt = rocker[2].value;
    EXPECT_NEAR(q[0].value, coupler[0].value + 0.4 * std::cos(ct), 1e-6) << i;
    EXPECT_NEAR(q[1].value, coupler[1].value + 0.4 * std::sin(ct), 1e-6) << i;
    EXPECT_EQ(q[2].value, 0.35);
    EXPECT_EQ(q[3].value, 0.5);
    EXPECT_NEAR(q[4].value, rocker[0].value + 0.3 * std::cos(rt), 1e-6) << i;
    EXPECT_NEAR(q[5].value, rocker[1].value + 0.3 * std::sin(rt), 1e-6) << i;
    const double a = f.items[1].value;  // crank angle, deg, in [0, 360)
    const double T = a <= 180 ? 2 - 5 * a / 180 : -3 + 5 * (a - 180) / 180;
    EXPECT_NEAR(q[6].value, T, 1e-4) << i << " at " << a << " deg";
  }
  EXPECT_EQ(count(html, "nan"), 0);
  fs::remove_all(dir);
}

TEST(ReportLoads, ASceneWithoutLoadsDrawsNone) {
  const fs::path dir = test::fresh_dir("seed");
  run_scene(load_scene(test::seed_scene_path()), dir, {}, true);
  const std::string html = test::read_file(dir / "report.html");
  ASSERT_FALSE(html.empty());
  for (const char* what : {"class=\"spring\"", "class=\"force\"", "class=\"torque\"", "class=\"anchor\"",
                           "\"springs\"", "loads-legend", "D.springs"})
    EXPECT_EQ(count(html, what), 0) << what;
  // The links' entries close every frame: nothing after the rocker's.
  for (const Item& f : frames_of(html)) EXPECT_EQ(f.items.size(), 2u + 3u);
  fs::remove_all(dir);
}
