// Springs, dampers and process loads: signs, tables, the elastic loads at stations of flexible links
// (static deflection of a pinned-pinned beam), and the analyses of a periodic cycle with loads.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "MechanismTestKit.hpp"
#include "TestSupport.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/SteadyRun.hpp"
#include "core/Error.hpp"
#include "core/Scene.hpp"
#include "elements/HermiteFeBeam.hpp"
#include "elements/LumpedFdLink.hpp"
#include "loads/LoadSet.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;
std::string input(const std::string& name) { return std::string(FLEXLINK_SOURCE_DIR "/input/") + name; }

RigidState at_rest(const Model& m, double theta) {
  RigidState r;
  m.mechanism->evaluate(DriveValue{0.0, theta, 0.0, 0.0}, r);
  return r;
}

TEST(LoadsSprings, ASpringInTensionPullsItsPointsTogether) {
  // The slider at (0.45, 0) at crank angle 0, the spring to (1, 0): 0.55 m long.
  for (const double free_length : {0.1, 1.0}) {
    const Model m = build_model(load_scene(
        input("slider_crank_ellenbroek.yaml"),
        {"mechanism.springs={s: {between: [slider, {ground: [1.0, 0.0]}], stiffness: 1000, free_length: " +
         std::to_string(free_length) + "}}"}));
    const RigidState r = at_rest(m, 0.0);
    const double tension = 1000 * (0.55 - free_length);
    ASSERT_EQ(r.applied.spring_tension.size(), 1u);
    EXPECT_NEAR(r.applied.spring_length[0], 0.55, 1e-12);
    EXPECT_NEAR(r.applied.spring_tension[0], tension, 1e-9);
    // On the slider (body 2): +x towards the anchor when in tension, -x (pushing away) in compression.
    EXPECT_NEAR(r.applied.springs[2].force.x(), tension, 1e-9);
    EXPECT_NEAR(r.applied.springs[2].force.y(), 0.0, 1e-12);
    // At rest the rod holds the slider against it: the force on the slider by the rod is -tension.
    EXPECT_NEAR(r.hinge_force[2].x(), -tension, 1e-9);
    EXPECT_NEAR(r.applied.spring_energy, 0.5 * 1000 * (0.55 - free_length) * (0.55 - free_length), 1e-9);
  }
}

TEST(LoadsSprings, PreloadIsTheTensionAtTheFreeLengthAndTheDefaultFreeLengthIsTheStart) {
  const Model m = build_model(load_scene(
      input("slider_crank_ellenbroek.yaml"),
      {"mechanism.springs={s: {between: [slider, {ground: [1.0, 0.0]}], stiffness: 1000, preload: -20}}"}));
  const RigidState r = at_rest(m, 0.0);  // the scene starts at crank angle 0: l = l0 = 0.55 m
  EXPECT_NEAR(r.applied.spring_tension[0], -20, 1e-9);
  EXPECT_NEAR(r.applied.spring_energy, 0.0, 1e-12);
  const RigidState q = at_rest(m, kPi / 2);  // slider at sqrt(0.3^2 - 0.15^2) from the crank pin's foot
  const double l = 1.0 - std::sqrt(0.3 * 0.3 - 0.15 * 0.15);
  EXPECT_NEAR(q.applied.spring_tension[0], 1000 * (l - 0.55) - 20, 1e-9);
  EXPECT_NEAR(q.applied.spring_energy, 0.5 * 1000 * (l - 0.55) * (l - 0.55) - 20 * (l - 0.55), 1e-9);
}

TEST(LoadsSprings, DamperTensionIsTheDampingTimesTheRateOfLength) {
  const Model m = build_model(load_scene(
      input("slider_crank_ellenbroek.yaml"),
      {"mechanism.springs={d: {between: [slider, {ground: [1.0, 0.0]}], stiffness: 0, damping: 2.5}}"}));
  RigidState r;
  m.mechanism->evaluate(DriveValue{0.0, kPi / 2, 10.0, 0.0}, r);
  // At 90 deg the slider moves at -r omega (1 + ...) along x: the spring to x = 1 lengthens at -v_x.
  const double vx = r.body[2].velocity.x();
  EXPECT_LT(vx, 0);
  EXPECT_NEAR(r.applied.spring_rate[0], -vx, 1e-12);
  EXPECT_NEAR(r.applied.spring_tension[0], 2.5 * -vx, 1e-12);
}

