// The finite-element link on its own: frequencies and their order of convergence, nodally exact
// static deflections, the rotating cantilever (Southwell), the Euler-load sign, rigid loads, end
// frames and damping. A small harness assembles the dense H of one link and keeps the free DOFs.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <vector>

#include "elements/HermiteFeBeam.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;
using B = HermiteFeBeam;

// 8 x 8 mm steel bar, 1 m.
HermiteFeProperties steel_bar(int k, bool lumped = false, double L = 1.0) {
  HermiteFeProperties p;
  const double b = 0.008;
  p.length = L;
  p.E = 2e11;
  p.area = b * b;
  p.I = b * b * b * b / 12;
  p.mass = 7870 * p.area * L;
  p.fibre_distance = b / 2;
  p.elements = k;
  p.lumped_mass = lumped;
  return p;
}

Eigen::MatrixXd dense(const HermiteFeBeam& e, double cM, double cC, double cK) {
  std::vector<double> v(e.pattern().size());
  e.values(cM, cC, cK, v.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(e.dofs(), e.dofs());
  for (std::size_t k = 0; k < v.size(); ++k) H(e.pattern()[k].first, e.pattern()[k].second) += v[k];
  return H;
}

// The DOFs left after fixing `fixed`.
std::vector<int> free_dofs(const HermiteFeBeam& e, const std::vector<int>& fixed) {
  std::vector<int> f;
  for (int d = 0; d < e.dofs(); ++d)
    if (std::find(fixed.begin(), fixed.end(), d) == fixed.end()) f.push_back(d);
  return f;
}
Eigen::MatrixXd restrict(const Eigen::MatrixXd& A, const std::vector<int>& f) {
  Eigen::MatrixXd R(f.size(), f.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = 0; j < f.size(); ++j) R(i, j) = A(f[i], f[j]);
  return R;
}

// Every axial DOF: the bending tests hold the axial motion (decoupled at rest anyway).
std::vector<int> axial_dofs(const HermiteFeBeam& e) {
  std::vector<int> a;
  for (int i = 0; i < e.nodes(); ++i) a.push_back(B::u_dof(i));
  return a;
}
std::vector<int> with(std::vector<int> a, std::initializer_list<int> more) {
  a.insert(a.end(), more);
  return a;
}

// Ascending generalized eigenvalues omega^2 of (K, M) on the free DOFs.
Eigen::VectorXd omega_squared(const HermiteFeBeam& e, const std::vector<int>& fixed) {
  const auto f = free_dofs(e, fixed);
  const Eigen::MatrixXd K = restrict(dense(e, 0, 0, 1), f), M = restrict(dense(e, 1, 0, 0), f);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M);
  EXPECT_EQ(eig.info(), Eigen::Success);
  return eig.eigenvalues();
}

// Static solution K q = F on the free DOFs, zero on the fixed ones.
Eigen::VectorXd static_solution(const HermiteFeBeam& e, const std::vector<int>& fixed) {
  const auto f = free_dofs(e, fixed);
  const Eigen::MatrixXd K = restrict(dense(e, 0, 0, 1), f);
  Eigen::VectorXd F(e.dofs());
  e.load(F);
  Eigen::VectorXd Ff(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) Ff[i] = F[f[i]];
  const Eigen::VectorXd qf = K.ldlt().solve(Ff);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(e.dofs());
  for (std::size_t i = 0; i < f.size(); ++i) q[f[i]] = qf[i];
  return q;
}

double bending_scale(const HermiteFeProperties& p) {  // sqrt(EI / rho A) / L^2
  return std::sqrt(p.E * p.I / (p.mass / p.length)) / (p.length * p.length);
}

// Relative frequency errors of modes 1..3 for k elements.
std::array<double, 3> frequency_errors(int k, bool lumped, bool clamped_start) {
  HermiteFeBeam e(steel_bar(k, lumped));
  e.update(LinkMotion{}, LinkCoupling{});
  const int last = e.nodes() - 1;
  auto fixed = with(axial_dofs(e), {B::v_dof(0), B::v_dof(last)});
  if (clamped_start) fixed.push_back(B::phi_dof(0));
  const Eigen::VectorXd w2 = omega_squared(e, fixed);
  // Pinned-pinned: beta_n L = n pi. Clamped-pinned: tan(beta L) = tanh(beta L).
  const double cp[3] = {3.926602312047919, 7.068582745628732, 10.210176122813031};
  std::array<double, 3> err{};
  for (int n = 0; n < 3; ++n) {
    const double bl = clamped_start ? cp[n] : (n + 1) * kPi;
    const double exact = bl * bl * bending_scale(e.properties());
    err[n] = std::abs(std::sqrt(w2[n]) - exact) / exact;
  }
  return err;
}

