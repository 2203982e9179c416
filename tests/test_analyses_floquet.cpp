// Floquet analysis through the shooting code path on the Mathieu equation x'' + (delta + eps cos t) x = 0
// (period 2 pi): the instability tongues' boundaries against the classical expansions (A. H. Nayfeh,
// D. T. Mook, Nonlinear Oscillations, 1979, sec. 5.2), growth and decay at ln(rho)/T, and the
// ReplicatedSystem's columns against one-by-one propagation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "DenseTestSystem.hpp"
#include "analyses/Integrate.hpp"
#include "analyses/ReplicatedSystem.hpp"
#include "analyses/SteadyState.hpp"
#include "integrators/GeneralizedAlpha.hpp"
#include "integrators/DormandPrince.hpp"
#include "integrators/Newmark.hpp"
#include "core/Error.hpp"

namespace flexlink {
namespace {

using testing::DenseTestSystem;
constexpr double kTwoPi = 2 * std::numbers::pi;

DenseTestSystem mathieu(double delta, double eps, double damping = 0.0, double force = 0.0) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(1, 1), C = damping * Eigen::MatrixXd::Identity(1, 1);
  return DenseTestSystem(
      M, C, [=](double t) { return Eigen::MatrixXd::Constant(1, 1, delta + eps * std::cos(t)); },
      [=](double t) { return Vector::Constant(1, force * std::cos(t)); });
}

Propagator newmark_dense() {
  return {[] { return std::make_unique<Newmark>(0.25, 0.5); }, [] { return make_linear_solver("dense", true); }};
}

ShootingOptions one_period(long steps) {
  ShootingOptions o;
  o.period = kTwoPi;
  o.steps = steps;
  return o;
}

constexpr long kSteps = 4000;  // omega dt ~ 1.6e-3: Newmark's period error ~ 2e-7, far below the terms checked

// Half the trace of the monodromy matrix: |.| <= 1 stable, > 1 unstable (undamped, det = 1 on the
// (u, v) part; Newmark's third multiplier, on the acceleration, is zero).
double half_trace(double delta, double eps) {
  DenseTestSystem sys = mathieu(delta, eps);
  return 0.5 * monodromy(sys, newmark_dense(), one_period(kSteps)).front().trace();
}

// The boundary between lo and hi where |tr|/2 = 1 (Illinois regula falsi; g changes sign once).
double boundary(double lo, double hi, double eps) {
  auto g = [&](double d) { return std::abs(half_trace(d, eps)) - 1.0; };
  double glo = g(lo), ghi = g(hi);
  EXPECT_LT(glo * ghi, 0.0) << "no boundary in [" << lo << ", " << hi << "]";
  int side = 0;
  for (int it = 0; it < 60 && hi - lo > 1e-11; ++it) {
    const double d = (lo * ghi - hi * glo) / (ghi - glo);
    const double gd = g(d);
    if (gd * ghi > 0) {
      hi = d, ghi = gd;
      if (side == -1) glo *= 0.5;
      side = -1;
    } else {
      lo = d, glo = gd;
      if (side == 1) ghi *= 0.5;
      side = 1;
    }
    if (gd == 0) return d;
  }
  return 0.5 * (lo + hi);
}

Verdict verdict_at(double delta, double eps) {
  DenseTestSystem sys = mathieu(delta, eps);
  return shoot(sys, newmark_dense(), one_period(kSteps)).verdict;
}

TEST(AnalysesFloquet, ReplicatedColumnsEqualOneByOnePropagation) {
  // Two coupled DOFs, damped and forced: the replicated pass's Phi and x_p against 7 single runs.
  Eigen::MatrixXd M(2, 2), C(2, 2);
  M << 2, 0.3, 0.3, 1;
  C << 0.1, 0, 0, 0.05;
  DenseTestSystem sys(
      M, C,
      [](double t) {
        Eigen::MatrixXd K(2, 2);
        K << 3 + std::sin(t), -1, -1, 2 + 0.5 * std::cos(2 * t);
        return K;
      },
      [](double t) { return Vector(Eigen::Vector2d(std::cos(t), 0.2)); });
  const ShootingOptions o = one_period(200);
  for (const bool ga : {false, true}) {
    Propagator p = newmark_dense();
    if (ga) p.integrator = [] { return std::make_unique<GeneralizedAlpha>(GeneralizedAlpha::chung_hulbert(0.7)); };
    const Eigen::MatrixXd phi = monodromy(sys, p, o).front();
    ASSERT_EQ(phi.rows(), 6);
    for (int col = 0; col < 6; ++col) {
      DenseTestSystem hom(M, C, [](double t) {
        Eigen::MatrixXd K(2, 2);
        K << 3 + std::sin(t), -1, -1, 2 + 0.5 * std::cos(2 * t);
        return K;
      }, [](double) { return Vector(Vector::Zero(2)); });
      auto integrator = p.integrator();
      auto solver = p.solver();
      State s;
      s.u = Vector::Zero(2), s.v = Vector::Zero(2);
      integrator->start(hom, *solver, s, false);
      Vector x0 = Vector::Zero(6);
      x0[col] = 1;
      s.u = x0.segment(0, 2), s.v = x0.segment(2, 2), s.a = x0.segment(4, 2);
      integrate(hom, *integrator, *solver, s, 0.0, o.period, o.steps);
      Vector x(6);
      x << s.u, s.v, s.a;
      EXPECT_LT((x - phi.col(col)).norm(), 1e-13 * (1 + x.norm())) << "column " << col << " ga " << ga;
    }
    // The shooting closes the cycle of the forced system.
    const SteadyState st = shoot(sys, p, o);
    EXPECT_EQ(st.verdict, Verdict::stable);
    EXPECT_LT(st.residual, 1e-12);
  }
}

TEST(AnalysesFloquet, MathieuFirstTongue) {
  for (const double eps : {0.1, 0.2}) {
    const double lower = boundary(0.25 - eps, 0.25, eps), upper = boundary(0.25, 0.25 + eps, eps);
    // delta = 1/4 -+ eps/2 - eps^2/8 + O(eps^3)
    EXPECT_NEAR(lower, 0.25 - eps / 2, 0.2 * eps * eps) << eps;
    EXPECT_NEAR(upper, 0.25 + eps / 2, 0.2 * eps * eps) << eps;
    EXPECT_NEAR(lower, 0.25 - eps / 2 - eps * eps / 8, 0.1 * eps * eps * eps) << eps;
    EXPECT_NEAR(upper, 0.25 + eps / 2 - eps * eps / 8, 0.1 * eps * eps * eps) << eps;
    // The verdict on either side of each boundary.
    EXPECT_EQ(verdict_at(lower - 1e-3, eps), Verdict::neutral);
    EXPECT_EQ(verdict_at(lower + 1e-3, eps), Verdict::unstable);
    EXPECT_EQ(verdict_at(upper - 1e-3, eps), Verdict::unstable);
    EXPECT_EQ(verdict_at(upper + 1e-3, eps), Verdict::neutral);
  }
}

TEST(AnalysesFloquet, MathieuSecondTongue) {
  for (const double eps : {0.1, 0.2}) {
    const double e2 = eps * eps;
    const double lower = boundary(1 - e2 / 12 - e2 / 4, 1 + e2 / 6, eps);
    const double upper = boundary(1 + e2 / 6, 1 + 5 * e2 / 12 + e2 / 4, eps);
    // delta = 1 - eps^2/12 + O(eps^4), delta = 1 + 5 eps^2/12 + O(eps^4)
    EXPECT_NEAR(lower, 1 - e2 / 12, e2 * e2) << eps;
    EXPECT_NEAR(upper, 1 + 5 * e2 / 12, e2 * e2) << eps;
    EXPECT_EQ(verdict_at(1 + e2 / 6, eps), Verdict::unstable);
    EXPECT_EQ(verdict_at(lower - e2 / 20, eps), Verdict::neutral);
    EXPECT_EQ(verdict_at(upper + e2 / 20, eps), Verdict::neutral);
  }
}

// Growth of a transient over many periods: log of the state norm ratio per second.
double transient_rate(DenseTestSystem& sys, int periods) {
  Newmark nm(0.25, 0.5);
  auto solver = make_linear_solver("dense", true);
  State s;
  s.u = Vector::Constant(1, 1e-3), s.v = Vector::Zero(1);
  nm.start(sys, *solver, s, true);
  integrate(sys, nm, *solver, s, 0.0, 10 * kTwoPi, 10 * kSteps / 10);  // let the dominant multiplier take over
  const double n0 = std::hypot(s.u[0], s.v[0]);
  integrate(sys, nm, *solver, s, 10 * kTwoPi, (10 + periods) * kTwoPi, periods * kSteps / 10);
  return std::log(std::hypot(s.u[0], s.v[0]) / n0) / (periods * kTwoPi);
}

TEST(AnalysesFloquet, TransientGrowsAndDecaysAtLnRhoOverT) {
  ShootingOptions o = one_period(kSteps / 10);
  // Inside the first tongue with light damping: unstable, grows.
  {
    DenseTestSystem sys = mathieu(0.25, 0.2, 0.02);
    const SteadyState st = shoot(sys, newmark_dense(), o);
    ASSERT_EQ(st.verdict, Verdict::unstable);
    const double rate = std::log(st.rho) / kTwoPi;
    DenseTestSystem run = mathieu(0.25, 0.2, 0.02);
    EXPECT_NEAR(transient_rate(run, 40), rate, 0.01 * std::abs(rate));
  }
  // Outside the tongues, damped: stable, decays.
  {
    DenseTestSystem sys = mathieu(0.6, 0.2, 0.05);
    const SteadyState st = shoot(sys, newmark_dense(), o);
    ASSERT_EQ(st.verdict, Verdict::stable);
    const double rate = std::log(st.rho) / kTwoPi;
    EXPECT_LT(rate, 0.0);
    DenseTestSystem run = mathieu(0.6, 0.2, 0.05);
    EXPECT_NEAR(transient_rate(run, 40), rate, 0.01 * std::abs(rate));
  }
}

TEST(AnalysesFloquet, ResonanceIsReportedNotSolved) {
  // Undamped, constant stiffness, forced at its own frequency: the undamped oscillator with
  // omega = 1 over T = 2 pi has Phi = I (up to Newmark's period error): singular I - Phi.
  // Use an exactly periodic discrete map instead: omega chosen so that Newmark's discrete period
  // divides T; Newmark's phase per step is 2 atan(omega dt / 2).
  const long steps = 400;
  const double dt = kTwoPi / steps;
  const double omega = 2.0 / dt * std::tan(kTwoPi / steps / 2);  // one discrete period per T
  DenseTestSystem sys = mathieu(omega * omega, 0.0, 0.0, 1.0);
  const SteadyState st = shoot(sys, newmark_dense(), one_period(steps));
  EXPECT_EQ(st.verdict, Verdict::resonant);
  EXPECT_EQ(st.start.u.size(), 0);
  EXPECT_LT(st.blocks.front().distance_to_one, 1e-9);
}

TEST(AnalysesFloquet, AdaptiveSchemeIsRefused) {
  DenseTestSystem sys = mathieu(0.6, 0.2, 0.05, 1.0);
  Propagator p = newmark_dense();
  p.integrator = [] { return std::make_unique<DormandPrince>(1e-8, 1e-12, 1e-10); };
  EXPECT_THROW(shoot(sys, p, one_period(10)), NumericalError);
}

}  // namespace
}  // namespace flexlink
