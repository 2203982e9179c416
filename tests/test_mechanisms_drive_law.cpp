// Drive laws: the seed's constant acceleration keeps its meaning, every law's derivatives equal
// finite differences, the spin-up ramp and the spline table are continuous, a jump is refused.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "MechanismTestKit.hpp"
#include "core/Error.hpp"
#include "mechanisms/DriveLaw.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;

std::unique_ptr<DriveLaw> law(const std::string& yaml) { return make_drive_law(testkit::yaml_node(yaml, "drive")); }

// Largest relative error of theta' and theta'' against central differences of theta and theta'.
double derivative_error(const DriveLaw& d, double t0, double t1, double h) {
  double worst = 0;
  for (int i = 0; i <= 200; ++i) {
    const double t = t0 + (t1 - t0) * i / 200.0;
    const DriveValue v = d.at(t), p = d.at(t + h), m = d.at(t - h);
    const double scale = 1 + std::abs(v.omega) + std::abs(v.alpha);
    worst = std::max(worst, std::abs((p.theta - m.theta) / (2 * h) - v.omega) / scale);
    worst = std::max(worst, std::abs((p.omega - m.omega) / (2 * h) - v.alpha) / scale);
  }
  return worst;
}

TEST(DriveLaw, SeedKeysMeanConstantAcceleration) {
  const auto d = law("{theta0_deg: 30, omega0: 0.1, alpha: 0.85}");
  for (double t : {0.0, 0.7, 3.0}) {
    const DriveValue v = d->at(t);
    EXPECT_DOUBLE_EQ(v.theta, 30 * kPi / 180 + 0.1 * t + 0.5 * 0.85 * t * t);
    EXPECT_DOUBLE_EQ(v.omega, 0.1 + 0.85 * t);
    EXPECT_DOUBLE_EQ(v.alpha, 0.85);
  }
  EXPECT_EQ(law("{law: constant_acceleration, theta0_deg: 30, omega0: 0.1, alpha: 0.85}")->at(2.0).theta,
            d->at(2.0).theta);
}

TEST(DriveLaw, ConstantSpeed) {
  const auto d = law("{law: constant_speed, theta0_deg: 90, omega: 150}");
  const DriveValue v = d->at(0.01);
  EXPECT_DOUBLE_EQ(v.theta, kPi / 2 + 1.5);
  EXPECT_EQ(v.omega, 150.0);
  EXPECT_EQ(v.alpha, 0.0);
}

TEST(DriveLaw, SpinUpFollowsTheRampAndHoldsTheSpeed) {
  const double Os = 40, Ts = 0.5;
  const auto d = law("{law: spin_up, theta0_deg: 0, speed: 40, ramp_time: 0.5}");
  for (double t : {0.0, 0.1, 0.25, 0.4, 0.5}) {
    const double omega = Os / Ts * (t - Ts / (2 * kPi) * std::sin(2 * kPi * t / Ts));  // the formula
    EXPECT_NEAR(d->at(t).omega, omega, 1e-12 * Os) << t;
  }
  EXPECT_NEAR(d->at(Ts).theta, Os * Ts / 2, 1e-12);  // integral of the ramp
  EXPECT_EQ(d->at(0.9).omega, Os);
  EXPECT_NEAR(d->at(0.9).theta, Os * Ts / 2 + Os * 0.4, 1e-12);
  EXPECT_EQ(d->at(0.0).alpha, 0.0);
  EXPECT_NEAR(d->at(Ts).alpha, 0.0, 1e-12);
  EXPECT_EQ(check_continuity(*d), "");
  EXPECT_LE(derivative_error(*d, 0.0, 1.0, 1e-6), 1e-7);
}