// The frequencies converge at h^4 with the consistent mass. Measured order of the first three
// modes between 8 and 16 elements must lie in [3.8, 4.3]. The first mode's error at 16 elements
// must be the cubic Hermite element's leading term (beta h)^4 / 1440 (omega_h^2 / omega^2 - 1 =
// (beta h)^4 / 720 for the consistent mass) within 3 %: measured 1.031e-6 (pinned-pinned) and
// 2.516e-6 (clamped-pinned).
void expect_fourth_order(bool clamped_start) {
  const auto coarse = frequency_errors(8, false, clamped_start);
  const auto fine = frequency_errors(16, false, clamped_start);
  for (int n = 0; n < 3; ++n) {
    const double rate = std::log2(coarse[n] / fine[n]);
    EXPECT_GT(rate, 3.8) << "mode " << n + 1 << " errors " << coarse[n] << " " << fine[n];
    EXPECT_LT(rate, 4.3) << "mode " << n + 1;
  }
  const double beta_h = (clamped_start ? 3.926602312047919 : kPi) / 16;
  EXPECT_NEAR(fine[0] / (std::pow(beta_h, 4) / 1440), 1.0, 0.03) << fine[0];
}

TEST(HermiteFeBeam, PinnedPinnedFrequenciesConvergeAtFourthOrder) { expect_fourth_order(false); }
TEST(HermiteFeBeam, ClampedPinnedFrequenciesConvergeAtFourthOrder) { expect_fourth_order(true); }

// The HRZ-lumped mass is a second-order approximation of the inertia.
TEST(HermiteFeBeam, LumpedMassFrequenciesConvergeAtSecondOrder) {
  const auto coarse = frequency_errors(16, true, false);
  const auto fine = frequency_errors(32, true, false);
  for (int n = 0; n < 3; ++n) {
    const double rate = std::log2(coarse[n] / fine[n]);
    EXPECT_GT(rate, 1.9) << "mode " << n + 1;
    EXPECT_LT(rate, 2.1) << "mode " << n + 1;
  }
}

// A uniform transverse load q = -rho A R''.e_y on a pinned-pinned and on a clamped-pinned beam,
// and a linear one q = -rho A alpha x on the pinned-pinned beam: Hermite elements with
// work-equivalent loads are exact at the nodes (round-off only).
TEST(HermiteFeBeam, StaticDeflectionIsExactAtTheNodes) {
  for (int k : {1, 3, 8}) {
    const HermiteFeProperties p = steel_bar(k);
    const double EI = p.E * p.I, L = p.length, rhoA = p.mass / p.length;
    for (int variant = 0; variant < 3; ++variant) {
      HermiteFeBeam e(p);
      LinkMotion m;
      const double acc = -9.81 * 100, alpha = 2000.0;  // theta = 0: R''.e_y = origin_acc.y
      if (variant < 2) m.origin_acc = {0, acc};
      else m.alpha = alpha;
      e.update(m, LinkCoupling{});
      const int last = e.nodes() - 1;
      auto fixed = with(axial_dofs(e), {B::v_dof(0), B::v_dof(last)});
      if (variant == 1) fixed.push_back(B::phi_dof(0));
      const Eigen::VectorXd q = static_solution(e, fixed);
      double worst = 0, peak = 0;
      for (int i = 0; i <= last; ++i) {
        const double x = e.node_stations()[i];
        double v = 0;
        if (variant == 0) v = -rhoA * acc * x * (L * L * L - 2 * L * x * x + x * x * x) / (24 * EI);
        if (variant == 1) v = -rhoA * acc * x * x * (3 * L * L - 5 * L * x + 2 * x * x) / (48 * EI);
        if (variant == 2)
          v = -rhoA * alpha / L * x * (7 * L * L * L * L - 10 * L * L * x * x + 3 * x * x * x * x) /
              (360 * EI) * L;
        worst = std::max(worst, std::abs(q[B::v_dof(i)] - v));
        peak = std::max(peak, std::abs(v));
      }
      EXPECT_LT(worst, 1e-11 * peak + 1e-300) << "k = " << k << " variant " << variant;
    }
  }
}

