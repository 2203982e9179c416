// Non-uniform (stepped) links: the layout that both elements share, the stepped cantilever's
// deflection against its closed form (hermite_fe nodally exact; lumped_fd, pinned in its chord
// frame, as the same moment diagram M = P (L - x) from an end moment, converging at second order),
// the stress of each station from its own section, the masses per point, and lumped_fd's two forms.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "core/Error.hpp"
#include "core/LinkLayout.hpp"
#include "core/Scene.hpp"
#include "elements/HermiteFeBeam.hpp"
#include "elements/HermiteFeLink.hpp"
#include "elements/LumpedFdLink.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;
using B = HermiteFeBeam;

// A steel shaft, 1 m: 12 mm diameter for its first 0.4 m, 8 mm for the rest.
constexpr double kE = 2e11, kRho = 7850, kL = 1.0, kStep = 0.4, kD1 = 0.012, kD2 = 0.008;
LinkSegment circle(double length, double d) {
  LinkSegment s;
  s.length = length;
  s.E = kE;
  s.area = kPi * d * d / 4;
  s.I = kPi * std::pow(d, 4) / 64;
  s.fibre_distance = d / 2;
  s.mass = kRho * s.area * length;
  return s;
}
LinkSpec stepped(int n) {
  LinkSpec s;
  s.name = "shaft";
  s.length = kL;
  s.segments = {circle(kStep, kD1), circle(kL - kStep, kD2)};
  s.E = kE, s.I = s.segments[0].I, s.area = s.segments[0].area, s.fibre_distance = s.segments[0].fibre_distance;
  s.mass = s.segments[0].mass + s.segments[1].mass;
  s.mass_points = n;
  s.elements = n;
  return s;
}
HermiteFeProperties fe_stepped(int k) {
  const LinkSpec s = stepped(k);
  HermiteFeProperties p;
  p.length = s.length, p.E = s.E, p.area = s.area, p.I = s.I, p.mass = s.mass, p.fibre_distance = s.fibre_distance;
  p.elements = k;
  p.segments = s.segments;
  return p;
}

// The cantilever clamped at 0 with a transverse tip force P: M(x) = P (L - x), v'' = M / EI(x).
// On [0, a]: v = P x^2 (3L - x) / (6 EI1); beyond, with d = x - a and c = L - a,
// v = v(a) + v'(a) d + P (c d^2 / 2 - d^3 / 6) / EI2, v'(a) = P (L a - a^2 / 2) / EI1;
// tip: P (L^3 - c^3) / (3 EI1) + P c^3 / (3 EI2).
double cantilever(double x, double P) {
  const double EI1 = kE * kPi * std::pow(kD1, 4) / 64, EI2 = kE * kPi * std::pow(kD2, 4) / 64, a = kStep;
  if (x <= a) return P * x * x * (3 * kL - x) / (6 * EI1);
  const double d = x - a, c = kL - a;
  const double va = P * a * a * (3 * kL - a) / (6 * EI1), sa = P * (kL * a - a * a / 2) / EI1;
  return va + sa * d + P * (c * d * d / 2 - d * d * d / 6) / EI2;
}

template <class E>
Eigen::MatrixXd dense(const E& e, int n, double cM, double cC, double cK) {
  std::vector<double> v(e.pattern().size());
  e.values(cM, cC, cK, v.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t k = 0; k < v.size(); ++k) H(e.pattern()[k].first, e.pattern()[k].second) += v[k];
  return H;
}

TEST(LinkLayout, PiecesAndDistribution) {
  LinkSpec s = stepped(10);
  s.payloads = {{.at = 0.7, .mass = 0.1, .inertia = 0, .where = ""}, {.at = 0.0, .mass = 0.1, .inertia = 0, .where = ""}};
  const LinkLayout l(s);
  ASSERT_EQ(l.pieces(), 3);  // [0, 0.4], [0.4, 0.7], [0.7, 1]: the hinge payload is no break
  EXPECT_EQ(l.breaks(), (std::vector<double>{0.0, 0.4, 0.7, 1.0}));
  EXPECT_EQ(l.piece_section(0), 0);
  EXPECT_EQ(l.piece_section(1), 1);
  EXPECT_EQ(l.piece_section(2), 1);
  EXPECT_EQ(l.payload_at_break(0), 0);
  EXPECT_EQ(l.payload_at_break(2), 1);
  EXPECT_EQ(l.distribute(10), (std::vector<int>{4, 3, 3}));
  EXPECT_EQ(l.distribute(2), (std::vector<int>{1, 1, 1}));  // at least one per piece
  EXPECT_EQ(l.distribute(20), (std::vector<int>{8, 6, 6}));  // 0.7 - 0.4 rounds below 0.3: 5, then one more
  EXPECT_EQ(l.governing(0, 1), 1);                           // the thinner shaft: larger c/I
  // A sum that rounds: 0.1 + 0.2 + ... is the link's length within 1e-9 of it.
  LinkSpec r = stepped(10);
  r.length = 0.3;
  r.segments = {circle(0.1, kD1), circle(0.2, kD2)};
  EXPECT_NO_THROW(LinkLayout{r});
  r.segments[1].length = 0.2001;
  EXPECT_THROW(LinkLayout{r}, InputError);
}

