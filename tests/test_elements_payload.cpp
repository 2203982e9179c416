// Payloads (point masses with rotary inertia) on the two flexible links and the rigid one: the
// frequency of a pinned-pinned link with a mass at mid-span (against Rayleigh's value and the exact
// frequency equation), the static sag under gravity, the rigid inertia (hand sums), the loads'
// d'Alembert resultant, the tension of a spinning link, the two lumped_fd forms, and the drive
// torque of a four-bar whose coupler carries a payload (against the payload's rate of kinetic energy).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "TestSupport.hpp"
#include "core/LinkLayout.hpp"
#include "core/Scene.hpp"
#include "elements/HermiteFeBeam.hpp"
#include "elements/HermiteFeLink.hpp"
#include "elements/LumpedFdLink.hpp"
#include "elements/RigidLink.hpp"
#include "mechanisms/FourBar.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;
using B = HermiteFeBeam;

// The seed's coupler: 0.8 m, 0.314 kg, EI = 40 N m^2, with a fibre distance and (for hermite_fe) an area.
LinkSpec rod(int n, std::vector<Payload> payloads = {}) {
  LinkSpec s;
  s.name = "rod";
  s.length = 0.8;
  s.mass = 0.314;
  s.mass_points = n;
  s.elements = n;
  s.E = 200e9;
  s.I = 2e-10;
  s.area = 4e-5;
  s.fibre_distance = 0.004;
  s.payloads = std::move(payloads);
  return s;
}
HermiteFeProperties fe_rod(int k, std::vector<Payload> payloads = {}) {
  const LinkSpec s = rod(k, std::move(payloads));
  HermiteFeProperties p;
  p.length = s.length, p.E = s.E, p.area = s.area, p.I = s.I, p.mass = s.mass, p.fibre_distance = s.fibre_distance;
  p.elements = k;
  p.payloads = s.payloads;
  return p;
}

template <class E>
Eigen::MatrixXd dense(const E& e, int n, double cM, double cC, double cK) {
  std::vector<double> v(e.pattern().size());
  e.values(cM, cC, cK, v.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t k = 0; k < v.size(); ++k) H(e.pattern()[k].first, e.pattern()[k].second) += v[k];
  return H;
}

// hermite_fe pinned-pinned in bending: every axial DOF and the end translations held.
std::vector<int> pinned_free(const HermiteFeBeam& e) {
  std::vector<int> f;
  for (int d = 0; d < e.dofs(); ++d) {
    const bool held = d % 3 == 0 || d == B::v_dof(0) || d == B::v_dof(e.nodes() - 1);
    if (!held) f.push_back(d);
  }
  return f;
}
Eigen::MatrixXd restrict(const Eigen::MatrixXd& A, const std::vector<int>& f) {
  Eigen::MatrixXd R(f.size(), f.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = 0; j < f.size(); ++j) R(i, j) = A(f[i], f[j]);
  return R;
}
double lowest_omega(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M);
  EXPECT_EQ(eig.info(), Eigen::Success);
  return std::sqrt(eig.eigenvalues()[0]);
}
double fd_omega(const LumpedFdLink& e) {
  return lowest_omega(dense(e, e.dofs(), 0, 0, 1), dense(e, e.dofs(), 1, 0, 0));
}
double fe_omega(const HermiteFeBeam& e) {
  const auto f = pinned_free(e);
  return lowest_omega(restrict(dense(e, e.dofs(), 0, 0, 1), f), restrict(dense(e, e.dofs(), 1, 0, 0), f));
}

