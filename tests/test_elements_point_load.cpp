// The transverse point load of LinkCoupling on a lumped_fd link (the quick-return's block): the
// static deflection of a pinned beam under a point load at an arbitrary station converges to the
// Euler-Bernoulli solution at second order, and the load and moment forms agree.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "MechanismTestKit.hpp"
#include "elements/LumpedFdLink.hpp"

namespace flexlink {
namespace {

constexpr double kL = 0.5, kE = 2e11, kI = 6.0e-9, kW = 150.0;

LinkSpec spec(int n) {
  LinkSpec s;
  s.name = "beam";
  s.length = kL;
  s.mass = 0.8;
  s.mass_points = n;
  s.E = kE;
  s.I = kI;
  return s;
}

// Pinned-pinned beam, force W (+y) at x = a: v(x) = W b x (L^2 - b^2 - x^2) / (6 L EI) for x <= a,
// b = L - a, and the mirror image for x >= a.
double exact(double x, double a) {
  const double EI = kE * kI;
  if (x <= a) {
    const double b = kL - a;
    return kW * b * x * (kL * kL - b * b - x * x) / (6 * kL * EI);
  }
  return exact(kL - x, kL - a);  // mirror: swap the ends
}

// Static solve K v = F of an element with only the point load.
template <class Link>
Eigen::VectorXd static_deflection(int n, double a) {
  Link link(spec(n));
  LinkCoupling c;
  c.point_force = kW;
  c.point_station = a;
  link.update(LinkMotion{}, c);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> v(link.pattern().size());
  link.values(0.0, 0.0, 1.0, v.data());
  for (std::size_t k = 0; k < v.size(); ++k) K(link.pattern()[k].first, link.pattern()[k].second) += v[k];
  Eigen::VectorXd F(n);
  link.load(F);
  return K.partialPivLu().solve(F);
}

// Largest deflection error over the stations, relative to the largest deflection.
double relative_error(int n, double a) {
  LumpedFdLink link(spec(n));
  const Eigen::VectorXd v = static_deflection<LumpedFdLink>(n, a);
  double error = 0, scale = 0;
  for (int j = 0; j < n; ++j) {
    error = std::max(error, std::abs(v[j] - exact(link.stations()[j], a)));
    scale = std::max(scale, std::abs(exact(link.stations()[j], a)));
  }
  return error / scale;
}

TEST(PointLoad, StaticDeflectionConvergesToTheBeamSolutionAtSecondOrder) {
  // The station moments are exact, so the error is the finite-difference curvature's: O(h^2),
  // with a constant that depends on where the load falls inside its cell (the third derivative of
  // v jumps there). Measured error * N^2 stays between 0.17 and 2.0 for N = 8..512 at these
  // stations; the bound 2.5 fails for anything of first order.
  for (double a : {0.1234, 0.25, 0.4471, 0.49}) {  // off-grid, mid-span, near the far hinge
    for (int n : {8, 16, 32, 64, 128, 256}) EXPECT_LT(relative_error(n, a) * n * n, 2.5) << "a = " << a << ", N = " << n;
  }
  // At mid-span the load sits at the same place in its cell for every even N: the ratio of
  // successive errors approaches 4 (measured 3.74, 3.87, 3.94 for N = 64, 128, 256).
  double previous = relative_error(32, kL / 2);
  for (int n : {64, 128, 256}) {
    const double error = relative_error(n, kL / 2);
    EXPECT_GT(previous / error, 3.7) << "N = " << n;
    EXPECT_LT(previous / error, 4.05) << "N = " << n;
    previous = error;
  }
}

TEST(PointLoad, LoadFormEqualsMomentForm) {
  for (int n : {5, 12}) {
    for (double a : {0.0, 0.01, 0.2, kL / 2, 0.33, kL - 0.01, kL}) {
      const Eigen::VectorXd vl = static_deflection<LumpedFdLink>(n, a);
      const Eigen::VectorXd vm = static_deflection<LumpedFdMomentLink>(n, a);
      const double scale = std::max(vl.cwiseAbs().maxCoeff(), 1e-30);
      EXPECT_LE((vl - vm).cwiseAbs().maxCoeff(), 1e-12 * scale) << "N = " << n << ", a = " << a;
      if (a == 0.0 || a == kL) {
        EXPECT_EQ(vl.cwiseAbs().maxCoeff(), 0.0);  // a load on a hinge goes into the support
      }
    }
  }
}

}  // namespace
}  // namespace flexlink