// An end moment M(0) = M0 (seed sign) on a pinned-pinned beam: v = M0/EI (x^2/2 - x^3/(6L) - xL/3),
// exact at the nodes; the moment output is then exactly M0 (1 - x/L) (the curvature is linear).
// A point force P at a = 0.37 L (between nodes) is nodally exact as well.
TEST(HermiteFeBeam, EndMomentAndPointForceAreExactAtTheNodes) {
  const HermiteFeProperties p = steel_bar(4);
  const double EI = p.E * p.I, L = p.length;
  HermiteFeBeam e(p);
  LinkCoupling c;
  c.start_moment = 3.0;
  e.update(LinkMotion{}, c);
  const int last = e.nodes() - 1;
  const auto fixed = with(axial_dofs(e), {B::v_dof(0), B::v_dof(last)});
  Eigen::VectorXd q = static_solution(e, fixed);
  HermiteFeBeam::NodalOutput out;
  e.nodal_output(q, out);
  for (int i = 0; i <= last; ++i) {
    const double x = e.node_stations()[i];
    const double v = 3.0 / EI * (x * x / 2 - x * x * x / (6 * L) - x * L / 3);
    EXPECT_NEAR(q[B::v_dof(i)], v, 1e-12 * std::abs(3.0 * L * L / EI));
    EXPECT_NEAR(out.moment[i], 3.0 * (1 - x / L), 1e-9);
  }

  LinkCoupling point;
  point.point_force = 5.0;
  point.point_station = 0.37 * L;
  e.update(LinkMotion{}, point);
  q = static_solution(e, fixed);
  const double a = point.point_station, b = L - a;
  for (int i = 0; i <= last; ++i) {
    const double x = e.node_stations()[i];
    const double v = x <= a ? 5.0 * b * x * (L * L - x * x - b * b) / (6 * L * EI)
                            : 5.0 * a * (L - x) * (L * L - (L - x) * (L - x) - a * a) / (6 * L * EI);
    EXPECT_NEAR(q[B::v_dof(i)], v, 1e-12 * 5.0 * L * L * L / EI) << "node " << i;
  }
}

// Southwell's coefficient of the uniform cantilever's first mode, from the exact non-rotating
// mode phi: S = int_0^L (L^2 - x^2)/2 phi'^2 dx / int_0^L phi^2 dx (per rho A Omega^2), by
// 200-interval composite 4-point Gauss. omega^2 = omega_0^2 + S Omega^2 + O(Omega^4) out of plane;
// in the plane of rotation the centrifugal softening subtracts Omega^2: S - 1.
double southwell_first_mode(double L) {
  const double bl = 1.8751040687119611, beta = bl / L;
  const double sigma = (std::cosh(bl) + std::cos(bl)) / (std::sinh(bl) + std::sin(bl));
  auto phi = [&](double x) {
    return std::cosh(beta * x) - std::cos(beta * x) - sigma * (std::sinh(beta * x) - std::sin(beta * x));
  };
  auto dphi = [&](double x) {
    return beta * (std::sinh(beta * x) + std::sin(beta * x) - sigma * (std::cosh(beta * x) - std::cos(beta * x)));
  };
  const double gx[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263};
  const double gw[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269};
  double num = 0, den = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i)
    for (int q = 0; q < 4; ++q) {
      const double x = (i + gx[q]) * L / n, w = gw[q] * L / n;
      num += w * (L * L - x * x) / 2 * dphi(x) * dphi(x);
      den += w * phi(x) * phi(x);
    }
  return num / den;
}

