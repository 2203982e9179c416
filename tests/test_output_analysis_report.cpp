// output/AnalysisReport on plain numbers: the sweep's speed axes follow the unit the speeds were
// given in; a stiff link's Campbell diagram draws the harmonics up to its band; deflection axes in
// the unit run's report would choose for the same magnitude (svg::length_unit).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "TestSupport.hpp"
#include "output/AnalysisReport.hpp"
#include "output/ReportSvg.hpp"

namespace fs = std::filesystem;
using namespace flexlink;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Three speeds, one link with a deflection peak (no stress) and one mode band [lo, hi] (rad/s).
SweepReport sweep(double w0, double w1, double band_lo, double band_hi, double peak) {
  SweepReport r;
  r.scene_name = "synthetic";
  r.omega = {w0, 0.5 * (w0 + w1), w1};
  r.rho = {0.5, 0.5, 0.5};
  r.links.push_back({.name = "rod", .has_stress = false, .peak = {peak, 1.5 * peak, peak}});
  r.campbell.push_back({.name = "rod", .omega_min = {{band_lo, band_lo, band_lo}}, .omega_max = {{band_hi, band_hi, band_hi}}});
  r.harmonics = 10;
  return r;
}

}  // namespace

TEST(AnalysisReport, SweepSpeedAxesInRpmWhenGivenInRpm) {
  const fs::path dir = test::fresh_dir("analysis_report_rpm");
  fs::create_directories(dir);
  SweepReport r = sweep(100, 120, 830, 850, 2e-3);
  r.rpm = true;
  write_sweep_report(dir, r);
  std::string html = test::read_file(dir / "report.html");
  EXPECT_EQ(count(html, "crank speed (rpm)"), 3u);  // peak, stability chart, Campbell diagram
  EXPECT_EQ(count(html, "crank speed (rad/s)"), 0u);
  // The x axis spans the speeds in rpm: 100 rad/s = 954.93 rpm, 120 rad/s = 1145.9 rpm; its ticks
  // are round rpm values inside that range (1000 and 1100), none near the rad/s numbers.
  EXPECT_NE(html.find(">1000<"), std::string::npos);
  EXPECT_NE(html.find(">1100<"), std::string::npos);
  EXPECT_EQ(html.find(">110<"), std::string::npos);
  r.rpm = false;
  write_sweep_report(dir, r);
  html = test::read_file(dir / "report.html");
  EXPECT_EQ(count(html, "crank speed (rad/s)"), 3u);
  EXPECT_EQ(count(html, "crank speed (rpm)"), 0u);
  fs::remove_all(dir);
}

TEST(AnalysisReport, StiffLinkCampbellHarmonicsReachItsBand) {
  const fs::path dir = test::fresh_dir("analysis_report_campbell");
  fs::create_directories(dir);
  // A band at 9000..9500 rad/s, speeds 140..150 rad/s: K omega = 1500 rad/s at most. The plot
  // reaches 1.1 x 9500 = 10450 rad/s, which the harmonic k = ceil(10450 / 140) = 75 reaches at the
  // lowest speed; beyond K = 10 every 2nd harmonic ((75 - 10 + 59) / 60 = 2).
  write_sweep_report(dir, sweep(140, 150, 9000, 9500, 2e-3));
  const std::string html = test::read_file(dir / "report.html");
  const int k_top = static_cast<int>(std::ceil(1.1 * 9500 / 140));
  ASSERT_EQ(k_top, 75);
  EXPECT_NE(html.find("k ω, k = 1..10, 12, 14, .., 74<"), std::string::npos);
  const std::size_t guides = count(html, "<polyline class=\"guide\"");
  EXPECT_GT(guides, 30u);  // 1..10, then 12, 14, .., 74: 42
  EXPECT_LT(guides, 71u);
  // The highest harmonic drawn passes the band: 74 x 140 = 10360 rad/s > 9500.
  EXPECT_NE(html.find(">74ω<"), std::string::npos);
  // A band below K omega keeps the ten harmonics of --harmonics.
  write_sweep_report(dir, sweep(140, 150, 830, 850, 2e-3));
  EXPECT_EQ(count(test::read_file(dir / "report.html"), "<polyline class=\"guide\""), 10u);
  fs::remove_all(dir);
}

TEST(AnalysisReport, DeflectionUnitIsRunsForTheSameMagnitude) {
  const fs::path dir = test::fresh_dir("analysis_report_unit");
  fs::create_directories(dir);
  // 4.2 micrometres: run's report labels its deflection axes in µm for it.
  ASSERT_STREQ(svg::length_unit(4.2e-6).name, "µm");
  write_sweep_report(dir, sweep(100, 120, 830, 850, 2.8e-6));  // the largest peak: 1.5 x 2.8 = 4.2 µm
  EXPECT_NE(test::read_file(dir / "report.html").find("max |v| (µm)"), std::string::npos);
  SteadyReport s;
  s.scene_name = "synthetic";
  s.verdict = "stable";
  s.rho = 0.5;
  CycleCurves c;
  c.name = "rod";
  c.crank_deg = {0, 120, 240};
  c.deflection = {1e-6, 4.2e-6, 2e-6};
  c.deflection_point = {3, 3, 3};
  s.links.push_back(c);
  write_steady_report(dir, s);
  const std::string html = test::read_file(dir / "report.html");
  EXPECT_NE(html.find("max |v| (µm)"), std::string::npos);
  EXPECT_NE(html.find("rod: peak 4.2 µm at 120.0°"), std::string::npos);
  EXPECT_EQ(html.find("(mm)"), std::string::npos);
  fs::remove_all(dir);
}
