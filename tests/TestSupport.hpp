#pragma once
// Helpers shared by the tests: scenes from text, the seed scene, trajectories in memory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/Scene.hpp"
#include "analyses/Simulation.hpp"

namespace flexlink::test {

inline std::string seed_scene_path() { return FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml"; }

// Writes `text` to a file named after the running test and returns its path.
inline std::string write_scene(const std::string& text, const std::string& suffix = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() / "flexlink_tests";
  std::filesystem::create_directories(dir);
  const auto path = dir / (std::string(info->test_suite_name()) + "_" + info->name() + suffix + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

// An output directory for the running test, named after it and `name`, removed if it exists.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() / "flexlink_tests" /
                   (std::string(info->test_suite_name()) + "_" + info->name() + "_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

// The whole content of a file (empty when it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Deflections of all DOFs at every step (row 0 is t = 0).
struct Trajectory {
  std::vector<double> t;
  std::vector<Vector> u;
};

inline Trajectory run_in_memory(const Scene& scene) {
  Model model = build_model(scene);
  Trajectory tr;
  simulate(scene, model, [&](const State& s, const RigidState&) {
    tr.t.push_back(s.t);
    tr.u.push_back(s.u);
  });
  return tr;
}

inline Trajectory run_in_memory(const std::vector<std::string>& overrides) {
  return run_in_memory(load_scene(seed_scene_path(), overrides));
}

// max over time and DOFs of |a - b| / max |b|.
inline double relative_difference(const Trajectory& a, const Trajectory& b) {
  double diff = 0, scale = 0;
  for (std::size_t n = 0; n < b.u.size(); ++n) {
    diff = std::max(diff, (a.u[n] - b.u[n]).cwiseAbs().maxCoeff());
    scale = std::max(scale, b.u[n].cwiseAbs().maxCoeff());
  }
  return diff / scale;
}

}  // namespace flexlink::test
