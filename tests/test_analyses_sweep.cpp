// The scene-level analyses: steady refuses a drive law without a steady state, writes the cycle with
// run's columns; a sweep on several threads equals the serial one; speed ranges parse.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "TestSupport.hpp"
#include "analyses/SteadyRun.hpp"
#include "app/SpeedRange.hpp"
#include "core/Error.hpp"

namespace flexlink {
namespace {

using test::read_file;

namespace fs = std::filesystem;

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
  // No step count given: chosen for the accuracy target (analyses/Accuracy), no longer the scene's dt.
  EXPECT_TRUE(s.steps_automatic);
  EXPECT_EQ(s.steps % 8, 0);
  EXPECT_LE(s.rho_estimated_error * s.rho, s.accuracy_target);
  const std::string deflection = read_file(dir / "deflection.csv");
  EXPECT_EQ(deflection.substr(0, deflection.find(',')), "t");
  EXPECT_NE(deflection.find("rod.11"), std::string::npos);
  const std::string summary = read_file(dir / "summary.json");
  EXPECT_NE(summary.find("\"verdict\": \"stable\""), std::string::npos);
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  EXPECT_GT(s.links[1].peak_deflection, 0.0);
}

// The undamped centred slider-crank started at dead centre: its periodic deflection is odd in t, so
// u(0) is 0 to rounding. The closing residual is measured against each part's size over the cycle,
// not against that vanishing u(0) (which gave 3.6 for a cycle that closes to 1e-15 m).
TEST(AnalysesSweep, ClosingResidualOfACycleThatStartsAtZeroDeflection) {
  const fs::path dir = test::fresh_dir("out");
  const CycleSummary s = steady_scene(load_scene(kScene), dir, {});
  EXPECT_EQ(s.verdict, "undamped-neutral");
  EXPECT_LT(s.residual, 1e-10);
  std::istringstream csv(read_file(dir / "deflection.csv"));
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  double u0 = 0;
  std::stringstream fields(first);
  std::string f;
  std::getline(fields, f, ',');  // t
  while (std::getline(fields, f, ',')) u0 = std::max(u0, std::abs(std::stod(f)));
  EXPECT_LT(u0, 1e-12 * s.links[1].peak_deflection) << "u(0) " << u0;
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
  const std::string a = read_file(base / "sweep1" / "sweep.csv"), b = read_file(base / "sweep3" / "sweep.csv");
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

// summary.json against the directory, as tests/cli/check_output_integrity.sh checks run's: every
// listed file exists with its bytes and rows (lines after the header), nothing else is there, no
// hidden file is left.
void expect_listed_set(const fs::path& dir) {
  const YAML::Node s = YAML::LoadFile((dir / "summary.json").string());
  ASSERT_TRUE(s["files"].IsSequence());
  std::set<std::string> listed, present;
  for (const YAML::Node& f : s["files"]) {
    const std::string name = f["name"].as<std::string>();
    listed.insert(name);
    ASSERT_TRUE(fs::exists(dir / name)) << name;
    EXPECT_EQ(fs::file_size(dir / name), f["bytes"].as<std::size_t>()) << name;
    if (f["rows"]) {
      const std::string text = read_file(dir / name);
      EXPECT_EQ(static_cast<long>(std::count(text.begin(), text.end(), '\n')) - 1, f["rows"].as<long>()) << name;
    }
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(name[0], '.') << "hidden file left: " << name;
    if (name != "summary.json") present.insert(name);
  }
  EXPECT_EQ(listed, present);
}

TEST(AnalysesSweep, SteadyModesAndSweepPublishOneCompleteSetEach) {
  const fs::path dir = fs::temp_directory_path() / "flexlink_tests" / "cycle_sets";
  fs::remove_all(dir);
  const Scene scene = load_scene(kScene, kDamped);
  CycleOptions o;
  o.steps_per_revolution = 120;
  o.angles = 12;
  o.report = true;
  const CycleSummary st = steady_scene(scene, dir, o);
  expect_listed_set(dir);
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  EXPECT_TRUE(fs::exists(dir / "stress.csv"));
  EXPECT_EQ(st.files.back(), (dir / "summary.json").string());
  // Rows: one recorded row per step of the revolution and t = 0.
  EXPECT_NE(read_file(dir / "summary.json").find("\"rows\": 121"), std::string::npos);
  // modes into the same directory, no report: nothing of the steady set is left.
  o.report = false;
  modes_scene(scene, dir, o);
  expect_listed_set(dir);
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  EXPECT_FALSE(fs::exists(dir / "deflection.csv"));
  EXPECT_FALSE(fs::exists(dir / "stress.csv"));
  EXPECT_NE(read_file(dir / "summary.json").find("\"rows\": 12"), std::string::npos);
  // A sweep with the report, then steady again without it.
  SweepOptions so;
  so.speeds = parse_speed_range("100:140:20");
  so.cycle = o;
  so.cycle.report = true;
  sweep_scene(kScene, kDamped, dir, so);
  expect_listed_set(dir);
  EXPECT_FALSE(fs::exists(dir / "modes.csv"));
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  o.report = false;
  steady_scene(scene, dir, o);
  expect_listed_set(dir);
  EXPECT_FALSE(fs::exists(dir / "sweep.csv"));
  EXPECT_FALSE(fs::exists(dir / "report.html"));
}

TEST(AnalysesSweep, ABusyDirectoryOrAnAbandonedSweepLeavesThePreviousSet) {
  const fs::path dir = fs::temp_directory_path() / "flexlink_tests" / "cycle_busy";
  fs::remove_all(dir);
  const Scene scene = load_scene(kScene, kDamped);
  CycleOptions o;
  o.steps_per_revolution = 60;
  o.angles = 6;
  modes_scene(scene, dir, o);
  const std::string before = read_file(dir / "summary.json"), csv_before = read_file(dir / "modes.csv");
  {  // another process's lock on the directory (the lock every run takes)
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    // flock locks belong to the open file description: a second open in this process conflicts too.
    try {
      steady_scene(scene, dir, o);
      ADD_FAILURE() << "a busy directory was written";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("another flexlink run is writing"), std::string::npos) << e.what();
    }
    SweepOptions so;
    so.speeds = {100, 120};
    so.cycle = o;
    EXPECT_THROW(sweep_scene(kScene, kDamped, dir, so), Error);
    ::close(fd);
  }
  EXPECT_EQ(read_file(dir / "summary.json"), before);
  // A sweep abandoned after its first speed (an interrupt: on_done throws) writes nothing.
  SweepOptions so;
  so.speeds = {100, 120, 140};
  so.jobs = 1;
  so.cycle = o;
  so.cycle.report = true;
  EXPECT_THROW(sweep_scene(kScene, kDamped, dir, so, [](int, int) { throw Error("stop"); }), Error);
  EXPECT_EQ(read_file(dir / "summary.json"), before);
  EXPECT_EQ(read_file(dir / "modes.csv"), csv_before);
  expect_listed_set(dir);
}

// Three speeds' worth of results with one link whose single mode's band is 90..110 rad/s at every
// speed: k omega meets its middle 100 at omega = 100 / k.
std::vector<CycleSummary> constant_band(const std::vector<double>& speeds) {
  std::vector<CycleSummary> r;
  for (double w : speeds) {
    CycleSummary s;
    s.omega = w;
    LinkCycle crank;
    crank.name = "crank";
    crank.rigid = true;
    LinkCycle rod;
    rod.name = "rod";
    s.links = {crank, rod};
    s.modes = {ModeSet{.name = "rod", .links = {1}, .omega_min = {90}, .omega_max = {110}}};
    r.push_back(s);
  }
  return r;
}

TEST(AnalysesSweep, CampbellCrossingsWhereAHarmonicMeetsTheBand) {
  const auto x = campbell_crossings(constant_band({10, 20, 30, 40, 50, 60}), 12);
  // k = 2..10 give 100/k in [10, 60]: 50 (on a speed), 33.33, 25, 20, 16.67, 14.29, 12.5, 11.11, 10.
  ASSERT_EQ(x.size(), 9u);
  EXPECT_EQ(x[0].k, 2);
  EXPECT_DOUBLE_EQ(x[0].omega, 50.0);
  EXPECT_EQ(x[1].k, 3);
  EXPECT_NEAR(x[1].omega, 100.0 / 3, 1e-12);  // the middle is constant: linear interpolation is exact
  EXPECT_NEAR(x[1].frequency, 100.0, 1e-12);
  EXPECT_EQ(x[1].link, "rod");
  EXPECT_EQ(x[1].mode, 1);
  EXPECT_DOUBLE_EQ(x[1].band_min, 90.0);
  EXPECT_DOUBLE_EQ(x[1].band_max, 110.0);
  EXPECT_EQ(x.back().k, 10);
  EXPECT_DOUBLE_EQ(x.back().omega, 10.0);
  EXPECT_TRUE(campbell_crossings(constant_band({10, 20, 30, 40, 50, 60}), 1).empty());
}

TEST(AnalysesSweep, UnstableZonesAreRunsOfUnstableSpeeds) {
  auto r = constant_band({1, 2, 3, 4, 5, 6});
  const char* v[] = {"stable", "parametrically unstable", "parametrically unstable", "stable", "resonant", "undamped-neutral"};
  for (std::size_t i = 0; i < r.size(); ++i) r[i].verdict = v[i];
  const auto z = unstable_zones(r);
  ASSERT_EQ(z.size(), 2u);
  EXPECT_EQ(z[0], std::make_pair(2.0, 3.0));
  EXPECT_EQ(z[1], std::make_pair(5.0, 5.0));
}

TEST(AnalysesSweep, SweepReportHasTheStabilityChartAndTheCampbellDiagram) {
  const fs::path dir = fs::temp_directory_path() / "flexlink_tests" / "sweep_report";
  fs::remove_all(dir);
  SweepOptions so;
  // The rod's first frequency is about 830 rad/s: k omega crosses it for k = 6..8 in 100..140 rad/s.
  so.speeds = parse_speed_range("100:140:10");
  so.cycle.steps_per_revolution = 90;
  so.cycle.angles = 8;
  so.cycle.report = true;
  so.harmonics = 10;
  const auto results = sweep_scene(kScene, kDamped, dir, so);
  const auto crossings = campbell_crossings(results, so.harmonics);
  ASSERT_FALSE(crossings.empty());
  const std::string html = read_file(dir / "report.html");
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = html.find(what); at != std::string::npos; at = html.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<svg class=\"plot sweep-peak\""), 1u);
  EXPECT_EQ(count("<svg class=\"plot stability\""), 1u);
  EXPECT_EQ(count("<svg class=\"plot campbell\""), 1u);  // the rod; the crank is rigid
  EXPECT_EQ(count("<line class=\"hline\""), 1u);          // rho = 1
  EXPECT_EQ(count("<polygon class=\"band\""), 3u);        // three modes
  EXPECT_EQ(count("<polyline class=\"guide\""), 10u);     // k = 1..10
  EXPECT_EQ(count("<tr class=\"crossing\">"), crossings.size());
  EXPECT_EQ(count("<circle class=\"marker\""), crossings.size());
  // No non-finite number written as text (a word such as "resonant" holds "nan": whole tokens only).
  for (const std::string bad : {"nan", "inf"})
    for (std::size_t at = html.find(bad); at != std::string::npos; at = html.find(bad, at + 1)) {
      const bool word = (at > 0 && std::isalpha(static_cast<unsigned char>(html[at - 1]))) ||
                        (at + 3 < html.size() && std::isalpha(static_cast<unsigned char>(html[at + 3])));
      EXPECT_TRUE(word) << html.substr(at > 40 ? at - 40 : 0, 80);
    }
  const YAML::Node s = YAML::LoadFile((dir / "summary.json").string());
  ASSERT_EQ(s["crossings"].size(), crossings.size());
  EXPECT_EQ(s["crossings"][0]["k"].as<int>(), crossings[0].k);
  EXPECT_DOUBLE_EQ(s["crossings"][0]["omega"].as<double>(), crossings[0].omega);
  EXPECT_EQ(s["harmonics"].as<int>(), 10);
  EXPECT_TRUE(s["unstable_zones"].IsSequence());
  expect_listed_set(dir);
}