TEST(LoadsSprings, AngleTablesInterpolateAndRepeatEveryTurn) {
  const LoadFunction f = LoadFunction::read(testkit::yaml_node("{angle_deg: [0, 90, 180, 270], values: [0, -400, -900, -100]}"));
  auto deg = [](double d) { return d * kPi / 180; };
  EXPECT_NEAR(f.at(deg(45), 0), -200, 1e-12);
  EXPECT_NEAR(f.at(deg(315), 0), -50, 1e-12);  // between 270 and 360 = the first row again
  EXPECT_NEAR(f.at(deg(-45), 0), -50, 1e-12);
  EXPECT_NEAR(f.at(deg(45 + 720), 0), -200, 1e-9);
  const LoadFunction g = LoadFunction::read(testkit::yaml_node("{angle_deg: [30, 390], values: [5, 5]}"));
  EXPECT_NEAR(g.at(deg(10), 0), 5, 1e-12);
  const LoadFunction h = LoadFunction::read(testkit::yaml_node("{time: [0.1, 0.3], values: [2, 4]}"));
  EXPECT_EQ(h.at(0, 0.0), 2);
  EXPECT_NEAR(h.at(0, 0.2), 3, 1e-12);
  EXPECT_EQ(h.at(0, 1.0), 4);
}

// The rod of the slider-crank at rest at crank angle 0 (horizontal, pinned at A and B) under a
// transverse force P at its mid-span: the static deflection K^-1 F at mid-span against the
// pinned-pinned beam's P L^3 / (48 EI) (downward for P downward; chord frame = global here).
double mid_deflection(const std::vector<std::string>& overrides, int station) {
  std::vector<std::string> o = overrides;
  o.push_back("mechanism.loads={p: {at: {link: rod, at: 0.15}, force: [0, -10]}}");
  const bool fe = overrides.size() > 1;
  const Model m = build_model(load_scene(input(fe ? "slider_crank_ellenbroek_fe.yaml" : "slider_crank_ellenbroek.yaml"), o));
  m.system->set_drive(DriveValue{0.0, 0.0, 0.0, 0.0});
  SparseMatrix K = m.system->pattern();
  m.system->assemble(0.0, 0.0, 1.0, K);
  Vector F;
  m.system->load(F);
  const Eigen::MatrixXd Kd(K);
  const Vector u = Kd.fullPivLu().solve(F);
  Eigen::VectorXd local;
  m.system->local_values(1, u, local);
  StationOutput out;
  m.system->element(1).output(local, kDeflection, out);
  return out.deflection[station];
}

TEST(LoadsSprings, ForceAtAFlexibleLinksMidSpanGivesThePinnedBeamDeflection) {
  const double d = 0.006, EI = 2.0e11 * kPi * std::pow(d, 4) / 64, L = 0.3;
  const double exact = -10 * L * L * L / (48 * EI);
  double previous = 0;
  int previous_n = 0;
  for (const int n : {11, 21, 41, 81}) {
    const double v = mid_deflection({"mechanism.links.rod.mass_points=" + std::to_string(n)}, (n - 1) / 2);
    const double error = std::abs(v / exact - 1);
    std::printf("lumped_fd N = %d: mid-span %.9g m, exact %.9g m, relative error %.3g\n", n, v, exact, error);
    if (previous > 0) {
      const double order = std::log(previous / error) / std::log(static_cast<double>(n) / previous_n);
      std::printf("  observed order %.3f\n", order);
      EXPECT_GT(order, 1.8);  // second order in the spacing L / N
    }
    previous = error, previous_n = n;
  }
  EXPECT_LT(previous, 1e-3);
  for (const int k : {2, 8}) {
    const double v = mid_deflection({"mechanism.links.rod.elements=" + std::to_string(k), "model.element=hermite_fe"}, k / 2);
    std::printf("hermite_fe k = %d: mid-span %.12g m, relative error %.3g\n", k, v, std::abs(v / exact - 1));
    EXPECT_NEAR(v, exact, 1e-9 * std::abs(exact));  // exact at a node
  }
}