// Exact first frequency of a pinned-pinned Euler-Bernoulli beam (mass m, length L) with a point
// mass M at mid-span. The symmetric mode on the half [0, L/2]: v = A sin(beta x) + B sinh(beta x)
// (pinned at 0), v'(L/2) = 0, and the mass's inertia force M omega^2 v(L/2) shared by both halves,
// EI v'''(L/2-) = -M omega^2 v(L/2) / 2. With u = beta L / 2 and omega^2 = EI beta^4 / (rho A):
//     tan u - tanh u = 2 m / (M u),
// u -> pi/2 as M -> 0, and u^4 -> 3 m / M (omega^2 -> 48 EI / (M L^3)) as M -> infinity.
double exact_midspan_omega(double EI, double L, double m, double M) {
  auto f = [&](double u) { return std::tan(u) - std::tanh(u) - 2 * m / (M * u); };
  double lo = 1e-6, hi = kPi / 2 - 1e-12;  // f(lo) < 0 < f(hi), f increasing
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  const double beta = 2 * (0.5 * (lo + hi)) / L;
  return beta * beta * std::sqrt(EI / (m / L));
}

// A mass M = m at mid-span: omega^2 = 48 EI / (L^3 (M + 0.4857 m)) by Rayleigh (the static
// deflection of the centre load as the mode), and the exact root above. Both elements converge to
// the exact value (lumped_fd at second order, hermite_fe at fourth) and sit within 1 % of Rayleigh's.
TEST(Payload, MidSpanMassFrequencyConvergesForBothElements) {
  const LinkSpec base = rod(1);
  const double EI = base.E * base.I, L = base.length, m = base.mass, M = m;
  const double rayleigh = std::sqrt(48 * EI / (L * L * L * (M + 0.4857 * m)));
  const double exact = exact_midspan_omega(EI, L, m, M);
  std::cout << "pinned-pinned, M = m at mid-span: exact omega1 " << exact << " rad/s, Rayleigh " << rayleigh
            << " rad/s (Rayleigh / exact - 1 = " << rayleigh / exact - 1 << ")\n";
  EXPECT_NEAR(rayleigh / exact, 1, 0.01);  // Rayleigh's estimate is an upper bound, close here
  EXPECT_GE(rayleigh, exact);
  const Payload mid{.at = L / 2, .mass = M, .inertia = 0, .where = ""};
  // The order of convergence is the check (the error's size depends on the constant): lumped_fd's
  // error must fall by at least 3.5 per doubling of N from N = 20 on (second order, 4), hermite_fe's
  // by at least 14 per doubling of k from k = 4 on (fourth order, 16).
  double previous = 1;
  for (int n : {10, 20, 40, 80, 160}) {
    const LumpedFdLink e(rod(n, {mid}));
    ASSERT_EQ(e.dofs(), n + 1);  // the payload is a mass point of its own
    const double w = fd_omega(e), err = std::abs(w / exact - 1);
    std::cout << "  lumped_fd N = " << n << ": omega1 " << w << ", error vs exact " << err << ", vs Rayleigh "
              << w / rayleigh - 1 << "\n";
    if (n > 20) EXPECT_GT(previous / err, 3.5) << n;
    previous = err;
  }
  EXPECT_LT(previous, 1e-4);
  {
    const LumpedFdLink e(rod(160, {mid}));
    EXPECT_NEAR(fd_omega(e) / rayleigh, 1, 0.01);
  }
  previous = 1;
  for (int k : {2, 4, 8, 16}) {
    const HermiteFeBeam e(fe_rod(k, {mid}));
    ASSERT_EQ(e.elements(), k);
    const double w = fe_omega(e), err = std::abs(w / exact - 1);
    std::cout << "  hermite_fe k = " << k << ": omega1 " << w << ", error vs exact " << err << ", vs Rayleigh "
              << w / rayleigh - 1 << "\n";
    if (k > 4) EXPECT_GT(previous / err, 14) << k;
    previous = err;
    EXPECT_NEAR(w / rayleigh, 1, 0.01);
  }
  EXPECT_LT(previous, 1e-6);
}

