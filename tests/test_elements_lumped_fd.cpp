// The seed's concentrated-mass link: frequencies, static deflections, and the two forms.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "elements/LumpedFdLink.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;

LinkSpec steel_rod(int n, double L = 0.8, double mass = 0.314) {
  LinkSpec s;
  s.name = "rod";
  s.length = L;
  s.mass = mass;
  s.mass_points = n;
  s.E = 200e9;
  s.I = 2e-10;
  s.fibre_distance = 0.004;
  return s;
}

// Dense H = cM M + cC C + cK K of one element, from its pattern and values.
Eigen::MatrixXd dense(const LinkElement& e, double cM, double cC, double cK) {
  std::vector<double> v(e.pattern().size());
  e.values(cM, cC, cK, v.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(e.dofs(), e.dofs());
  for (std::size_t k = 0; k < v.size(); ++k) H(e.pattern()[k].first, e.pattern()[k].second) = v[k];
  return H;
}

Eigen::VectorXd load_of(const LinkElement& e) {
  Eigen::VectorXd f(e.dofs());
  e.load(f);
  return f;
}

// Pinned-pinned rod at rest: omega_k = (k pi / L)^2 sqrt(EI / rho A). The error of the
// finite-difference lumped model must fall as N^-2. The half-width end cells add an N^-3 term, so
// the measured rate climbs towards 2 from below (1.88 at N = 20, 1.99 at N = 160): it must rise
// with N and end within 0.02 of 2.
TEST(LumpedFdLink, EigenfrequenciesConvergeAtSecondOrder) {
  const LinkSpec base = steel_rod(1);
  const double rhoA = base.mass / base.length, EI = base.E * base.I;
  double previous[3] = {0, 0, 0}, last_rate[3] = {0, 0, 0};
  for (int n : {10, 20, 40, 80, 160}) {
    LumpedFdLink e(steel_rod(n));
    e.update(LinkMotion{}, LinkCoupling{});
    const Eigen::MatrixXd K = dense(e, 0, 0, 1), M = dense(e, 1, 0, 0);
    ASSERT_LE((K - K.transpose()).norm(), 1e-12 * K.norm());
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M);
    ASSERT_EQ(eig.info(), Eigen::Success);
    ASSERT_GT(eig.eigenvalues().minCoeff(), 0.0);  // elastic part is positive definite
    for (int k = 1; k <= 3; ++k) {
      const double exact = std::pow(k * kPi / base.length, 2) * std::sqrt(EI / rhoA);
      const double error = std::abs(std::sqrt(eig.eigenvalues()[k - 1]) - exact) / exact;
      if (previous[k - 1] > 0) {
        const double rate = std::log2(previous[k - 1] / error);
        EXPECT_GT(rate, last_rate[k - 1]) << "mode " << k << " at N = " << n;
        last_rate[k - 1] = rate;
      }
      previous[k - 1] = error;
    }
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(last_rate[k], 2.0, 0.02) << "mode " << k + 1;
  EXPECT_LT(previous[0], 1e-4);  // N = 160: first frequency within 0.01 %
}

// Static deflection under a uniform transverse load and under an end moment at the start hinge
// converges to Euler-Bernoulli's pinned beam at second order (rate rising to 1.99 at N = 128).
TEST(LumpedFdLink, StaticDeflectionConvergesToThePinnedBeam) {
  const double g = 9.81, M0 = -0.05;
  double previous = 0, last_rate = 0;
  for (int n : {8, 16, 32, 64, 128}) {
    const LinkSpec spec = steel_rod(n);
    const double L = spec.length, EI = spec.E * spec.I, rhoA = spec.mass / L;
    LumpedFdLink e(spec);
    LinkMotion motion;
    motion.origin_acc = Eigen::Vector2d(0, g);  // d'Alembert load -m g along -y
    e.update(motion, LinkCoupling{0.0, M0});
    const Eigen::VectorXd v = dense(e, 0, 0, 1).lu().solve(load_of(e));
    double error = 0, scale = 0;
    for (int j = 0; j < n; ++j) {
      const double x = e.stations()[j];
      const double uniform = -rhoA * g * x * (L * L * L - 2 * L * x * x + x * x * x) / (24 * EI);
      const double end_moment = M0 / EI * (x * x / 2 - x * x * x / (6 * L) - L * x / 3);
      error = std::max(error, std::abs(v[j] - uniform - end_moment));
      scale = std::max(scale, std::abs(uniform + end_moment));
    }
    error /= scale;
    if (previous > 0) {
      const double rate = std::log2(previous / error);
      EXPECT_GT(rate, last_rate) << "N = " << n;
      last_rate = rate;
    }
    previous = error;
  }
  EXPECT_NEAR(last_rate, 2.0, 0.02);
  EXPECT_LT(previous, 2e-4);  // N = 128: within 0.02 % of Euler-Bernoulli
}

// The load form is the moment form left-multiplied by B (the second difference of the moment):
// H_load = B H_moment and F_load = B F_moment for any coefficients and any rigid motion.
TEST(LumpedFdLink, LoadFormIsTheMomentFormTimesTheSecondDifference) {
  const LinkSpec spec = steel_rod(9);
  LumpedFdLink load(spec);
  LumpedFdMomentLink moment(spec);
  for (auto* e : std::initializer_list<LinkElement*>{&load, &moment}) e->set_damping(3.0, 2e-4);
  LinkMotion m;
  m.theta = 0.7, m.omega = 3.1, m.alpha = -4.2;
  m.origin_acc = Eigen::Vector2d(1.5, -2.5);
  const LinkCoupling c{0.37, -0.021};
  load.update(m, c);
  moment.update(m, c);
  const int n = spec.mass_points;
  const double l = spec.length / (2 * n);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  auto h = [&](int k) { return (k == 1 || k == n + 1) ? l : 2 * l; };
  for (int p = 0; p < n; ++p) {
    B(p, p) = -(1 / h(p + 1) + 1 / h(p + 2));
    if (p + 1 < n) B(p, p + 1) = B(p + 1, p) = 1 / h(p + 2);
  }
  const Eigen::MatrixXd Hl = dense(load, 1.7, 0.3, 1.0), Hm = dense(moment, 1.7, 0.3, 1.0);
  EXPECT_LE((Hl - B * Hm).norm(), 1e-12 * Hl.norm());
  EXPECT_LE((load_of(load) - B * load_of(moment)).norm(), 1e-12 * load_of(load).norm());
  EXPECT_LE((Hl - Hl.transpose()).norm(), 1e-12 * Hl.norm());
  for (int p = 0; p < n; ++p)
    for (int q = 0; q < n; ++q)
      if (std::abs(p - q) > 2) EXPECT_EQ(Hl(p, q), 0.0);  // pentadiagonal
  // apply() and values() describe the same matrix.
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1, 2);
  Eigen::VectorXd y(n);
  load.apply(1.7, 0.3, 1.0, x, y);
  EXPECT_LE((y - Hl * x).norm(), 1e-12 * y.norm());
  moment.apply(1.7, 0.3, 1.0, x, y);
  EXPECT_LE((y - Hm * x).norm(), 1e-12 * y.norm());
}