TEST(LoadsSprings, AnAxialForceInsideALinkChangesItsTensionBeyondTheStation) {
  // A chord-x force of 100 N at 0.1 m on the rod, at rest: the segments beyond it carry it (lumped_fd
  // axial force output, tension positive), those before it carry the hinge force at A.
  const Model m = build_model(load_scene(input("slider_crank_ellenbroek.yaml"),
                                         {"mechanism.loads={p: {at: {link: rod, at: 0.1}, force: [100, 0]}}"}));
  m.system->set_drive(DriveValue{0.0, 0.0, 0.0, 0.0});
  Eigen::VectorXd local = Eigen::VectorXd::Zero(m.system->element(1).dofs());
  StationOutput out;
  m.system->element(1).output(local, kAxialForce, out);
  const Eigen::VectorXd& x = m.system->element(1).stations();
  // The slider is free along x at rest: the crank holds the rod at A with -100 N along x, so the
  // part [0, 0.1] is stretched (+100 N), the part beyond carries nothing.
  for (Eigen::Index p = 0; p < x.size(); ++p) {
    if (x[p] < 0.09) {
      EXPECT_NEAR(out.axial_force[p], 100, 1e-9) << p;
    }
    if (x[p] > 0.11) {
      EXPECT_NEAR(out.axial_force[p], 0, 1e-9) << p;
    }
  }
}

// hermite_fe: a station force's consistent load does the work W v(a) + f u(a) on any DOF vector,
// and its axial part f lowers the tension by f beyond a, so that q^T K_g q changes by
// -f int_a^L v'(x)^2 dx; both evaluated here independently from the Hermite interpolant, through
// apply() and through values().
TEST(LoadsSprings, FiniteElementStationForceWorkAndTensionStep) {
  HermiteFeProperties p;
  p.length = 0.8, p.E = 2e11, p.area = 1e-4, p.I = 1e-9, p.mass = 0.6, p.elements = 5;
  HermiteFeBeam with(p), without(p);
  const double a = 0.37, W = -30, f = 250;  // a inside element 2 (h = 0.16)
  LinkMotion rest;
  LinkCoupling c0, c1;
  c1.station_forces.push_back({a, f, W, false});
  without.update(rest, c0);
  with.update(rest, c1);
  const int n = with.dofs();
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = std::sin(1.3 * i + 0.4) * (i % 3 == 2 ? 0.5 : 1e-3);
  const double h = p.length / p.elements;
  auto field = [&](double x, bool slope) {  // v(x) or v'(x) of the Hermite interpolant
    const int e = std::min(static_cast<int>(x / h), p.elements - 1);
    const double xi = (x - e * h) / h;
    const double v1 = q[3 * e + 1], f1 = q[3 * e + 2], v2 = q[3 * e + 4], f2 = q[3 * e + 5];
    if (slope)
      return (-6 * xi + 6 * xi * xi) / h * v1 + (1 - 4 * xi + 3 * xi * xi) * f1 + (6 * xi - 6 * xi * xi) / h * v2 +
             (-2 * xi + 3 * xi * xi) * f2;
    return (1 - 3 * xi * xi + 2 * xi * xi * xi) * v1 + h * (xi - 2 * xi * xi + xi * xi * xi) * f1 +
           (3 * xi * xi - 2 * xi * xi * xi) * v2 + h * (xi * xi * xi - xi * xi) * f2;
  };
  // Work of the load.
  Eigen::VectorXd F1(n), F0(n);
  with.load(F1);
  without.load(F0);
  const int e = static_cast<int>(a / h);
  const double xi = (a - e * h) / h, u = (1 - xi) * q[3 * e] + xi * q[3 * e + 3];
  EXPECT_NEAR((F1 - F0).dot(q), W * field(a, false) + f * u, 1e-12 * (std::abs(W) + std::abs(f)) * 1e-3);
  // The tension step in K_g.
  // v'^2 is a quartic on each element: 3-point Gauss-Legendre on [a, x_e+1] and on every element
  // beyond is exact.
  double integral = 0;
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  for (int k = e; k < p.elements; ++k) {
    const double lo = k == e ? a : k * h, hi = (k + 1) * h;
    for (int g = 0; g < 3; ++g) {
      const double x = 0.5 * (lo + hi) + 0.5 * (hi - lo) * gx[g], d = field(x, true);
      integral += 0.5 * (hi - lo) * gw[g] * d * d;
    }
  }
  Eigen::VectorXd y1(n), y0(n);
  with.apply(0, 0, 1, q, y1);
  without.apply(0, 0, 1, q, y0);
  const double change = q.dot(y1 - y0), expected = -f * integral;
  EXPECT_NEAR(change, expected, 1e-9 * std::abs(expected));
  std::vector<double> v1(with.pattern().size()), v0(v1.size());
  with.values(0, 0, 1, v1.data());
  without.values(0, 0, 1, v0.data());
  double from_values = 0;
  for (std::size_t k = 0; k < v1.size(); ++k) {
    const auto [r, col] = with.pattern()[k];
    from_values += q[r] * (v1[k] - v0[k]) * q[col];
  }
  EXPECT_NEAR(from_values, expected, 1e-9 * std::abs(expected));
  std::printf("hermite_fe tension step: q^T dK q = %.12g (apply), %.12g (values), -f int v'^2 = %.12g\n", change,
              from_values, expected);
}