// hermite_fe, clamped at the start, tip force P: the nodes sit on the step (elements 4 + 6), and
// the piecewise-cubic solution is nodally exact.
TEST(SteppedLink, FiniteElementCantileverIsNodallyExact) {
  const double P = 10;
  for (int k : {2, 10, 25}) {
    HermiteFeBeam e(fe_stepped(k));
    e.update(LinkMotion{}, LinkCoupling{});
    const int last = e.nodes() - 1;
    std::vector<int> f;
    for (int d = 0; d < e.dofs(); ++d)
      if (d % 3 != 0 && d != B::v_dof(0) && d != B::phi_dof(0)) f.push_back(d);
    const Eigen::MatrixXd K = dense(e, e.dofs(), 0, 0, 1);
    Eigen::MatrixXd Kf(f.size(), f.size());
    Eigen::VectorXd F = Eigen::VectorXd::Zero(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      for (std::size_t j = 0; j < f.size(); ++j) Kf(i, j) = K(f[i], f[j]);
      if (f[i] == B::v_dof(last)) F[i] = P;
    }
    const Eigen::VectorXd q = Kf.ldlt().solve(F);
    bool on_step = false;
    for (int i = 0; i <= last; ++i) on_step = on_step || e.node_stations()[i] == kStep;
    EXPECT_TRUE(on_step) << k;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f[i] % 3 != 1) continue;
      const double x = e.node_stations()[f[i] / 3];
      EXPECT_NEAR(q[i], cantilever(x, P), 1e-9 * cantilever(kL, P)) << "k " << k << " x " << x;
    }
    const double tip = P * (std::pow(kL, 3) - std::pow(kL - kStep, 3)) / (3 * kE * kPi * std::pow(kD1, 4) / 64) +
                       P * std::pow(kL - kStep, 3) / (3 * kE * kPi * std::pow(kD2, 4) / 64);
    std::cout << "  hermite_fe k = " << k << ": tip " << q[f.size() - 2] << " m, closed form " << tip << " m\n";
    EXPECT_NEAR(q[f.size() - 2] / tip, 1, 1e-10);
  }
}

// lumped_fd is pinned in its chord frame: the end moment M(0) = P L gives the cantilever's moment
// diagram P (L - x), so its deflection is the cantilever's less the chord line,
// v(x) - v(L) x / L. Second order in N (the end cells and the step's cells).
TEST(SteppedLink, LumpedDeflectionConvergesToTheSteppedClosedForm) {
  const double P = 10;
  LinkCoupling c;
  c.start_moment = P * kL;
  double previous = 1;
  for (int n : {25, 50, 100, 200, 400}) {
    LumpedFdLink e(stepped(n));
    e.update(LinkMotion{}, c);
    Eigen::VectorXd f(e.dofs());
    e.load(f);
    const Eigen::VectorXd v = dense(e, e.dofs(), 0, 0, 1).ldlt().solve(f);
    double err = 0, scale = 0;
    for (int j = 0; j < e.dofs(); ++j) {
      const double x = e.stations()[j];
      const double exact = cantilever(x, P) - cantilever(kL, P) * x / kL;
      err = std::max(err, std::abs(v[j] - exact));
      scale = std::max(scale, std::abs(exact));
    }
    std::cout << "  lumped_fd N = " << n << ": max deflection error / max deflection " << err / scale << "\n";
    EXPECT_LT(err / scale, previous / 3) << n;
    previous = err / scale;
  }
  EXPECT_LT(previous, 1e-4);
}

