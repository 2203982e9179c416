// Rainflow counting (fatigue/Rainflow): ASTM E1049-85's worked example, and periodic histories
// counted from their largest peak.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "fatigue/Rainflow.hpp"

namespace flexlink {
namespace {

// Total count per range.
std::map<double, double> counts_by_range(const std::vector<RainflowCycle>& cycles) {
  std::map<double, double> m;
  for (const RainflowCycle& c : cycles) m[c.range()] += c.count;
  return m;
}

// ASTM E1049-85, Fig. 6 (rainflow counting): the history -2, 1, -3, 5, -1, 3, -4, 4, -2 (its
// reversals) gives ranges 3 (0.5 cycle), 4 (1.5), 6 (0.5), 8 (1.0), 9 (0.5), Table 4.
TEST(FatigueRainflow, AstmExample) {
  const std::vector<double> h{-2, 1, -3, 5, -1, 3, -4, 4, -2};
  const auto cycles = rainflow(h);
  const std::map<double, double> expected{{3, 0.5}, {4, 1.5}, {6, 0.5}, {8, 1.0}, {9, 0.5}};
  EXPECT_EQ(counts_by_range(cycles), expected);
  // The same history sampled finely (linear between the reversals, runs of equal values) counts the same.
  std::vector<double> fine;
  for (std::size_t i = 0; i + 1 < h.size(); ++i)
    for (int j = 0; j < 7; ++j) fine.push_back(h[i] + (h[i + 1] - h[i]) * j / 7.0);
  fine.push_back(h.back());
  fine.insert(fine.begin() + 10, fine[10]);
  EXPECT_EQ(turning_points(fine), h);
  EXPECT_EQ(counts_by_range(rainflow(fine)), expected);
  // The means: the whole cycle of range 8 is -4..4 (mean 0), the half cycle of 9 is 5..-4.
  for (const RainflowCycle& c : cycles) {
    if (c.range() == 8 && c.count == 1) EXPECT_EQ(c.mean(), 0.0);
    if (c.range() == 9) EXPECT_EQ(c.mean(), 0.5);
  }
}

// (range, mean, count) of every cycle, sorted: the count as a multiset.
std::vector<std::tuple<double, double, double>> signature(const std::vector<RainflowCycle>& cycles) {
  std::vector<std::tuple<double, double, double>> s;
  for (const RainflowCycle& c : cycles) s.emplace_back(c.range(), c.mean(), c.count);
  std::sort(s.begin(), s.end());
  return s;
}

TEST(FatigueRainflow, PeriodicCycleHasOnlyWholeCyclesWhereverItStarts) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> value(-10, 10);
  std::vector<std::vector<double>> histories{{-2, 1, -3, 5, -1, 3, -4, 4, -2}};
  for (int n : {5, 12, 40, 101}) {
    std::vector<double> h(n);
    for (double& x : h) x = std::round(value(gen) * 4) / 4;  // quarter steps: ties and plateaus occur
    histories.push_back(h);
  }
  // A ringing cycle: a sinusoid with a faster ripple on it, finely sampled.
  std::vector<double> ring;
  for (int k = 0; k < 360; ++k)
    ring.push_back(3 + 5 * std::sin(2 * M_PI * k / 360.0) + 0.8 * std::sin(2 * M_PI * 7 * k / 360.0 + 0.3));
  histories.push_back(ring);
  for (const auto& h : histories) {
    const auto reference = rainflow_periodic(h);
    ASSERT_FALSE(reference.empty());
    double largest = 0;
    for (const RainflowCycle& c : reference) {
      EXPECT_EQ(c.count, 1.0);
      largest = std::max(largest, c.range());
    }
    // The largest range is the period's whole span.
    EXPECT_EQ(largest, *std::max_element(h.begin(), h.end()) - *std::min_element(h.begin(), h.end()));
    for (std::size_t r = 1; r < h.size(); ++r) {
      std::vector<double> rotated(h.begin() + static_cast<long>(r), h.end());
      rotated.insert(rotated.end(), h.begin(), h.begin() + static_cast<long>(r));
      EXPECT_EQ(signature(rainflow_periodic(rotated)), signature(reference)) << "rotation " << r << " of " << h.size();
    }
  }
  // The ASTM history as a period (its last -2 followed by its first): rearranged to start at 5, the
  // reversals 5, -1, 3, -4, 4, -2, 1, -3, 5 close the cycles -1..3, -2..1, 4..-3 and 5..-4 (counted by hand).
  const std::map<double, double> periodic{{3, 1}, {4, 1}, {7, 1}, {9, 1}};
  EXPECT_EQ(counts_by_range(rainflow_periodic(std::vector<double>{-2, 1, -3, 5, -1, 3, -4, 4, -2})), periodic);
}

TEST(FatigueRainflow, ConstantAndEmptyHistoriesHaveNoCycles) {
  EXPECT_TRUE(rainflow_periodic(std::vector<double>{}).empty());
  EXPECT_TRUE(rainflow_periodic(std::vector<double>{2, 2, 2}).empty());
  EXPECT_TRUE(rainflow(std::vector<double>{1, 1}).empty());
}

}  // namespace
}  // namespace flexlink