// Bending moment output is EI times the curvature and equals the seed's statics for a static state.
TEST(LumpedFdLink, MomentIsElasticCurvatureTimesEI) {
  const LinkSpec spec = steel_rod(6, 0.6, 0.2);
  LumpedFdLink e(spec);
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(6, 1e-6, 3e-6).cwiseProduct(Eigen::VectorXd::LinSpaced(6, 3, 1));
  Eigen::VectorXd m(6);
  e.moment(v, m);
  LumpedFdMomentLink ref(spec);
  Eigen::VectorXd mr(6);
  ref.moment(v, mr);
  EXPECT_LE((m - mr).norm(), 1e-13 * m.norm());
}

// load() writes only its own block, with and without a point force (a share on a hinge goes to the
// support). The guards around the block hold -0.0: even an `f[-1] += 0` turns it into +0.0.
TEST(LumpedFdLink, LoadWritesOnlyItsOwnBlock) {
  for (const double force : {0.0, 3.0}) {
    for (const double station : {0.0, 0.05, 0.3, 0.6}) {
      LumpedFdLink e(steel_rod(4, 0.6, 0.2));
      LinkMotion motion;
      motion.alpha = 2.0;
      LinkCoupling coupling;
      coupling.point_force = force;
      coupling.point_station = station;
      e.update(motion, coupling);
      Eigen::VectorXd guarded = Eigen::VectorXd::Constant(6, -0.0);
      e.load(guarded.segment(1, 4));
      EXPECT_TRUE(std::signbit(guarded[0]) && guarded[0] == 0.0) << "force " << force << " at " << station;
      EXPECT_TRUE(std::signbit(guarded[5]) && guarded[5] == 0.0) << "force " << force << " at " << station;
    }
  }
}

}  // namespace
}  // namespace flexlink