// lumped_fd: with station forces (transverse and axial, between mass points, at a mass point's
// neighbourhood and at both hinges) the production load form is still the seed's moment form
// left-multiplied by the second difference B: H_load = B H_moment, F_load = B F_moment.
TEST(LoadsSprings, LumpedFdStationForcesKeepTheLoadFormTheMomentFormTimesB) {
  LinkSpec spec;
  spec.name = "rod", spec.length = 0.8, spec.mass = 0.314, spec.mass_points = 9, spec.E = 200e9, spec.I = 2e-10;
  LumpedFdLink load(spec);
  LumpedFdMomentLink moment(spec);
  LinkMotion m;
  m.theta = 0.7, m.omega = 3.1, m.alpha = -4.2;
  m.origin_acc = Eigen::Vector2d(1.5, -2.5);
  LinkCoupling c{0.37, -0.021};
  c.station_forces = {{0.23, 40, -12, false}, {0.0, -15, 3, false}, {0.8, 22, 9, false}, {0.5, 5, 7, false}};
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
  auto dense = [&](const LinkElement& e) {
    std::vector<double> v(e.pattern().size());
    e.values(0.0, 0.0, 1.0, v.data());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t k = 0; k < v.size(); ++k) H(e.pattern()[k].first, e.pattern()[k].second) = v[k];
    return H;
  };
  auto force = [&](const LinkElement& e) {
    Eigen::VectorXd f(n);
    e.load(f);
    return f;
  };
  const Eigen::MatrixXd Hl = dense(load), Hm = dense(moment);
  EXPECT_LE((Hl - B * Hm).norm(), 1e-12 * Hl.norm());
  EXPECT_LE((force(load) - B * force(moment)).norm(), 1e-12 * force(load).norm());
  // The forces changed both: without them the load and the stiffness differ.
  LumpedFdLink plain(spec);
  plain.update(m, LinkCoupling{0.37, -0.021});
  EXPECT_GT((force(plain) - force(load)).norm(), 1e-3 * force(load).norm());
  EXPECT_GT((dense(plain) - Hl).norm(), 0.0);
}

TEST(LoadsSprings, SteadyAndModesRunWithAngleLoadsAndRefuseTimeTables) {
  const std::string scene = input("slider_crank_press.yaml");
  CycleOptions o;
  o.steps_per_revolution = 90;
  struct Keep : CycleRecording {
    void start(const Scene& s, const ElasticModel& m) override { rows.emplace(s, m); }
    void record(const RigidState& r, const Vector& u) override {
      rows->compute(r, u);
      loads.push_back(rows->loads());
    }
    void observe(double t, const Vector& u) override { rows->observe(t, u); }
    const std::vector<LinkExtremes>& extremes() const override { return rows->extremes(); }
    std::optional<RecordRows> rows;
    std::vector<std::vector<double>> loads;
  } keep;
  const CycleSummary s = steady_cycle(load_scene(scene), o, keep);
  EXPECT_EQ(s.verdict, "stable");
  ASSERT_FALSE(keep.loads.empty());
  EXPECT_FALSE(keep.loads.front().empty());  // loads.csv's rows: T and its parts, springs, V
  ModesTable table;
  const CycleSummary modes = modes_cycle(load_scene(scene), o, table);
  EXPECT_FALSE(table.omega.empty());
  EXPECT_GT(modes.links.size(), 0u);
  const Scene timed = load_scene(scene, {"mechanism.loads.press.force=[{time: [0, 1], values: [0, -100]}, 0]"});
  try {
    steady_cycle(timed, o, keep);
    FAIL() << "a time table was accepted by the steady state";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not periodic in the crank angle"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flexlink