TEST(DriveLaw, TableSplineInterpolatesAndReproducesACubic) {
  // theta(t) = 0.2 + 3 t + 1.5 t^2 - 0.8 t^3 (rad) tabulated at 9 uneven times: a cubic spline
  // space holds the cubic, so the interpolant is the cubic itself.
  const std::vector<double> t = {0, 0.1, 0.3, 0.45, 0.7, 0.8, 1.1, 1.3, 1.6};
  auto f = [](double x) { return 0.2 + 3 * x + 1.5 * x * x - 0.8 * x * x * x; };
  std::string times = "[", theta = "[";
  for (std::size_t i = 0; i < t.size(); ++i) {
    times += (i ? ", " : "") + fmt::format("{:.17g}", t[i]);
    theta += (i ? ", " : "") + fmt::format("{:.17g}", f(t[i]) * 180 / kPi);
  }
  const auto d = law("{law: table, times: " + times + "], theta_deg: " + theta + "]}");
  for (double x : t) EXPECT_NEAR(d->at(x).theta, f(x), 1e-12) << x;
  for (double x = 0; x <= 1.6; x += 0.05) {
    const DriveValue v = d->at(x);
    EXPECT_NEAR(v.theta, f(x), 1e-12) << x;
    EXPECT_NEAR(v.omega, 3 + 3 * x - 2.4 * x * x, 1e-10) << x;
    EXPECT_NEAR(v.alpha, 3 - 4.8 * x, 1e-9) << x;
  }
  EXPECT_FALSE(d->breakpoints().empty());
  EXPECT_EQ(check_continuity(*d), "");
  EXPECT_THROW(d->at(1.7), KinematicsError);  // beyond the table
}

TEST(DriveLaw, TableOfMeasuredAnglesIsSmooth) {
  const auto d = law("{law: table, times: [0, 0.2, 0.4, 0.6, 0.8, 1.0], theta_deg: [0, 3, 14, 30, 41, 44]}");
  EXPECT_EQ(check_continuity(*d), "");
  EXPECT_LE(derivative_error(*d, 0.01, 0.99, 1e-6), 1e-6);
}

TEST(DriveLaw, LinearTableIsRefusedBecauseThetaDotJumps) {
  try {
    law("{law: table, interpolation: linear, times: [0, 0.2, 0.4, 0.6], theta_deg: [0, 3, 14, 30]}");
    FAIL() << "a piecewise-linear theta(t) was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("theta' jumps at t = 0.2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("inline.yaml:"), std::string::npos) << e.what();
  }
}

TEST(DriveLaw, ContinuityCheckFindsAJumpInAcceleration) {
  // A law that switches from constant acceleration to constant speed at t = 1: theta and theta'
  // are continuous, theta'' jumps from 2 to 0.
  struct Switched final : DriveLaw {
    std::string describe() const override { return "switched"; }
    DriveValue at(double t) const override {
      return t < 1 ? DriveValue{t, t * t, 2 * t, 2} : DriveValue{t, 1 + 2 * (t - 1), 2, 0};
    }
    std::vector<double> breakpoints() const override { return {1.0}; }
  } s;
  EXPECT_NE(check_continuity(s).find("theta'' jumps at t = 1"), std::string::npos) << check_continuity(s);
}

TEST(DriveLaw, SteepButSmoothTableIsAccepted) {
  // A fast spin-up to 300 rad/s in 20 ms sampled every 2 ms: the third derivative reaches
  // ~5e6 rad/s^3, so theta'' changes visibly over any fixed window around a knot; the check must
  // still see no jump.
  std::string times = "[", theta = "[";
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.002 * i, w = 2 * kPi / 0.02, k = 300.0 / 0.02;
    const double th = t < 0.02 ? k * (0.5 * t * t + (std::cos(w * t) - 1) / (w * w)) : 300.0 * (t - 0.01);
    times += (i ? ", " : "") + fmt::format("{:.17g}", t);
    theta += (i ? ", " : "") + fmt::format("{:.17g}", th * 180 / kPi);
  }
  const auto d = law("{law: table, times: " + times + "], theta_deg: " + theta + "]}");
  EXPECT_EQ(check_continuity(*d), "");
}

TEST(DriveLaw, BadKeysAreInputErrors) {
  EXPECT_THROW(law("{law: constant_sped, omega: 1}"), InputError);
  EXPECT_THROW(law("{law: constant_speed, omega0: 1}"), InputError);  // omega0 belongs to constant_acceleration
  EXPECT_THROW(law("{law: spin_up, speed: 10, ramp_time: 0}"), InputError);
  EXPECT_THROW(law("{law: table, times: [0, 1, 2], theta_deg: [0, 1, 2]}"), InputError);  // too few points
  EXPECT_THROW(law("{law: table, times: [0, 1, 1, 2], theta_deg: [0, 1, 2, 3]}"), InputError);
  EXPECT_THROW(law("{law: table, times: [0.1, 1, 2, 3], theta_deg: [0, 1, 2, 3]}"), InputError);  // starts late
  try {
    law("{law: constant_speed, omegga: 1}");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'omega'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flexlink
