// The seed scene's outputs are kept number for number: tests/reference/seed30/ holds the 30-step
// CSV files written by the code before the elastic-model redesign (commit 39cd491), and for 3000
// steps a 64-bit FNV-1a hash over the bits of every double of the four CSV files (in the order
// deflection, moment, stress, reactions; rows after the header, left to right) plus a few values.
// Every value must be bitwise equal, whatever the text formatting.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "TestSupport.hpp"

namespace flexlink {
namespace {

namespace fs = std::filesystem;

// The numbers of a CSV file after its header row, row by row.
std::vector<double> numbers(const fs::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) out.push_back(std::strtod(cell.c_str(), nullptr));
  }
  return out;
}

std::string header(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

std::uint64_t fnv1a(const std::vector<std::vector<double>>& files, long& count) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  count = 0;
  for (const auto& values : files)
    for (double x : values) {
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      for (int b = 0; b < 8; ++b) {
        h ^= (bits >> (8 * b)) & 0xffu;
        h *= 0x100000001b3ull;
      }
      ++count;
    }
  return h;
}

fs::path run_seed(long steps) {
  const fs::path dir = fs::temp_directory_path() / ("flexlink_reference_" + std::to_string(steps));
  fs::remove_all(dir);
  const Scene scene = load_scene(test::seed_scene_path(), {"time.steps=" + std::to_string(steps)});
  run_scene(scene, dir);
  return dir;
}

const char* kFiles[] = {"deflection.csv", "moment.csv", "stress.csv", "reactions.csv"};

TEST(SeedReference, ThirtyStepsAreBitwiseTheReferenceCsvFiles) {
  const fs::path dir = run_seed(30);
  const fs::path ref = fs::path(FLEXLINK_SOURCE_DIR) / "tests/reference/seed30";
  for (const char* f : kFiles) {
    EXPECT_EQ(header(dir / f), header(ref / f)) << f;
    const std::vector<double> got = numbers(dir / f), want = numbers(ref / f);
    ASSERT_EQ(got.size(), want.size()) << f;
    long differ = 0;
    for (std::size_t i = 0; i < got.size(); ++i)
      differ += std::memcmp(&got[i], &want[i], sizeof(double)) != 0;
    EXPECT_EQ(differ, 0) << f << ": values not bitwise equal";
  }
  fs::remove_all(dir);
}

TEST(SeedReference, ThreeThousandStepsHashToTheReference) {
  const fs::path dir = run_seed(3000);
  std::vector<std::vector<double>> files;
  for (const char* f : kFiles) files.push_back(numbers(dir / f));
  long count = 0;
  const std::uint64_t h = fnv1a(files, count);
  EXPECT_EQ(count, 291097);
  EXPECT_EQ(h, 0xde7574171ebb8b47ull);
  // A few values of the last row, as written by the reference run (for a readable failure).
  const std::vector<double>& deflection = files[0];
  const std::size_t row = deflection.size() - 29;  // t + 28 DOFs
  EXPECT_EQ(deflection[row], 3.0);
  EXPECT_EQ(deflection[row + 1], 4.3749720529356727e-06);
  EXPECT_EQ(deflection[row + 2], 8.8010142476913896e-06);
  const std::vector<double>& stress = files[2];
  EXPECT_EQ(stress[stress.size() - 28], -1281156.1218120381);
  const std::vector<double>& reactions = files[3];
  EXPECT_EQ(reactions[reactions.size() - 9], 0.076469167371130478);  // drive torque T at t = 3 s
  fs::remove_all(dir);
}

}  // namespace
}  // namespace flexlink
