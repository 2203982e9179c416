// The run's files: names, headers, precision, nothing non-finite, summary, only what was asked.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "TestSupport.hpp"
#include "core/Error.hpp"

namespace flexlink {
namespace {

using test::fresh_dir;

namespace fs = std::filesystem;

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Output, SeedSceneFilesHaveTheDocumentedColumns) {
  const fs::path dir = fresh_dir("seed_output");
  const RunSummary r = run_scene(load_scene(test::seed_scene_path()), dir);
  std::string expected = "t";
  for (auto [name, n] : {std::pair{"crank", 5}, {"coupler", 13}, {"rocker", 10}})
    for (int j = 1; j <= n; ++j) expected += "," + std::string(name) + "." + std::to_string(j);
  for (const char* f : {"deflection.csv", "moment.csv", "stress.csv"}) {
    const auto lines = lines_of(dir / f);
    ASSERT_EQ(lines.size(), 32u) << f;  // header + t = 0 .. 3 s in 30 steps
    EXPECT_EQ(lines[0], expected) << f;
    for (std::size_t i = 1; i < lines.size(); ++i) {
      EXPECT_EQ(std::count(lines[i].begin(), lines[i].end(), ','), 28) << f;
      EXPECT_EQ(lines[i].find("nan"), std::string::npos);
      EXPECT_EQ(lines[i].find("inf"), std::string::npos);
    }
  }
  EXPECT_EQ(lines_of(dir / "reactions.csv")[0], "t,T,O1.x,O1.y,A.x,A.y,B.x,B.y,O2.x,O2.y");
  // Full double precision: the values read back are the values computed.
  const auto tr = test::run_in_memory(load_scene(test::seed_scene_path()));
  std::stringstream row(lines_of(dir / "deflection.csv")[17]);
  std::string cell;
  std::getline(row, cell, ',');
  EXPECT_EQ(std::stod(cell), tr.t[16]);
  for (int i = 0; i < 28; ++i) {
    std::getline(row, cell, ',');
    EXPECT_EQ(std::stod(cell), tr.u[16][i]) << i;
  }
  // Stress is moment times c / I at the outer fibre.
  auto cells = [](const std::string& line) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::stod(c));
    return v;
  };
  const auto moment = cells(lines_of(dir / "moment.csv")[9]), stress = cells(lines_of(dir / "stress.csv")[9]);
  ASSERT_EQ(moment.size(), stress.size());
  for (std::size_t i = 1; i < moment.size(); ++i) EXPECT_DOUBLE_EQ(stress[i], moment[i] * (0.004 / 2e-10)) << i;
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(r.steps, 30);
  EXPECT_EQ(r.solver, "banded (auto)");
  // Nothing partial is left behind.
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string()[0] == '.', false);
}

TEST(Output, OnlyRequestedFieldsAndEveryKthStep) {
  const fs::path dir = fresh_dir("subset_output");
  run_scene(load_scene(test::seed_scene_path(), {"output.fields=[deflection]", "output.every=7"}), dir);
  EXPECT_TRUE(fs::exists(dir / "deflection.csv"));
  EXPECT_FALSE(fs::exists(dir / "moment.csv"));
  EXPECT_FALSE(fs::exists(dir / "stress.csv"));
  EXPECT_FALSE(fs::exists(dir / "reactions.csv"));
  const auto lines = lines_of(dir / "deflection.csv");
  ASSERT_EQ(lines.size(), 1u + 6u);  // t = 0, 0.7, 1.4, 2.1, 2.8 and the last step, 3.0
  EXPECT_EQ(lines.back().substr(0, 2), "3,");
}

TEST(Output, ChosenLinksAndPointsOnly) {
  const fs::path dir = fresh_dir("points_output");
  run_scene(load_scene(test::seed_scene_path(), {"output.points=[coupler.7, crank.3]"}), dir);
  for (const char* f : {"deflection.csv", "moment.csv", "stress.csv"})
    EXPECT_EQ(lines_of(dir / f)[0], "t,coupler.7,crank.3") << f;
  const auto tr = test::run_in_memory(load_scene(test::seed_scene_path()));
  std::stringstream row(lines_of(dir / "deflection.csv")[11]);
  std::string t, c7, c3;
  std::getline(row, t, ','), std::getline(row, c7, ','), std::getline(row, c3, ',');
  EXPECT_EQ(std::stod(c7), tr.u[10][5 + 6]);
  EXPECT_EQ(std::stod(c3), tr.u[10][2]);

  const fs::path dir2 = fresh_dir("links_output");
  run_scene(load_scene(test::seed_scene_path(), {"output.links=[rocker]", "output.fields=[deflection, moment]"}), dir2);
  EXPECT_EQ(lines_of(dir2 / "moment.csv")[0], "t,rocker.1,rocker.2,rocker.3,rocker.4,rocker.5,rocker.6,rocker.7,"
                                              "rocker.8,rocker.9,rocker.10");
  EXPECT_FALSE(fs::exists(dir2 / "stress.csv"));
  auto error = [](std::vector<std::string> o) {
    try {
      run_scene(load_scene(test::seed_scene_path(), o), fresh_dir("bad_points"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error({"output.points=[coupler.14]"}), "--set output.points: 'output.points[0]': the coupler has points 1 to 13");
  EXPECT_NE(error({"output.links=[copler]"}).find("did you mean 'coupler'"), std::string::npos);
}

TEST(Output, ExplodingStateStopsTheRunAndWritesNothing) {
  const fs::path dir = fresh_dir("exploding");
  // Newmark with gamma < 1/2 is refused; an unstable variant is forced through beta = 0 with a
  // huge step instead: central-difference-like, far past its limit.
  try {
    run_scene(load_scene(test::seed_scene_path(), {"integrator.beta=1e-9", "time.steps=30"}), dir);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("step "), std::string::npos) << what;
    EXPECT_NE(what.find("(t = "), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(dir / "deflection.csv"));
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
}

}  // namespace
}  // namespace flexlink
