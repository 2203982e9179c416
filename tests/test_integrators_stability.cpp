// Spectral radius of each integrator's amplification matrix on the 1-DOF oscillator
// u'' + 2 zeta omega u' + omega^2 u = 0 over omega dt in [1e-3, 1e3], against the published bounds.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <memory>

#include "DenseTestSystem.hpp"
#include "integrators/CentralDifference.hpp"
#include "integrators/DormandPrince.hpp"
#include "integrators/ExponentialMidpoint.hpp"
#include "integrators/GeneralizedAlpha.hpp"
#include "integrators/Newmark.hpp"
#include "integrators/RungeKutta4.hpp"
#include "integrators/WilsonTheta.hpp"

namespace flexlink {
namespace {

using testing::DenseTestSystem;
using Factory = std::function<std::unique_ptr<Integrator>()>;

// Amplification matrix on (u, dt v, dt^2 a) of one step of size dt = 1 for frequency omega,
// built column by column by stepping from the basis states.
Eigen::Matrix3d amplification(const Factory& make, double omega, double zeta = 0) {
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j) {
    DenseTestSystem sys(Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Constant(1, 1, 2 * zeta * omega),
                        [omega](double) { return Eigen::MatrixXd::Constant(1, 1, omega * omega); },
                        [](double) { return Vector::Zero(1); });
    auto integrator = make();
    auto solver = make_linear_solver("dense", true);
    State s;
    s.t = 0;
    s.u = Vector::Constant(1, j == 0 ? 1.0 : 0.0);
    s.v = Vector::Constant(1, j == 1 ? 1.0 : 0.0);
    integrator->start(sys, *solver, s, false);
    s.a = Vector::Constant(1, j == 2 ? 1.0 : 0.0);
    integrator->step(sys, *solver, 1.0, s);
    A.col(j) << s.u[0], s.v[0], s.a[0];
  }
  return A;
}

double spectral_radius(const Eigen::Matrix3d& A) {
  return Eigen::EigenSolver<Eigen::Matrix3d>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

double rho(const Factory& make, double omega, double zeta = 0) {
  return spectral_radius(amplification(make, omega, zeta));
}

// omega dt on a log grid over [1e-3, 1e3], 25 points per decade.
std::vector<double> grid() {
  std::vector<double> g;
  for (int k = 0; k <= 150; ++k) g.push_back(std::pow(10.0, -3.0 + k / 25.0));
  return g;
}

double max_rho(const Factory& make, double lo = 0, double hi = 1e300) {
  double worst = 0;
  for (double w : grid())
    if (w >= lo && w <= hi) worst = std::max(worst, rho(make, w));
  return worst;
}

// Independent closed form of the generalized-alpha family's amplification (undamped, dt = 1):
//   (1-am) a1 + am a0 + W^2 ((1-af) u1 + af u0) = 0, u1 = u0 + v0 + (1/2-b) a0 + b a1,
//   v1 = v0 + (1-g) a0 + g a1   ->  L x1 = R x0.
double published_generalized_alpha_rho(double am, double af, double b, double g, double W) {
  Eigen::Matrix3d L, R;
  L << W * W * (1 - af), 0, 1 - am, 1, 0, -b, 0, 1, -g;
  R << -W * W * af, 0, -am, 1, 1, 0.5 - b, 0, 1, 1 - g;
  return spectral_radius(L.inverse() * R);
}

TEST(IntegratorStability, NewmarkAverageAccelerationIsUnconditionallyStableWithoutDissipation) {
  Factory f = [] { return std::make_unique<Newmark>(0.25, 0.5); };
  for (double w : grid()) EXPECT_NEAR(rho(f, w), 1.0, 1e-9) << "omega dt = " << w;
}

TEST(IntegratorStability, NewmarkConditionalPresetsLoseStabilityAtTheirBound) {
  for (auto [beta, bound] : {std::pair{1.0 / 6, std::sqrt(12.0)}, std::pair{1.0 / 12, std::sqrt(6.0)}}) {
    Factory f = [b = beta] { return std::make_unique<Newmark>(b, 0.5); };
    EXPECT_NEAR(f()->stability_limit(), bound, 1e-12);
    EXPECT_LE(max_rho(f, 0, bound * 0.999), 1.0 + 1e-9) << "beta " << beta;
    EXPECT_GT(rho(f, bound * 1.01), 1.01) << "beta " << beta;
  }
}

TEST(IntegratorStability, MatchesThePublishedGeneralizedAlphaCurve) {
  for (double rinf : {0.0, 0.5, 0.8, 1.0}) {
    const GeneralizedAlpha g = GeneralizedAlpha::chung_hulbert(rinf);
    Factory f = [rinf] { return std::make_unique<GeneralizedAlpha>(GeneralizedAlpha::chung_hulbert(rinf)); };
    for (double w : grid()) {
      const double r = rho(f, w);
      EXPECT_NEAR(r, published_generalized_alpha_rho(g.alpha_m(), g.alpha_f(), g.beta(), g.gamma(), w), 1e-8)
          << "rho_inf " << rinf << ", omega dt " << w;
      EXPECT_LE(r, 1.0 + 1e-9);
    }
    EXPECT_NEAR(rho(f, 1e-3), 1.0, 1e-6);
    // The limit omega dt -> inf is approached as 1/(omega dt) (about 1e-2 off at 1e3): probe it at 1e6, where it is within 1e-4.
    EXPECT_NEAR(rho(f, 1e6), rinf, 2e-4) << "rho_inf " << rinf;
  }
}

TEST(IntegratorStability, HhtSpectralRadiusAtInfinityIsOnePlusAlphaOverOneMinusAlpha) {
  for (double alpha : {-1.0 / 3, -0.1, 0.0}) {
    const GeneralizedAlpha g = GeneralizedAlpha::hht(alpha);
    Factory f = [alpha] { return std::make_unique<GeneralizedAlpha>(GeneralizedAlpha::hht(alpha)); };
    for (double w : grid()) {
      EXPECT_NEAR(rho(f, w), published_generalized_alpha_rho(0, -alpha, g.beta(), g.gamma(), w), 1e-8);
      EXPECT_LE(rho(f, w), 1.0 + 1e-9);
    }
    EXPECT_NEAR(rho(f, 1e6), (1 + alpha) / (1 - alpha), 2e-4) << "alpha " << alpha;
  }
}

TEST(IntegratorStability, WilsonThetaIsUnconditionallyStableFromTheta1366) {
  Factory stable = [] { return std::make_unique<WilsonTheta>(1.37); };
  Factory usual = [] { return std::make_unique<WilsonTheta>(1.4); };
  Factory unstable = [] { return std::make_unique<WilsonTheta>(1.36); };
  EXPECT_LE(max_rho(stable), 1.0 + 1e-9);
  EXPECT_LE(max_rho(usual), 1.0 + 1e-9);
  EXPECT_GT(max_rho(unstable), 1.0 + 1e-4);
  EXPECT_NEAR(rho(usual, 1e-3), 1.0, 1e-6);
  EXPECT_LT(rho(usual, 1e3), 0.9);  // dissipates high frequencies
}

TEST(IntegratorStability, CentralDifferenceIsStableUpToOmegaDtTwo) {
  Factory f = [] { return std::make_unique<CentralDifference>(); };
  for (double w : grid())
    if (w < 1.999) EXPECT_NEAR(rho(f, w), 1.0, 1e-9) << "omega dt " << w;
  EXPECT_GT(rho(f, 2.01), 1.1);
  EXPECT_EQ(f()->stability_limit(), 2.0);
}

TEST(IntegratorStability, Rk4IsStableUpToTwoRootTwoOnTheImaginaryAxis) {
  Factory f = [] { return std::make_unique<RungeKutta4>(); };
  const double bound = 2 * std::sqrt(2.0);
  EXPECT_LE(max_rho(f, 0, bound * (1 - 1e-6)), 1.0 + 1e-12);
  EXPECT_LT(rho(f, 2.785), 1.0);  // 2.785 is the real-axis bound, not the oscillator's
  EXPECT_GT(rho(f, bound * 1.001), 1.0);
  // |R(i W)|^2 = 1 - W^6/72 + W^8/576, the published stability function.
  for (double w : {0.5, 1.0, 2.0, 2.8})
    EXPECT_NEAR(rho(f, w), std::sqrt(1 - std::pow(w, 6) / 72 + std::pow(w, 8) / 576), 1e-12);
}

TEST(IntegratorStability, ExponentialMidpointIsExactOnAFrozenOscillator) {
  Factory f = [] { return std::make_unique<ExponentialMidpoint>(); };
  for (double w : grid()) {
    EXPECT_NEAR(rho(f, w), 1.0, 1e-9) << "omega dt " << w;
    EXPECT_NEAR(rho(f, w, 0.05), std::exp(-0.05 * w), 1e-9 + 1e-9 * std::exp(-0.05 * w)) << "omega dt " << w;
  }
}

TEST(IntegratorStability, AdaptiveDopri5KeepsTheOscillatorNeutralAtAnyOutputStep) {
  // dopri5 subdivides each output step as its error control needs, so over one output step of any
  // omega dt the amplification stays the exact rotation's, |rho| = 1, to its tolerance.
  Factory f = [] { return std::make_unique<DormandPrince>(1e-9, 1e-12, 1e-12); };
  for (int k = 0; k <= 12; ++k) {
    const double w = std::pow(10.0, -3.0 + k / 2.0);
    EXPECT_NEAR(rho(f, w), 1.0, 1e-6) << "omega dt " << w;
  }
}

}  // namespace
}  // namespace flexlink