// A cantilever clamped at the hinge of a chord frame spinning at constant Omega (origin fixed):
// the tension rho A Omega^2 (L^2 - x^2)/2 comes from the hinge force Q_O = -rho A Omega^2 L^2 / 2.
// The first in-plane frequency must follow omega^2 = omega_0^2 + (S - 1) Omega^2 (S = 1.19334):
// stiffening by the tension, softening by the chord frame's centrifugal term. A wrong sign of
// either would give 2.19 or -1.19 instead of 0.19. Omega = 0.005 omega_0 keeps the O(Omega^4)
// bias at -2e-6 relative (measured -3e-5 at 0.02 omega_0, scaling with Omega^2) and the round-off
// of omega^2 - omega_0^2 small; measured errors 6.3e-4, 6.6e-6, 3.1e-6 (relative) at 2, 4, 8
// elements.
TEST(HermiteFeBeam, RotatingCantileverFollowsSouthwell) {
  const double S = southwell_first_mode(1.0);
  EXPECT_NEAR(S, 1.19334, 1e-5);  // the classical value
  double previous = 1;
  for (int k : {2, 4, 8}) {
    const HermiteFeProperties p = steel_bar(k);
    const double rhoA = p.mass / p.length;
    HermiteFeBeam e(p);
    const std::vector<int> fixed = {B::u_dof(0), B::v_dof(0), B::phi_dof(0)};
    e.update(LinkMotion{}, LinkCoupling{});
    const double w0 = omega_squared(e, fixed)[0];
    const double Omega = 0.005 * std::sqrt(w0);
    LinkMotion m;
    m.omega = Omega;
    LinkCoupling c;
    c.axial_start = -rhoA * Omega * Omega * p.length * p.length / 2;
    e.update(m, c);
    const double w = omega_squared(e, fixed)[0];
    const double coefficient = (w - w0) / (Omega * Omega);
    const double err = std::abs(coefficient - (S - 1)) / (S - 1);
    EXPECT_LT(err, previous) << "k = " << k;
    EXPECT_LT(err, k == 2 ? 1e-3 : 1e-5) << "k = " << k << ": " << coefficient << " vs " << S - 1;
    previous = err;
  }
}

// Pinned-pinned beam under an axial end force P (no motion): omega_1^2 = omega_0^2 (1 -+ P/P_cr),
// P_cr = pi^2 EI / L^2 (the mode stays sin(pi x/L), so the relation is exact). Q_O = +P pushes the
// start hinge into the link: compression, softening; Q_O = -P: tension, stiffening.
TEST(HermiteFeBeam, CompressionSoftensTensionStiffens) {
  const HermiteFeProperties p = steel_bar(16);
  const double Pcr = kPi * kPi * p.E * p.I / (p.length * p.length);
  HermiteFeBeam e(p);
  const int last = e.nodes() - 1;
  const auto fixed = with(axial_dofs(e), {B::v_dof(0), B::v_dof(last)});
  e.update(LinkMotion{}, LinkCoupling{});
  const double w0 = omega_squared(e, fixed)[0];
  for (double sign : {+1.0, -1.0}) {
    LinkCoupling c;
    c.axial_start = sign * 0.3 * Pcr;
    e.update(LinkMotion{}, c);
    EXPECT_NEAR(e.rigid_tension(0.5), -sign * 0.3 * Pcr, 1e-12 * Pcr);
    const double ratio = omega_squared(e, fixed)[0] / w0;
    EXPECT_NEAR(ratio, 1 - sign * 0.3, 1e-5) << (sign > 0 ? "compression" : "tension");
  }
}

// The work-equivalent rigid loads have the d'Alembert resultant of the uniform rod: force
// -m (R'' + (L/2)(alpha e_y - omega^2 e_x)) and moment about the start -(S1 R''.e_y + S2 alpha),
// S1 = m L/2, S2 = m L^2/3, in the chord frame of a link at theta = 0.7 rad.
TEST(HermiteFeBeam, RigidLoadsHaveTheDAlembertResultant) {
  const HermiteFeProperties p = steel_bar(5);
  HermiteFeBeam e(p);
  LinkMotion m;
  m.theta = 0.7, m.omega = 30, m.alpha = -400, m.origin_acc = {120, -80};
  e.update(m, LinkCoupling{});
  Eigen::VectorXd f(e.dofs());
  e.load(f);
  const double c = std::cos(m.theta), s = std::sin(m.theta);
  const double ax = m.origin_acc.x() * c + m.origin_acc.y() * s, ay = -m.origin_acc.x() * s + m.origin_acc.y() * c;
  const double L = p.length, mass = p.mass;
  double fx = 0, fy = 0, mo = 0;
  for (int i = 0; i < e.nodes(); ++i) {
    fx += f[B::u_dof(i)];
    fy += f[B::v_dof(i)];
    mo += e.node_stations()[i] * f[B::v_dof(i)] + f[B::phi_dof(i)];
  }
  EXPECT_NEAR(fx, -mass * (ax - L / 2 * m.omega * m.omega), 1e-12 * mass * 1e3);
  EXPECT_NEAR(fy, -mass * (ay + L / 2 * m.alpha), 1e-12 * mass * 1e3);
  EXPECT_NEAR(mo, -(e.first_moment() * ay + e.second_moment() * m.alpha), 1e-12 * mass * 1e3);
}