// A horizontal pinned-pinned link at rest under gravity with a payload P = M g at mid-span: the
// mid-span sag is P L^3 / (48 EI) + 5 w L^4 / (384 EI), w = m g / L.
TEST(Payload, StaticSagUnderGravity) {
  const LinkSpec base = rod(1);
  const double EI = base.E * base.I, L = base.length, m = base.mass, M = 0.5, g = 9.81;
  const double sag = M * g * L * L * L / (48 * EI) + 5 * (m * g / L) * std::pow(L, 4) / (384 * EI);
  LinkMotion rest;
  rest.gravity = {0, -g};
  const Payload mid{.at = L / 2, .mass = M, .inertia = 0, .where = ""};
  double previous = 1;
  for (int n : {16, 32, 64, 128}) {
    LumpedFdLink e(rod(n, {mid}));
    e.update(rest, LinkCoupling{});
    Eigen::VectorXd f(e.dofs());
    e.load(f);
    const Eigen::VectorXd v = dense(e, e.dofs(), 0, 0, 1).ldlt().solve(f);
    const int centre = n / 2;  // stations 0..n/2-1, the payload's, then the far half
    ASSERT_DOUBLE_EQ(e.stations()[centre], L / 2);
    const double err = std::abs(-v[centre] / sag - 1);
    std::cout << "  lumped_fd N = " << n << ": mid-span sag " << -v[centre] << " m (closed form " << sag
              << "), relative error " << err << "\n";
    EXPECT_LT(err, previous);
    previous = err;
  }
  EXPECT_LT(previous, 1e-3);
  for (int k : {2, 6}) {
    HermiteFeBeam e(fe_rod(k, {mid}));
    e.update(rest, LinkCoupling{});
    Eigen::VectorXd f(e.dofs());
    e.load(f);
    const auto fr = pinned_free(e);
    Eigen::VectorXd ff(fr.size());
    for (std::size_t i = 0; i < fr.size(); ++i) ff[i] = f[fr[i]];
    const Eigen::VectorXd q = restrict(dense(e, e.dofs(), 0, 0, 1), fr).ldlt().solve(ff);
    double v_mid = 0;
    for (std::size_t i = 0; i < fr.size(); ++i)
      if (fr[i] == B::v_dof(k / 2)) v_mid = q[i];
    ASSERT_DOUBLE_EQ(e.node_stations()[k / 2], L / 2);
    EXPECT_NEAR(-v_mid / sag, 1, 1e-10) << "hermite_fe is nodally exact, k = " << k;
  }
}

// LinkInertia (what the rigid reactions use) of links with payloads equals the hand sums.
TEST(Payload, RigidInertiaIsTheHandSum) {
  const double L = 0.8, m = 0.314, rhoA = m / L;
  const Payload p1{.at = 0.3, .mass = 0.2, .inertia = 1e-4, .where = ""};
  const Payload p0{.at = 0.0, .mass = 0.05, .inertia = 2e-5, .where = ""};  // on the start hinge
  const Payload pL{.at = L, .mass = 0.07, .inertia = 0, .where = ""};        // on the far hinge
  const double pm = p1.mass + p0.mass + pL.mass;
  const double p_first = p1.mass * p1.at + pL.mass * L;
  const double p_second = p1.mass * p1.at * p1.at + p1.inertia + p0.inertia + pL.mass * L * L;
  // hermite_fe: the uniform rod's m L/2, m L^2/3 plus the payloads.
  {
    const HermiteFeLink e(rod(6, {p1, p0, pL}));
    const LinkInertia in = link_inertia(e);
    EXPECT_NEAR(in.mass, m + pm, 1e-15);
    EXPECT_NEAR(in.first_moment, m * L / 2 + p_first, 1e-15);
    EXPECT_NEAR(in.second_moment, m * L * L / 3 + p_second, 1e-15);
  }
  // lumped_fd: N = 10 over the pieces [0, 0.3] and [0.3, 0.8]: 4 and 6 cells (0.075 m and 0.5/6 m);
  // the points at the cells' centres miss each cell's own rho A w^3 / 12.
  {
    const LumpedFdLink e(rod(10, {p1, p0, pL}));
    ASSERT_EQ(e.dofs(), 11);
    const double w0 = 0.075, w1 = 0.5 / 6;
    const double cells = rhoA * (4 * w0 * w0 * w0 + 6 * w1 * w1 * w1) / 12;
    const LinkInertia in = link_inertia(e);
    EXPECT_NEAR(in.mass, m + pm, 1e-15);
    EXPECT_NEAR(in.first_moment, m * L / 2 + p_first, 1e-15);
    EXPECT_NEAR(in.second_moment, m * L * L / 3 - cells + p_second, 1e-15);
    EXPECT_NEAR(e.stations()[4], 0.3, 1e-16);  // the payload's own point, between the two pieces
    EXPECT_NEAR(e.station_mass(4), p1.mass, 1e-16);
  }
  // A rigid link: the uniform rod and the payloads.
  {
    LinkSpec s = rod(0, {p1, p0, pL});
    s.rigid = true;
    const RigidLink e(s);
    EXPECT_NEAR(e.mass(), m + pm, 1e-15);
    EXPECT_NEAR(e.first_moment(), m * L / 2 + p_first, 1e-15);
    EXPECT_NEAR(e.second_moment(), m * L * L / 3 + p_second, 1e-15);
  }
}

