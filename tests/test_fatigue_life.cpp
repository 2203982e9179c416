// Mean-stress corrections, S-N curves and Miner's sum (fatigue/MeanStress, fatigue/SnCurve) on a
// pure sinusoid sigma_m + sigma_a sin(theta), against the closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "fatigue/MeanStress.hpp"
#include "fatigue/Rainflow.hpp"
#include "fatigue/SnCurve.hpp"

namespace flexlink {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<double> sinusoid(double mean, double amplitude, int samples) {
  std::vector<double> h;
  for (int k = 0; k < samples; ++k) h.push_back(mean + amplitude * std::sin(2 * M_PI * k / samples));
  return h;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// A steel-like set of numbers (test values only, not material data).
const Strengths kS{.ultimate = 600e6, .yield = 450e6, .endurance = 250e6};

TEST(FatigueLife, SinusoidSafetyFactorsAndBasquinLifeInClosedForm) {
  const double sm = 80e6, sa = 260e6, sigma_f = 1000e6, b = -0.09;
  // 360 samples: the peaks at 90 and 270 degrees are samples.
  const auto cycles = rainflow_periodic(sinusoid(sm, sa, 360));
  ASSERT_EQ(cycles.size(), 1u);
  const RainflowCycle& c = cycles[0];
  EXPECT_EQ(c.count, 1.0);
  EXPECT_LT(rel(c.amplitude(), sa), 1e-15);
  EXPECT_LT(std::abs(c.mean() - sm), 1e-15 * sa);
  const SnCurve curve = SnCurve::basquin(sigma_f, b, kS.endurance);
  struct Case {
    MeanStressRule rule;
    double n, sigma_ar;
  };
  const double r = 2 * sm * kS.endurance / kS.ultimate;
  const std::vector<Case> cases{
      {MeanStressRule::goodman, 1 / (sa / kS.endurance + sm / kS.ultimate), sa / (1 - sm / kS.ultimate)},
      // Shigley Table 6-7's form.
      {MeanStressRule::gerber,
       0.5 * std::pow(kS.ultimate / sm, 2) * (sa / kS.endurance) * (-1 + std::sqrt(1 + std::pow(r / sa, 2))),
       sa / (1 - std::pow(sm / kS.ultimate, 2))},
      {MeanStressRule::soderberg, 1 / (sa / kS.endurance + sm / kS.yield), sa / (1 - sm / kS.yield)},
      {MeanStressRule::swt, kS.endurance / std::sqrt((sm + sa) * sa), std::sqrt((sm + sa) * sa)},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(to_string(k.rule));
    EXPECT_LT(rel(safety_factor(k.rule, c.amplitude(), c.mean(), kS), k.n), 1e-12);
    EXPECT_LT(rel(equivalent_amplitude(k.rule, c.amplitude(), c.mean(), kS), k.sigma_ar), 1e-12);
    // Basquin: sigma_ar = sigma_f (2N)^b; one cycle per period.
    const double life = 0.5 * std::pow(k.sigma_ar / sigma_f, 1 / b);
    EXPECT_LT(rel(1 / miner_damage(cycles, k.rule, kS, curve), life), 1e-12);
    // The load line: at n times the stresses the cycle lies on the criterion (sigma_ar = S_e).
    EXPECT_LT(rel(equivalent_amplitude(k.rule, k.n * sa, k.n * sm, kS), kS.endurance), 1e-12);
    // Finite life exactly when n < 1: a little below the load-line point, infinite life.
    EXPECT_LT(k.n, 1);
    const auto safe = rainflow_periodic(sinusoid(0.999 * k.n * sm, 0.999 * k.n * sa, 360));
    EXPECT_EQ(miner_damage(safe, k.rule, kS, curve), 0.0);
    EXPECT_GT(miner_damage(rainflow_periodic(sinusoid(1.001 * k.n * sm, 1.001 * k.n * sa, 360)), k.rule, kS, curve), 0.0);
  }
}

TEST(FatigueLife, CompressiveMeanAndLimits) {
  // A compressive mean leaves the amplitude (Shigley 6-12); SWT with sigma_max <= 0 has no damage.
  EXPECT_EQ(safety_factor(MeanStressRule::goodman, 100e6, -50e6, kS), 2.5);
  EXPECT_EQ(equivalent_amplitude(MeanStressRule::gerber, 100e6, -50e6, kS), 100e6);
  EXPECT_EQ(equivalent_amplitude(MeanStressRule::swt, 40e6, -50e6, kS), 0.0);
  EXPECT_EQ(safety_factor(MeanStressRule::swt, 40e6, -50e6, kS), kInf);
  // A static load: Gerber's safety factor tends to Goodman's, S_u / sigma_m.
  EXPECT_LT(rel(safety_factor(MeanStressRule::gerber, 0, 200e6, kS), 3.0), 1e-15);
  EXPECT_EQ(safety_factor(MeanStressRule::goodman, 0, 0, kS), kInf);
  // A mean beyond S_u fails statically.
  EXPECT_EQ(equivalent_amplitude(MeanStressRule::goodman, 1e6, 700e6, kS), kInf);
  // Below the endurance limit: infinite life.
  const SnCurve curve = SnCurve::basquin(1000e6, -0.09, kS.endurance);
  EXPECT_EQ(curve.cycles(kS.endurance), kInf);
  EXPECT_TRUE(std::isfinite(curve.cycles(kS.endurance * 1.0001)));
  EXPECT_THROW(SnCurve::basquin(1000e6, 0.1, kS.endurance), std::invalid_argument);
  EXPECT_THROW(SnCurve::basquin(-1, -0.1, kS.endurance), std::invalid_argument);
}

TEST(FatigueLife, SnTableInterpolatesLogLog) {
  // Rows on a Basquin line interpolate back onto it exactly (a straight line in log-log).
  const double sigma_f = 900e6, b = -0.1;
  auto s_of = [&](double n) { return sigma_f * std::pow(2 * n, b); };
  std::vector<std::pair<double, double>> rows;
  for (double n : {1e3, 1e4, 1e5, 1e6}) rows.emplace_back(n, s_of(n));
  const SnCurve table = SnCurve::table(rows, 100e6);
  const SnCurve line = SnCurve::basquin(sigma_f, b, 100e6);
  for (double n : {2e3, 5e4, 3e5, 5e2, 5e6})  // inside, and beyond the first and last rows
    EXPECT_LT(rel(table.cycles(s_of(n)), n), 1e-12) << n;
  EXPECT_LT(rel(table.cycles(s_of(7e4)), line.cycles(s_of(7e4))), 1e-12);
  // A kinked table: halfway in log S between two rows is halfway in log N.
  const SnCurve kinked = SnCurve::table({{1e3, 400e6}, {1e5, 200e6}, {1e7, 150e6}}, 120e6);
  EXPECT_LT(rel(kinked.cycles(std::sqrt(400e6 * 200e6)), 1e4), 1e-12);
  EXPECT_LT(rel(kinked.cycles(std::sqrt(200e6 * 150e6)), 1e6), 1e-12);
  EXPECT_THROW(SnCurve::table({{1e3, 400e6}, {1e3, 300e6}}, 1e8), std::invalid_argument);
  EXPECT_THROW(SnCurve::table({{1e3, 400e6}, {1e4, 500e6}}, 1e8), std::invalid_argument);
  EXPECT_THROW(SnCurve::table({{1e3, 400e6}}, 1e8), std::invalid_argument);
}

TEST(FatigueLife, MarinFactorsMultiplyTheRawLimitAndMinerSumsCycles) {
  const MarinFactors k{.surface = 0.8, .size = 0.9, .load = 1, .temperature = 1, .reliability = 0.814, .miscellaneous = 1};
  EXPECT_LT(rel(endurance_limit(300e6, k), 0.8 * 0.9 * 0.814 * 300e6), 1e-15);
  // Two cycles of different amplitude: Miner's sum is the sum of 1/N_i, a half cycle counts half.
  const SnCurve curve = SnCurve::basquin(1000e6, -0.1, 100e6);
  const std::vector<RainflowCycle> cycles{{.from = -300e6, .to = 300e6, .count = 1}, {.from = 0, .to = 400e6, .count = 0.5},
                                          {.from = -50e6, .to = 50e6, .count = 1}};
  const Strengths s{.ultimate = 800e6, .yield = 600e6, .endurance = 100e6};
  const double expected = 1 / (0.5 * std::pow(0.3, -10)) + 0.5 / (0.5 * std::pow(200e6 / (1 - 200.0 / 800) / 1000e6, -10));
  EXPECT_LT(rel(miner_damage(cycles, MeanStressRule::goodman, s, curve), expected), 1e-12);
}

}  // namespace
}  // namespace flexlink
