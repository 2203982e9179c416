// Results an engineer can trust: overrides that change a scheme, time in revolutions, speeds in
// rpm, echoed text kept to one line, numbers that read back exactly, the summary's file list, and a
// report that draws nothing for a rigid link.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "TestSupport.hpp"
#include "core/Error.hpp"
#include "output/OutputDirectory.hpp"

namespace fs = std::filesystem;

namespace flexlink {
namespace {

using test::fresh_dir;
using test::read_file;

const std::string kSource = FLEXLINK_SOURCE_DIR;

TEST(Printable, EscapesControlCharactersAndCutsLongText) {
  EXPECT_EQ(printable("a\nb\tc\rd\x01" "e\x7f"), "a\\nb\\tc\\rd\\x01e\\x7f");
  EXPECT_EQ(printable("plain ü text"), "plain ü text");
  const std::string cut = printable(std::string(300, 'x'), 80);
  EXPECT_EQ(cut, std::string(80, 'x') + "... (300 characters)");
}

// Every shipped scene uses Newmark with beta and gamma: a --set to another scheme must build it,
// not fail on the old scheme's keys.
TEST(Overrides, ChangingTheIntegratorTypeStartsItsMapAfresh) {
  for (const char* name : {"vesal_fourbar", "fourbar_crossed", "slider_crank_ellenbroek", "quick_return_shaper"}) {
    const std::string file = kSource + "/input/" + name + ".yaml";
    for (const char* type : {"hht", "generalized_alpha", "wilson_theta", "rk4", "central_difference"}) {
      const Scene s = load_scene(file, {std::string("integrator.type=") + type});
      EXPECT_NO_THROW(build_model(s)) << name << " with " << type;
    }
    // Keys given with --set for the new scheme are kept (before or after the type).
    const Scene a = load_scene(file, {"integrator.alpha=-0.1", "integrator.type=hht"});
    EXPECT_NE(build_model(a).integrator->name().find("-0.1"), std::string::npos) << name;
    const Scene b = load_scene(file, {"integrator.type=hht", "integrator.alpha=-0.2"});
    EXPECT_NE(build_model(b).integrator->name().find("-0.2"), std::string::npos) << name;
    // The same type keeps the file's keys.
    const Scene c = load_scene(file, {"integrator.type=newmark", "integrator.gamma=0.6"});
    EXPECT_NO_THROW(build_model(c));
  }
}

TEST(Overrides, ChangingTheDriveLawStartsItsMapAfresh) {
  const Scene s = load_scene(test::seed_scene_path(),
                             {"mechanism.drive.law=constant_speed", "mechanism.drive.omega_rpm=60"});
  EXPECT_NO_THROW(build_model(s));
}

TEST(Overrides, AnErrorInAMapAnOverrideCreatedNamesTheOverride) {
  try {
    const Scene s = load_scene(test::seed_scene_path(), {"integrator.type=hht", "integrator.alpha=0.5"});
    build_model(s);
    FAIL() << "alpha = 0.5 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set integrator.alpha: ", 0), 0u) << e.what();
  }
  try {
    const Scene s = load_scene(test::seed_scene_path(), {"integrator.type=hht"});
    (void)s;
    const Scene t = load_scene(test::seed_scene_path(), {"integrator.type=hht", "integrator.rho_inf=0.5"});
    build_model(t);
    FAIL() << "rho_inf accepted by hht";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set integrator.rho_inf: ", 0), 0u) << e.what();
  }
}

TEST(Overrides, ADeepPathIsRefusedWithoutRecursion) {
  std::string path = "a";
  for (int i = 0; i < 40000; ++i) path += ".a";
  try {
    load_scene(test::seed_scene_path(), {path + "=1"});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("more than 16 components"), std::string::npos) << what;
    EXPECT_LT(what.size(), 300u);  // the path is cut, not echoed whole
  }
}

// time: {revolutions, steps_per_revolution} for a constant-speed drive; omega_rpm = 2 pi / 60 rad/s.
TEST(Time, RevolutionsOfAConstantSpeedDrive) {
  const std::string file = kSource + "/input/slider_crank_ellenbroek.yaml";
  const Scene a = load_scene(file);
  const Scene b = load_scene(file, {"time={revolutions: 3, steps_per_revolution: 720}"});
  EXPECT_EQ(b.steps, 2160);
  EXPECT_DOUBLE_EQ(b.t_end, a.t_end);  // the file gives 3 turns at 150 rad/s: 6 pi / 150 s
  const Scene c = load_scene(
      file, {"mechanism.drive={law: constant_speed, omega_rpm: 1432.3944878270580}", "time={revolutions: 3, steps_per_revolution: 720}"});
  EXPECT_NEAR(c.t_end, a.t_end, 1e-15);
  // The motion is the same: omega_rpm 1432.39... is 150 rad/s.
  Model m = build_model(c);
  m.system->set_time(c.t_end / 4);
  const double angle_rpm = m.system->rigid().drive_angle;
  Model n = build_model(a);
  n.system->set_time(a.t_end / 4);
  EXPECT_NEAR(angle_rpm, n.system->rigid().drive_angle, 1e-12);
  EXPECT_NEAR(angle_rpm, 3 * std::numbers::pi / 2, 1e-12);
}