// hermite_fe: the rigid loads with payloads (their d'Alembert forces on the nodes, the couple
// -J alpha on the rotation) have the resultant of the link's LinkInertia (what the mechanism's
// reactions balance): force -(m R'' + S1 (alpha e_y - omega^2 e_x)), moment -(S1 R''.e_y + S2 alpha).
TEST(Payload, FiniteElementLoadsHaveTheInertiaResultant) {
  const Payload p1{.at = 0.3, .mass = 0.2, .inertia = 1e-3, .where = ""};
  const Payload p2{.at = 0.0, .mass = 0.05, .inertia = 2e-4, .where = ""};
  HermiteFeBeam e(fe_rod(5, {p1, p2}));
  LinkMotion mo;
  mo.theta = 0.7, mo.omega = 30, mo.alpha = -400, mo.origin_acc = {120, -80};
  e.update(mo, LinkCoupling{});
  Eigen::VectorXd f(e.dofs());
  e.load(f);
  const double c = std::cos(mo.theta), s = std::sin(mo.theta);
  const double ax = mo.origin_acc.x() * c + mo.origin_acc.y() * s, ay = -mo.origin_acc.x() * s + mo.origin_acc.y() * c;
  double fx = 0, fy = 0, moment = 0;
  for (int i = 0; i < e.nodes(); ++i) {
    fx += f[B::u_dof(i)];
    fy += f[B::v_dof(i)];
    moment += e.node_stations()[i] * f[B::v_dof(i)] + f[B::phi_dof(i)];
  }
  const double S1 = e.first_moment(), S2 = e.second_moment(), mass = e.mass();
  EXPECT_NEAR(fx, -(mass * ax - S1 * mo.omega * mo.omega), 1e-12 * 1e3);
  EXPECT_NEAR(fy, -(mass * ay + S1 * mo.alpha), 1e-12 * 1e3);
  EXPECT_NEAR(moment, -(S1 * ay + S2 * mo.alpha), 1e-12 * 1e3);
  // The couple alone: without the inertias, the payloads' nodes' rotations carry J alpha less.
  HermiteFeBeam plain(fe_rod(5, {{.at = 0.3, .mass = 0.2, .inertia = 0, .where = ""},
                                 {.at = 0.0, .mass = 0.05, .inertia = 0, .where = ""}}));
  plain.update(mo, LinkCoupling{});
  Eigen::VectorXd f0(plain.dofs());
  plain.load(f0);
  EXPECT_NEAR(f[B::phi_dof(0)] - f0[B::phi_dof(0)], -p2.inertia * mo.alpha, 1e-12);
  int node = -1;
  for (int i = 0; i < e.nodes(); ++i)
    if (std::abs(e.node_stations()[i] - 0.3) < 1e-12) node = i;
  ASSERT_GE(node, 0);
  EXPECT_NEAR(f[B::phi_dof(node)] - f0[B::phi_dof(node)], -p1.inertia * mo.alpha, 1e-12);
}