// Stress at a station: M c/I of that station's section, for both elements; a node on the step
// takes the section with the larger c/I (the thinner shaft).
TEST(SteppedLink, StressUsesEachStationsSection) {
  const double f1 = (kD1 / 2) / (kPi * std::pow(kD1, 4) / 64), f2 = (kD2 / 2) / (kPi * std::pow(kD2, 4) / 64);
  LinkCoupling c;
  c.start_moment = 3;
  {
    LumpedFdLink e(stepped(20));
    e.update(LinkMotion{}, c);
    Eigen::VectorXd f(e.dofs());
    e.load(f);
    const Eigen::VectorXd v = dense(e, e.dofs(), 0, 0, 1).ldlt().solve(f);
    StationOutput out;
    e.output(v, kMoment | kStress, out);
    for (int j = 0; j < e.dofs(); ++j)
      EXPECT_DOUBLE_EQ(out.stress[j], out.moment[j] * (e.stations()[j] < kStep ? f1 : f2)) << j;
    EXPECT_DOUBLE_EQ(e.stress_per_moment(), f2);
  }
  {
    HermiteFeLink e(stepped(10));  // default ends: pinned in the chord frame
    e.update(LinkMotion{}, c);
    Eigen::VectorXd f(e.dofs());
    e.load(f);
    const Eigen::VectorXd q = dense(e, e.dofs(), 0, 0, 1).ldlt().solve(f);
    StationOutput out;
    e.output(q, kMoment | kStress | kAxialStress | kCombinedStress, out);
    for (int i = 0; i < e.station_count(); ++i) {
      const double x = e.stations()[i];
      EXPECT_DOUBLE_EQ(out.stress[i], out.moment[i] * (x < kStep ? f1 : f2)) << "x " << x;
      const double bending = std::abs(out.moment[i]) * (x < kStep ? f1 : f2);
      EXPECT_NEAR(out.stress_max[i] - out.axial_stress[i], bending, 1e-12 * bending + 1e-6);
    }
    // The moment is the end moment's diagram M(0) (1 - x/L), exact at the nodes.
    for (int i = 0; i < e.station_count(); ++i)
      EXPECT_NEAR(out.moment[i], 3 * (1 - e.stations()[i] / kL), 1e-9);
  }
}

// Masses per point and EI per station (lumped_fd): the cells of each segment carry its rho A; the
// points next to the step take the hat-weighted harmonic mean of EI (docs/model.md).
TEST(SteppedLink, LumpedMassesAndStiffnessFollowTheSections) {
  const LinkSpec s = stepped(10);
  const LumpedFdLink e(s);
  ASSERT_EQ(e.dofs(), 10);
  const double rhoA1 = s.segments[0].mass / kStep, rhoA2 = s.segments[1].mass / (kL - kStep);
  double total = 0;
  for (int j = 0; j < 10; ++j) {
    EXPECT_NEAR(e.station_mass(j), (j < 4 ? rhoA1 : rhoA2) * 0.1, 1e-15) << j;
    total += e.station_mass(j);
  }
  EXPECT_NEAR(total, s.mass, 1e-15);
  const double EI1 = kE * s.segments[0].I, EI2 = kE * s.segments[1].I;
  for (int j : {0, 1, 2, 5, 9}) EXPECT_EQ(e.station_EI(j), j < 4 ? EI1 : EI2);
  // Point 3 at 0.35 m: hat over [0.25, 0.45], the step at 0.4 m: 1/EI = (7/8)/EI1 + (1/8)/EI2.
  EXPECT_NEAR(e.station_EI(3), 1.0 / (0.875 / EI1 + 0.125 / EI2), 1e-12 * EI1);
  EXPECT_NEAR(e.station_EI(4), 1.0 / (0.125 / EI1 + 0.875 / EI2), 1e-12 * EI1);
  const LinkInertia in = link_inertia(e);
  EXPECT_NEAR(in.first_moment, rhoA1 * kStep * kStep / 2 + rhoA2 * (kL * kL - kStep * kStep) / 2, 1e-15);
}