// End frames are an orthogonal change of the two end translations: H' = Q^T H Q, F' = Q^T F,
// the same frequencies, and to_chord_frame() undoes it.
TEST(HermiteFeBeam, EndFramesAreAnOrthogonalChangeOfVariables) {
  const HermiteFeProperties p = steel_bar(4);
  HermiteFeBeam plain(p), turned(p);
  LinkMotion m;
  m.omega = 20, m.alpha = 100, m.origin_acc = {5, 7};
  LinkCoupling c;
  c.axial_start = -40;
  plain.update(m, c);
  turned.set_end_frames(0.4, -1.1);
  turned.update(m, c);
  const int n = plain.dofs(), last = plain.nodes() - 1;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  auto rot = [](double b) {
    Eigen::Matrix2d r;
    r << std::cos(b), -std::sin(b), std::sin(b), std::cos(b);
    return r;
  };
  Q.block<2, 2>(0, 0) = rot(0.4);
  Q.block<2, 2>(3 * last, 3 * last) = rot(-1.1);
  const Eigen::MatrixXd H = dense(plain, 1.3, 0.2, 1.0), Ht = dense(turned, 1.3, 0.2, 1.0);
  EXPECT_LT((Ht - Q.transpose() * H * Q).norm(), 1e-12 * H.norm());
  Eigen::VectorXd f(n), ft(n);
  plain.load(f);
  turned.load(ft);
  EXPECT_LT((ft - Q.transpose() * f).norm(), 1e-12 * f.norm());
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -1, 2);
  EXPECT_LT((turned.to_chord_frame(q) - Q * q).norm(), 1e-14 * q.norm());
  Eigen::VectorXd y(n), yt(n);
  plain.apply(1.3, 0.2, 1.0, Q * q, y);
  turned.apply(1.3, 0.2, 1.0, q, yt);
  EXPECT_LT((yt - Q.transpose() * y).norm(), 1e-12 * y.norm());
}

// C = a M + b K_e, symmetric; H is symmetric, and apply() agrees with values().
TEST(HermiteFeBeam, DampingIsRayleighAndHIsSymmetric) {
  for (bool lumped : {false, true}) {
    HermiteFeBeam e(steel_bar(6, lumped));
    e.set_damping(3.0, 2e-4);
    LinkMotion m;
    m.omega = 15, m.origin_acc = {10, 0};
    LinkCoupling c;
    c.axial_start = 25;
    e.update(m, c);
    const Eigen::MatrixXd M = dense(e, 1, 0, 0), C = dense(e, 0, 1, 0), K = dense(e, 0, 0, 1);
    e.set_geometric_stiffness(false);
    e.update(m, c);
    const Eigen::MatrixXd Ke = dense(e, 0, 0, 1);
    EXPECT_LT((C - 3.0 * M - 2e-4 * Ke).norm(), 1e-12 * C.norm());
    EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm());
    EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
    EXPECT_EQ(M.isDiagonal(), lumped);
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(e.dofs(), 1, 3);
    Eigen::VectorXd y(e.dofs());
    e.apply(0.7, 0.1, 1.0, x, y);
    EXPECT_LT((y - dense(e, 0.7, 0.1, 1.0) * x).norm(), 1e-12 * y.norm());
    // The total translational mass is the rod's in both forms.
    double total = 0;
    for (int i = 0; i < e.nodes(); ++i)
      for (int j = 0; j < e.nodes(); ++j) total += M(B::v_dof(i), B::v_dof(j));
    EXPECT_NEAR(total, e.mass(), 1e-12);
  }
}

}  // namespace
}  // namespace flexlink