// A link spinning at Omega about its start hinge (hinge force Q_O = -S1 Omega^2): the tension of the
// rigid motion is Omega^2 (S1 - S(x)), S(x) the first moment of the mass left of x, so it drops by
// m_p Omega^2 a across a payload at a. hermite_fe's T(x) and lumped_fd's axial output show it.
TEST(Payload, SpinningLinkTensionStepsAtThePayload) {
  const double L = 0.8, m = 0.314, rhoA = m / L, a = 0.3, mp = 0.2, W = 40;
  const Payload p{.at = a, .mass = mp, .inertia = 0, .where = ""};
  LinkMotion mo;
  mo.omega = W;
  LinkCoupling cp;
  const double S1 = m * L / 2 + mp * a;
  cp.axial_start = -S1 * W * W;
  auto tension = [&](double x) { return W * W * (S1 - rhoA * x * x / 2 - (x > a ? mp * a : 0.0)); };
  HermiteFeBeam e(fe_rod(8, {p}));
  e.update(mo, cp);
  for (double x : {0.0, 0.1, 0.299, 0.301, 0.5, 0.8})
    EXPECT_NEAR(e.rigid_tension(x), tension(x), 1e-10 * S1 * W * W) << "x " << x;
  LumpedFdLink l(rod(20, {p}));
  l.update(mo, cp);
  StationOutput out;
  l.output(Eigen::VectorXd::Zero(l.dofs()), kAxialForce, out);
  // Mass point j: the mean of the tensions of the cells on its two sides (a stepwise T, exact
  // at the cell centres of the discrete masses): check the payload's neighbours bracket its step.
  for (int j = 0; j < l.dofs(); ++j) {
    const double x = l.stations()[j];
    if (x == a) {
      EXPECT_NEAR(out.axial_force[j], tension(a) - 0.5 * mp * a * W * W, 0.02 * tension(0)) << "payload point";
    } else {
      EXPECT_NEAR(out.axial_force[j], tension(x), 0.02 * tension(0)) << "x " << x;
    }
  }
}

// lumped_fd's two forms stay one system with payloads (mass points of their own and the couples of
// their rotary inertia): H_load = B H_moment and F_load = B F_moment.
TEST(Payload, LumpedLoadFormIsTheMomentFormTimesTheSecondDifference) {
  const LinkSpec s = rod(9, {{.at = 0.3, .mass = 0.2, .inertia = 1e-3, .where = ""},
                             {.at = 0.0, .mass = 0.05, .inertia = 2e-4, .where = ""},
                             {.at = 0.8, .mass = 0.04, .inertia = 3e-4, .where = ""}});
  LumpedFdLink load(s);
  LumpedFdMomentLink moment(s);
  const int n = load.dofs();
  LinkMotion mo;
  mo.theta = 0.4, mo.omega = 25, mo.alpha = -300, mo.origin_acc = {60, -20};
  LinkCoupling cp;
  cp.axial_start = -12, cp.start_moment = 0.7;
  load.update(mo, cp);
  moment.update(mo, cp);
  Eigen::MatrixXd Bm = Eigen::MatrixXd::Zero(n, n);
  for (int p = 0; p < n; ++p) {
    Bm(p, p) = -(1.0 / load.h(p + 1) + 1.0 / load.h(p + 2));
    if (p + 1 < n) Bm(p, p + 1) = 1.0 / load.h(p + 2);
    if (p > 0) Bm(p, p - 1) = 1.0 / load.h(p + 1);
  }
  const Eigen::MatrixXd Hl = dense(load, n, 2.0, 0.3, 1.0), Hm = dense(moment, n, 2.0, 0.3, 1.0);
  EXPECT_LT((Hl - Bm * Hm).norm(), 1e-10 * Hl.norm());
  Eigen::VectorXd fl(n), fm(n);
  load.load(fl);
  moment.load(fm);
  EXPECT_LT((fl - Bm * fm).norm(), 1e-10 * fl.norm());
  // The couples matter: without the inertias the loads differ.
  LinkSpec s0 = s;
  for (Payload& p : s0.payloads) p.inertia = 0;
  LumpedFdLink load0(s0);
  load0.update(mo, cp);
  Eigen::VectorXd f0(n);
  load0.load(f0);
  EXPECT_GT((fl - f0).norm(), 1e-3 * fl.norm());
}