// CSV and summary numbers: the shortest text that reads back exactly, never "-0".
TEST(Numbers, CsvTimesReadBackExactlyAndHaveNoNegativeZero) {
  const fs::path dir = fresh_dir("numbers");
  run_scene(load_scene(test::seed_scene_path(), {"time.steps=30"}), dir);
  std::ifstream in(dir / "deflection.csv");
  std::string line;
  std::getline(in, line);  // header
  long row = 0;
  while (std::getline(in, line)) {
    const std::string t = line.substr(0, line.find(','));
    // Shortest: formatting the value read back gives the same text (fmt's "{}" is the shortest
    // round-trip form), and it reads back to a double that prints the same.
    EXPECT_EQ(fmt::format("{}", std::strtod(t.c_str(), nullptr)), t);
    EXPECT_EQ(line.find(",-0,"), std::string::npos) << line;
    EXPECT_NE(line.rfind(",-0"), line.size() - 3) << line;
    ++row;
  }
  EXPECT_EQ(row, 31);
  const std::string csv = read_file(dir / "deflection.csv");
  EXPECT_NE(csv.find("\n0.1,"), std::string::npos);  // t = 0.1 s is written "0.1"
  EXPECT_EQ(csv.find("0.10000000000000001"), std::string::npos);
}

// summary.json lists every other file of its run with its size and rows, and is valid JSON.
TEST(Summary, ListsEveryFileWithBytesAndRows) {
  const fs::path dir = fresh_dir("summary");
  const RunSummary r = run_scene(load_scene(test::seed_scene_path(), {"time.steps=30"}), dir, {}, true);
  const YAML::Node s = YAML::LoadFile((dir / "summary.json").string());
  ASSERT_TRUE(s["files"].IsSequence());
  std::size_t listed = 0;
  for (const YAML::Node& f : s["files"]) {
    const fs::path p = dir / f["name"].as<std::string>();
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_EQ(f["bytes"].as<std::uintmax_t>(), fs::file_size(p));
    if (p.extension() == ".csv") {
      std::ifstream in(p);
      long lines = 0;
      for (std::string l; std::getline(in, l);) ++lines;
      EXPECT_EQ(f["rows"].as<long>(), lines - 1) << p;
    }
    ++listed;
  }
  std::size_t present = 0;
  for (const auto& e : fs::directory_iterator(dir)) present += e.path().filename() != "summary.json";
  EXPECT_EQ(listed, present);
  EXPECT_EQ(listed, 5u);  // four CSV files and the report
  EXPECT_EQ(r.files.back(), (dir / "summary.json").string());
}

// A run that fails leaves the previous run's set as it was; a later run with fewer files removes
// the earlier run's others.
TEST(OutputDirectory, AFailedRunKeepsThePreviousSetAndALaterRunReplacesIt) {
  const fs::path dir = fresh_dir("replace");
  run_scene(load_scene(test::seed_scene_path(), {"time.steps=30"}), dir, {}, true);
  const std::string before = read_file(dir / "summary.json");
  EXPECT_THROW(run_scene(load_scene(test::seed_scene_path(), {"time.steps=30"}), dir,
                         [](long step) {
                           if (step == 10) throw Error("stop");
                         }),
               Error);
  EXPECT_EQ(read_file(dir / "summary.json"), before);
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  run_scene(load_scene(test::seed_scene_path(), {"time.steps=30", "output.fields=[deflection]"}), dir);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"deflection.csv", "summary.json"}));
}

TEST(OutputDirectory, ASecondWriterIsRefused) {
  const fs::path dir = fresh_dir("lock");
  OutputDirectory first(dir);
  try {
    OutputDirectory second(dir);
    FAIL() << "two runs hold the same directory";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("another flexlink run is writing into this output directory"),
              std::string::npos);
  }
}

// A rigid link has no points: the report draws no deflection, shape or stress plot for it and its
// summary line says "rigid" (not "max |v| = 0 at point 0").
TEST(Report, RigidLinkHasNoPlotsAndIsCalledRigid) {
  const fs::path dir = fresh_dir("rigid");
  run_scene(load_scene(kSource + "/input/slider_crank_ellenbroek.yaml", {"time.steps=60"}), dir, {}, true);
  const std::string html = read_file(dir / "report.html");
  EXPECT_EQ(html.find("crank: deflection"), std::string::npos);
  EXPECT_EQ(html.find("crank: deflected shape"), std::string::npos);
  EXPECT_EQ(html.find("crank: stress"), std::string::npos);
  EXPECT_NE(html.find("rod: deflection against time"), std::string::npos);
  EXPECT_NE(html.find("<td>crank</td><td>rigid</td>"), std::string::npos);
  EXPECT_EQ(html.find("at point 0"), std::string::npos);
}

}  // namespace
}  // namespace flexlink