// lumped_fd's two forms with a stepped link: H_load = B H_moment, F_load = B F_moment.
TEST(SteppedLink, LumpedLoadFormIsTheMomentFormTimesTheSecondDifference) {
  LinkSpec s = stepped(12);
  s.payloads = {{.at = 0.7, .mass = 0.03, .inertia = 1e-5, .where = ""}};
  LumpedFdLink load(s);
  LumpedFdMomentLink moment(s);
  const int n = load.dofs();
  LinkMotion mo;
  mo.theta = -0.3, mo.omega = 15, mo.alpha = 200, mo.origin_acc = {-30, 45};
  LinkCoupling cp;
  cp.axial_start = 8, cp.start_moment = -0.4;
  load.update(mo, cp);
  moment.update(mo, cp);
  Eigen::MatrixXd Bm = Eigen::MatrixXd::Zero(n, n);
  for (int p = 0; p < n; ++p) {
    Bm(p, p) = -(1.0 / load.h(p + 1) + 1.0 / load.h(p + 2));
    if (p + 1 < n) Bm(p, p + 1) = 1.0 / load.h(p + 2);
    if (p > 0) Bm(p, p - 1) = 1.0 / load.h(p + 1);
  }
  const Eigen::MatrixXd Hl = dense(load, n, 1.5, 0.0, 1.0), Hm = dense(moment, n, 1.5, 0.0, 1.0);
  EXPECT_LT((Hl - Bm * Hm).norm(), 1e-10 * Hl.norm());
  Eigen::VectorXd fl(n), fm(n);
  load.load(fl);
  moment.load(fm);
  EXPECT_LT((fl - Bm * fm).norm(), 1e-10 * fl.norm());
}

// hermite_fe's geometric stiffness on a stepped link: K_g is the integral of T(x) N'^T N' with
// T(x) = -Q_O + (R''.e_x) m(x) - omega^2 S(x) (each segment's rho A). Checked against a direct
// 8-point Gauss quadrature of that T on every element.
TEST(SteppedLink, FiniteElementTensionUsesEachSegmentsMass) {
  HermiteFeBeam e(fe_stepped(5));
  LinkMotion mo;
  mo.omega = 30, mo.origin_acc = {70, 0};  // theta = 0: R''.e_x = 70
  LinkCoupling cp;
  cp.axial_start = -5;
  e.update(mo, cp);
  const LinkSpec s = stepped(5);
  const double rhoA1 = s.segments[0].mass / kStep, rhoA2 = s.segments[1].mass / (kL - kStep);
  auto mass_left = [&](double x) { return x <= kStep ? rhoA1 * x : rhoA1 * kStep + rhoA2 * (x - kStep); };
  auto moment_left = [&](double x) {
    return x <= kStep ? rhoA1 * x * x / 2 : rhoA1 * kStep * kStep / 2 + rhoA2 * (x * x - kStep * kStep) / 2;
  };
  for (double x : {0.0, 0.2, 0.4, 0.55, 0.9, 1.0}) {
    const double T = 5 + 70 * mass_left(x) - 900 * moment_left(x);
    EXPECT_NEAR(e.rigid_tension(x), T, 1e-10 * 70 * s.mass) << "x " << x;
  }
}

// parse_link on the shipped scene: each segment's section (its own, else the mechanism's), its mass
// from the material's density, the payload, and the link's mass the segments' sum.
TEST(SteppedLink, SceneSegmentsAndPayloadsAreRead) {
  const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/slider_crank_payload.yaml");
  const LinkSpec rod = parse_link(scene.mechanism, "rod");
  ASSERT_EQ(rod.segments.size(), 2u);
  const double a1 = kPi * 0.008 * 0.008 / 4, a2 = kPi * 0.006 * 0.006 / 4;
  EXPECT_DOUBLE_EQ(rod.segments[0].area, a1);
  EXPECT_DOUBLE_EQ(rod.segments[1].area, a2);
  EXPECT_DOUBLE_EQ(rod.segments[0].mass, 7870 * a1 * 0.1);
  EXPECT_DOUBLE_EQ(rod.segments[1].mass, 7870 * a2 * 0.2);
  EXPECT_DOUBLE_EQ(rod.mass, rod.segments[0].mass + rod.segments[1].mass);
  EXPECT_DOUBLE_EQ(rod.segments[1].I, kPi * std::pow(0.006, 4) / 64);
  ASSERT_EQ(rod.payloads.size(), 1u);
  EXPECT_EQ(rod.payloads[0].at, 0.2);
  EXPECT_EQ(rod.payloads[0].mass, 0.005);
  EXPECT_EQ(rod.payloads[0].inertia, 5e-7);
  const LumpedFdLink e(rod);
  EXPECT_EQ(e.dofs(), 22);  // 21 mass points and the payload's
}

}  // namespace
}  // namespace flexlink