// lumped_fd's statics with a payload's couple: a pinned link at rest with angular acceleration
// alpha and no other load (R'' = 0) whose only payload sits on a mass point: the bending moment at
// the stations is the moment diagram of the beam's own inertia -rho A alpha x plus the couple
// C = -J alpha at a, -C x/L left of it and C (1 - x/L) right (seed sign), the mean at a itself.
TEST(Payload, LumpedCoupleMakesItsMomentDiagram) {
  const double L = 0.8, a = 0.4, J = 2e-3, alpha = 50, m = 0.314, rhoA = m / L;
  LumpedFdLink e(rod(40, {{.at = a, .mass = 1e-9, .inertia = J, .where = ""}}));
  LinkMotion mo;
  mo.alpha = alpha;
  e.update(mo, LinkCoupling{});
  Eigen::VectorXd f(e.dofs());
  e.load(f);
  const Eigen::VectorXd v = dense(e, e.dofs(), 0, 0, 1).ldlt().solve(f);
  Eigen::VectorXd M(e.dofs());
  e.moment(v, M);
  const double C = -J * alpha;
  for (int j = 0; j < e.dofs(); ++j) {
    const double x = e.stations()[j];
    // The lumped masses' own moment: sum_i G(x, x_i) (-m_i alpha x_i), G the pinned beam's.
    double own = 0;
    for (int i = 0; i < e.dofs(); ++i) {
      const double xi = e.stations()[i];
      own += (x * (xi / L - 1) + std::max(x - xi, 0.0)) * (-e.station_mass(i) * alpha * xi);
    }
    const double couple = x < a ? C * x / L : x > a ? -C * (1 - x / L) : 0.5 * (C * x / L - C * (1 - x / L));
    EXPECT_NEAR(M[j], own + couple, 1e-9 * std::abs(C)) << "x " << x;
  }
  (void)rhoA;
}

// apply() is values() times a vector with payloads and segments, moving (geometric and centrifugal
// terms on), damped, and with end frames turned (hermite_fe's shared hinges).
TEST(Payload, ApplyEqualsValues) {
  LinkSpec s = rod(7, {{.at = 0.3, .mass = 0.2, .inertia = 1e-3, .where = ""},
                       {.at = 0.0, .mass = 0.05, .inertia = 2e-4, .where = ""},
                       {.at = 0.8, .mass = 0.04, .inertia = 1e-4, .where = ""}});
  LinkSegment a, b;
  a.length = 0.5, a.E = 200e9, a.I = 2e-10, a.area = 4e-5, a.fibre_distance = 0.004, a.mass = 0.2;
  b = a;
  b.length = 0.3, b.I = 1e-10, b.mass = 0.1;
  s.segments = {a, b};
  s.mass = 0.3;
  LinkMotion mo;
  mo.theta = 0.3, mo.omega = 20, mo.alpha = 50, mo.origin_acc = {10, -4};
  LinkCoupling cp;
  cp.axial_start = -7;
  auto check = [&](LinkElement& e, const char* what) {
    e.set_damping(3, 1e-4);
    e.update(mo, cp);
    const int n = e.dofs();
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1, 2);
    Eigen::VectorXd y(n);
    e.apply(2.0, 0.5, 1.0, x, y);
    const Eigen::MatrixXd H = dense(e, n, 2.0, 0.5, 1.0);
    EXPECT_LT((H * x - y).norm(), 1e-12 * (H * x).norm()) << what;
    EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm()) << what;
  };
  LumpedFdLink l(s);
  check(l, "lumped_fd");
  for (bool lumped : {false, true}) {
    s.lumped_mass = lumped;
    HermiteFeLink f(s);
    HermiteFeEnd start, end;
    start.translation = end.translation = HermiteFeEnd::Translation::shared;
    f.set_ends(start, end);
    check(f, lumped ? "hermite_fe lumped" : "hermite_fe consistent");
  }
}

