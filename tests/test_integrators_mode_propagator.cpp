// The closed-form mode propagators of modal_exponential against Eigen's matrix exponential of the
// augmented matrix (Sidje 1998, Theorem 1) in long double: undamped, underdamped, critically
// damped (zeta = 1 and 1 +- 1e-9) and overdamped up to zeta = 10, over tau omega from 1e-3 to 100,
// and across the switches between the three evaluation forms.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "integrators/ModePropagator.hpp"

namespace flexlink {
namespace {

using Matrix5l = Eigen::Matrix<long double, 5, 5>;

// Largest error in the top two rows [exp(X), phi_1(X) e2, phi_2(X) e2, phi_3(X) e2] of the augmented
// exponential, relative to their largest entry, in balanced coordinates (sigma q, q'),
// sigma = max(sqrt|lambda|, 1/tau). (Relative to each column's own largest entry the error can be
// larger where that column is small by cancellation, e.g. sin(w)/w at w near 8 pi: there the double
// inputs alone, w = tau sqrt(lambda - d^2/4) rounded, make 2e-13 of it; Eigen's double exponential
// has the same floor.)
double propagator_error(double lambda, double d, double tau) {
  const long double sigma = std::max(std::sqrt(std::abs(static_cast<long double>(lambda))), 1.0L / tau);
  const long double lt = tau, ll = lambda, ld = d;
  Matrix5l W = Matrix5l::Zero();
  W(0, 1) = lt * sigma;
  W(1, 0) = -lt * ll / sigma;
  W(1, 1) = -lt * ld;
  W(1, 2) = 1;
  W(2, 3) = 1;
  W(3, 4) = 1;
  const Matrix5l E = W.exp();
  const ModePropagator P = ModePropagator::compute(lambda, d, tau);
  const long double s = sigma;
  std::vector<std::pair<long double, long double>> v = {  // (closed form, reference)
      {P.eqq, E(0, 0)}, {P.eqp * s, E(0, 1)}, {P.epq / s, E(1, 0)}, {P.epp, E(1, 1)}};
  for (int k = 0; k < 3; ++k) v.push_back({P.phi_q[k] * s, E(0, 2 + k)}), v.push_back({P.phi_p[k], E(1, 2 + k)});
  long double scale = 0, err = 0;
  for (auto [x, r] : v) scale = std::max(scale, std::abs(r)), err = std::max(err, std::abs(x - r));
  return static_cast<double>(err / scale);
}

TEST(ModePropagator, MatchesTheMatrixExponentialFromUndampedToZetaTen) {
  std::vector<double> zetas = {0, 1e-6, 1e-3, 0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1 - 1e-6, 1 - 1e-9, 1,
                               1 + 1e-9, 1 + 1e-6, 1.01, 1.1, 1.5, 2, 3, 5, 7.5, 10};
  for (int i = 0; i <= 40; ++i) zetas.push_back(0.25 * i);  // a grid over [0, 10]
  double worst = 0, at_zeta = 0, at_tw = 0;
  for (double zeta : zetas)
    for (int j = 0; j <= 50; ++j) {
      const double tw = 1e-3 * std::pow(1e5, j / 50.0);  // tau omega from 1e-3 to 100
      for (double omega : {1.0, 155.0, 3.7e4}) {      // the scaling must not matter
        const double e = propagator_error(omega * omega, 2 * zeta * omega, tw / omega);
        if (e > worst) worst = e, at_zeta = zeta, at_tw = tw;
        ASSERT_LT(e, 1e-13) << "zeta " << zeta << " tau omega " << tw << " omega " << omega;
      }
    }
  std::printf("  largest relative error %.2e (zeta = %g, tau omega = %.3g)\n", worst, at_zeta, at_tw);
}

TEST(ModePropagator, SmoothAcrossCriticalDamping) {
  // zeta = 1 +- 1e-9 differ from zeta = 1 by O(1e-9) in every entry, not by a jump from a division
  // by the vanishing root difference.
  for (double tw : {1e-2, 0.3, 1.0, 2.0, 4.0, 30.0}) {
    const ModePropagator c = ModePropagator::compute(1.0, 2.0, tw);
    for (double dz : {-1e-9, 1e-9}) {
      const ModePropagator p = ModePropagator::compute(1.0, 2.0 * (1 + dz), tw);
      const double diffs[] = {p.eqq - c.eqq, p.eqp - c.eqp, p.epq - c.epq, p.epp - c.epp,
                              p.phi_q[0] - c.phi_q[0], p.phi_q[2] - c.phi_q[2], p.phi_p[1] - c.phi_p[1]};
      for (double x : diffs) EXPECT_LT(std::abs(x), 1e-8) << "tau omega " << tw << " dzeta " << dz;
    }
  }
}

TEST(ModePropagator, CoversZeroAndNegativeStiffness) {
  // A shifted modal stiffness lambda + gamma may be zero or slightly negative.
  for (double lambda : {0.0, -1e-3, -0.5, 1e-12})
    for (double d : {0.0, 0.01, 1.0, 20.0})
      for (double tau : {1e-3, 0.1, 1.0, 3.0}) {
        const double e = propagator_error(lambda, d, tau);
        EXPECT_LT(e, 1e-13) << "lambda " << lambda << " d " << d << " tau " << tau;
      }
}

TEST(ModePropagator, KnownValuesOfAnUndampedMode) {
  // exp(tau A) of the undamped oscillator is the rotation; phi_1(tau A) e2 = ((1 - cos)/omega^2 / tau,
  // sin / (omega tau)).
  const double omega = 3.0, tau = 0.7, th = omega * tau;
  const ModePropagator P = ModePropagator::compute(omega * omega, 0.0, tau);
  EXPECT_NEAR(P.eqq, std::cos(th), 1e-15);
  EXPECT_NEAR(P.eqp, std::sin(th) / omega, 1e-15);
  EXPECT_NEAR(P.epq, -omega * std::sin(th), 1e-15);
  EXPECT_NEAR(P.epp, std::cos(th), 1e-15);
  EXPECT_NEAR(P.phi_q[0], (1 - std::cos(th)) / (omega * omega * tau), 1e-15);
  EXPECT_NEAR(P.phi_p[0], std::sin(th) / th, 1e-15);
}

}  // namespace
}  // namespace flexlink