// A lumped_fd link so fine that lambda_max / lambda_1 (about 0.16 N^4) exceeds what double precision
// holds: its first frequency is refused with the reason, not written; at 500 points it is resolved
// and equals the pinned-pinned value (pi/L)^2 sqrt(EI/(rho A)) of input/slider_crank_ellenbroek.yaml's
// rod (0.3 m, d = 6 mm steel) to the lumped model's error, -pi^2/(12 N^2) relative.
TEST(AnalysesSweep, ModesRefuseAFrequencyBeyondDoublePrecision) {
  CycleOptions o;
  o.angles = 2;
  o.modes = 1;
  ModesTable table;
  const Scene fine = load_scene(kScene, {"mechanism.links.rod.mass_points=6000", "model.geometric_stiffness=false",
                                         "mechanism.drive.omega=1e-3"});
  try {
    modes_cycle(fine, o, table);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("link rod is not resolved in double precision"), std::string::npos)
        << e.what();
  }
  const Scene resolved = load_scene(kScene, {"mechanism.links.rod.mass_points=500", "model.geometric_stiffness=false",
                                             "mechanism.drive.omega=1e-3"});
  const CycleSummary s = modes_cycle(resolved, o, table);
  ASSERT_EQ(s.links.size(), 2u);
  ASSERT_EQ(s.modes.size(), 1u);
  EXPECT_EQ(s.modes[0].name, "rod");
  const double pi = std::numbers::pi, d = 6e-3, L = 0.3;
  const double EI = 2.0e11 * pi * std::pow(d, 4) / 64, rhoA = 7870 * pi * d * d / 4;
  const double exact = std::pow(pi / L, 2) * std::sqrt(EI / rhoA);
  EXPECT_NEAR(s.modes[0].omega_min.at(0) / exact - 1, -pi * pi / (12.0 * 501 * 501), 2e-6);
  // A consistent mass has no Gershgorin bound: the check is not made, the frequencies are written.
  const Scene fe = load_scene(FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek_fe.yaml");
  const CycleSummary f = modes_cycle(fe, o, table);
  ASSERT_EQ(f.links.size(), 2u);
  ASSERT_EQ(f.modes.size(), 1u);
  ASSERT_FALSE(f.modes[0].omega_min.empty());
  EXPECT_GT(f.modes[0].omega_min[0], 0.0);
}