// The four-bar's drive torque with a payload on the coupler: the extra torque times the crank's
// speed is the payload's own rate of kinetic energy, d/dt (m |v_p|^2 / 2 + J omega2^2 / 2), with
// v_p = v_A + a omega2 e_y2 from the rigid kinematics (fourth-order central differences in time).
// The reference scene has a negligible payload at the same place, so that both couplers have the
// same grid of mass points (a payload's point splits the cells) and only the payload differs.
TEST(Payload, FourBarDriveTorqueCarriesTheCouplerPayload) {
  const double a = 0.35, mp = 0.6, J = 4e-3;
  const Scene light = load_scene(test::seed_scene_path(),
                                 {"mechanism.links.coupler.payloads=[{at: 0.35, mass: 1e-12}]"});
  const Scene loaded = load_scene(test::seed_scene_path(),
                                  {"mechanism.links.coupler.payloads=[{at: 0.35, mass: 0.6, inertia: 4e-3}]"});
  const MechanismParts p0 = read_four_bar(light.mechanism, "load"), p1 = read_four_bar(loaded.mechanism, "load");
  const double tiny = 1e-12;  // the reference's payload
  EXPECT_NEAR(p1.mechanism->link(1).mass - p0.mechanism->link(1).mass, mp - tiny, 1e-15);
  EXPECT_NEAR(p1.mechanism->link(1).first_moment - p0.mechanism->link(1).first_moment, (mp - tiny) * a, 1e-15);
  EXPECT_NEAR(p1.mechanism->link(1).second_moment - p0.mechanism->link(1).second_moment, (mp - tiny) * a * a + J,
              1e-15);
  const double L1 = p0.mechanism->link(0).length;
  auto payload_energy = [&](double t) {
    RigidState r;
    p1.mechanism->evaluate(t, r);
    const LinkMotion &crank = r.motion[0], &coupler = r.motion[1];
    const Eigen::Vector2d vA = L1 * crank.omega * Eigen::Vector2d(-std::sin(crank.theta), std::cos(crank.theta));
    const Eigen::Vector2d vp = vA + a * coupler.omega * Eigen::Vector2d(-std::sin(coupler.theta), std::cos(coupler.theta));
    return 0.5 * mp * vp.squaredNorm() + 0.5 * J * coupler.omega * coupler.omega;
  };
  const double h = 1e-3;
  double largest = 0;
  for (double t : {0.2, 0.9, 1.6, 2.4, 2.95}) {
    RigidState r0, r1;
    p0.mechanism->evaluate(t, r0);
    p1.mechanism->evaluate(t, r1);
    const double extra_power = (r1.drive_torque - r0.drive_torque) * r1.drive_speed;
    const double dke = (-payload_energy(t + 2 * h) + 8 * payload_energy(t + h) - 8 * payload_energy(t - h) +
                        payload_energy(t - 2 * h)) / (12 * h);
    EXPECT_NEAR(extra_power, dke, 1e-8 * std::abs(dke) + 1e-15) << "t " << t;
    largest = std::max(largest, std::abs(r1.drive_torque - r0.drive_torque) / std::abs(r0.drive_torque));
  }
  std::cout << "  largest relative change of the drive torque by the payload: " << largest << "\n";
  EXPECT_GT(largest, 0.05);  // the payload changes the torque visibly
}

}  // namespace
}  // namespace flexlink