// Finite-element links joined at their hinges form one coupled system: modes and sweep give its
// frequencies (named by its links), equal to the eigenvalues of the whole assembled M, K, where
// independent links would each have their own.
TEST(AnalysesSweep, CoupledLinksGiveTheWholeSystemsFrequencies) {
  const std::string fe = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml";
  const std::vector<std::string> at_speed = {"mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 20}"};
  const Scene scene = load_scene(fe, at_speed);
  CycleOptions o;
  o.angles = 4;
  o.modes = 3;
  ModesTable table;
  const CycleSummary s = modes_cycle(scene, o, table);
  ASSERT_EQ(s.modes.size(), 1u);
  EXPECT_EQ(s.modes[0].name, "crank+coupler+rocker");
  EXPECT_EQ(s.modes[0].links, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(s.modes[0].coupled());
  ASSERT_EQ(s.modes[0].omega_min.size(), 3u);
  Model model = build_model(scene);
  ASSERT_EQ(table.t.size(), 4u);
  for (std::size_t j = 0; j < table.t.size(); ++j) {
    model.system->set_time(table.t[j]);
    SparseMatrix M = model.system->pattern(), K = model.system->pattern();
    model.system->assemble(1.0, 0.0, 0.0, M);
    model.system->assemble(0.0, 0.0, 1.0, K);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(K), Eigen::MatrixXd(M),
                                                                  Eigen::EigenvaluesOnly);
    ASSERT_EQ(table.omega[j][0].size(), 3u);
    for (int i = 0; i < 3; ++i) {
      const double w = table.omega[j][0][i], lambda = es.eigenvalues()[i];
      EXPECT_NEAR(w * std::abs(w), lambda, 1e-10 * std::abs(lambda)) << "instant " << j << " mode " << i + 1;
      EXPECT_LE(s.modes[0].omega_min[i], w);
      EXPECT_GE(s.modes[0].omega_max[i], w);
    }
  }
  // The files name the coupled system: modes.csv's columns and summary.json's "coupled".
  const fs::path dir = test::fresh_dir("out");
  o.report = true;
  modes_scene(scene, dir / "modes", o);
  const std::string csv = read_file(dir / "modes" / "modes.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "crank_deg,t,crank+coupler+rocker.omega1,crank+coupler+rocker.omega2,crank+coupler+rocker.omega3");
  const YAML::Node summary = YAML::LoadFile((dir / "modes" / "summary.json").string());
  const YAML::Node coupled = summary["coupled"]["crank+coupler+rocker"];
  ASSERT_TRUE(coupled) << read_file(dir / "modes" / "summary.json");
  EXPECT_EQ(coupled["links"].size(), 3u);
  EXPECT_DOUBLE_EQ(coupled["omega_min"][0].as<double>(), s.modes[0].omega_min[0]);
  EXPECT_FALSE(summary["links"]["crank"]["omega_min"]);  // no frequency of its own
  EXPECT_NE(read_file(dir / "modes" / "report.html").find("crank+coupler+rocker"), std::string::npos);
  // A sweep: the coupled system's frequency columns and its Campbell crossings.
  SweepOptions w;
  w.speeds = {10, 20, 40};
  w.jobs = 1;
  w.cycle.angles = 4;
  w.cycle.modes = 2;
  w.cycle.steps_per_revolution = 64;
  w.cycle.report = true;
  const std::vector<CycleSummary> r = sweep_scene(fe, at_speed, dir / "sweep", w);
  ASSERT_EQ(r.size(), 3u);
  const std::string sweep = read_file(dir / "sweep" / "sweep.csv");
  const std::string header = sweep.substr(0, sweep.find('\n'));
  EXPECT_NE(header.find(",crank+coupler+rocker.omega1_min,crank+coupler+rocker.omega1_max,"), std::string::npos) << header;
  EXPECT_NE(header.find(",coupler.max_abs_stress,"), std::string::npos) << header;
  EXPECT_EQ(r[1].modes[0].omega_min[0], s.modes[0].omega_min[0]);  // the same speed, the same instants
  const auto crossings = campbell_crossings(r, 40);
  ASSERT_FALSE(crossings.empty());  // 40 x 40 rad/s is far above the first frequency
  EXPECT_EQ(crossings.front().link, "crank+coupler+rocker");
}

}  // namespace
}  // namespace flexlink
