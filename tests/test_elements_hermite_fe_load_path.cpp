// The load path of finite-element links whose ends meet a rigid member (docs/model.md, "Load path"):
// the rigid member's hinge force loads the end's free translations, so that a crank clamped to its
// shaft is the cantilever it physically is and its root carries the drive torque.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "TestSupport.hpp"
#include "analyses/Simulation.hpp"
#include "elements/HermiteFeLink.hpp"

namespace flexlink {
namespace {

using T = HermiteFeEnd::Translation;

// The quasi-static solution K(t) q = F(t) of the whole model at its current time (dense).
Eigen::VectorXd static_solution(const ElasticModel& sys) {
  SparseMatrix K = sys.pattern();
  sys.assemble(0.0, 0.0, 1.0, K);
  Vector F;
  sys.load(F);
  return Eigen::MatrixXd(K).ldlt().solve(Eigen::VectorXd(F));
}

double root_moment(const ElasticModel& sys, int link, const Eigen::VectorXd& u) {
  Eigen::VectorXd q;
  sys.local_values(link, u, q);
  StationOutput out;
  sys.element(link).output(q, kMoment, out);
  return out.moment[0];
}

// A slider-crank whose crank (steel rod d = 8 mm, 0.1 m, 4 elements) is flexible and whose rod is
// rigid: the crank's tip meets a rigid link. Constant speed: the crank's own d'Alembert load is
// centripetal only (along its chord), so its bending comes from the rod's force at its tip alone.
std::string slider_crank_rigid_rod(const std::string& crank_root, const std::string& element, bool geometric) {
  const std::string link = element == "hermite_fe" ? "elements: 4" : "mass_points: 9";
  return R"(schema: 1
mechanism:
  type: slider_crank
  material: {E: 2.0e11, density: 7850}
  section: {circle: {diameter: 0.008}}
  links:
    crank: {length: 0.1, )" + link + R"(}
    rod:   {length: 0.3, rigid: true, mass: 0.4}
  slider: {mass: 1.5}
  drive: {law: constant_speed, theta0_deg: 0, omega: 60}
model: {element: )" + element + ", crank_root: " + crank_root + ", geometric_stiffness: " + (geometric ? "true" : "false") + R"(}
time: {end: 0.1, steps: 10}
)";
}

std::string with_fe_crank_root(std::string text, const std::string& crank_root, const std::string& element) {
  if (element == "lumped_fd") {
    const auto at = text.find(", crank_root: " + crank_root);
    text.erase(at, std::string(", crank_root: ").size() + crank_root.size());
  }
  return text;
}

// Hand check: the clamped crank driving a rigid rod is a cantilever under the rod's force F on its
// tip. Its root moment is the drive torque (seed sign M(0) = -T), its tip deflects by
// F_perp L^3 / (3 EI) across its chord and by (F_axial L + rho A omega^2 L^3 / 3) / EA along it.
// With K = K_e the Hermite elements are exact at the nodes for these loads (measured: 1.5e-13).
TEST(HermiteFeLoadPath, ClampedCrankDrivingARigidRodIsACantilever) {
  const Scene scene = load_scene(test::write_scene(slider_crank_rigid_rod("clamped", "hermite_fe", false)));
  Model m = build_model(scene);
  ElasticModel& sys = *m.system;
  const auto& crank = dynamic_cast<const HermiteFeLink&>(sys.element(0));
  ASSERT_EQ(crank.end(1).translation, T::shared);  // free in both directions
  ASSERT_TRUE(crank.end(0).rotation_fixed);
  const double L = 0.1, d = 0.008, E = 2e11, I = std::numbers::pi * std::pow(d, 4) / 64, A = std::numbers::pi * d * d / 4;
  const double rhoA = 7850 * A, omega = 60;
  for (double deg : {20.0, 75.0, 160.0, 250.0, 330.0}) {
    sys.set_drive({0.0, deg * std::numbers::pi / 180, omega, 0.0});
    const Eigen::VectorXd u = static_solution(sys);
    const double Tq = sys.rigid().drive_torque;
    ASSERT_GT(std::abs(Tq), 1.0) << deg;
    EXPECT_NEAR(root_moment(sys, 0, u), -Tq, 1e-9 * std::abs(Tq)) << deg;
    const double th = sys.rigid().motion[0].theta;
    const Eigen::Vector2d ex(std::cos(th), std::sin(th)), ey(-ex.y(), ex.x());
    const Eigen::Vector2d F = -sys.rigid().hinge_force[1];  // on the crank by the rod
    EXPECT_LT((crank.end_force(1) - F).norm(), 1e-12 * F.norm());
    Eigen::VectorXd q;
    sys.local_values(0, u, q);
    Eigen::Vector2d tip;
    ASSERT_TRUE(crank.hinge_displacement(q, 1, tip));
    const double v_hand = F.dot(ey) * L * L * L / (3 * E * I), u_hand = (F.dot(ex) * L + rhoA * omega * omega * L * L * L / 3) / (E * A);
    EXPECT_NEAR(tip.dot(ey), v_hand, 1e-9 * std::abs(v_hand)) << deg;
    EXPECT_NEAR(tip.dot(ex), u_hand, 1e-9 * std::abs(u_hand)) << deg;
    // The root moment is also the rigid torque's: L e_x x F.
    EXPECT_NEAR(-Tq, L * F.dot(ey), 1e-9 * std::abs(Tq)) << deg;
  }
}

// With the centrifugal and axial-force stiffness kept the free tip is a beam-column: the rod's force
// on it has an axial part N = F.e_x (tension positive; 1.5 kg slider at 60 rad/s: up to 740 N, 7 % of
// the cantilever's Euler load pi^2 EI / (4 L^2) = 9.9 kN) besides the transverse F_perp. A cantilever
// under a constant tip tension N = EI k^2 deflects by F_perp (kL - tanh kL) / (EI k^3) (compression:
// (tan kL - kL)), and its root moment is F_perp L - N v(L) (the tip force's moment about the root in
// the deflected position). Here N also has the crank's own centrifugal tension rho A omega^2
// (L^2 - x^2) / 2 (7 N at the root), taken as its mean over the length, rho A omega^2 L^2 / 3; the
// rest (its variation, the centrifugal softening omega^2 / omega_1^2 = 3e-4) is below 0.1 %.
// Measured: tip deflection 3.8e-4 to 4.1e-4, root moment 3e-5 to 4.9e-4 relative. Without K_g the
// root moment would be F_perp L, 0.4 % to 6 % off: the tolerance 0.3 % sees K_g and its sign.
TEST(HermiteFeLoadPath, FreeTipIsABeamColumnWithTheGeometricStiffness) {
  const Scene scene = load_scene(test::write_scene(slider_crank_rigid_rod("clamped", "hermite_fe", true)));
  Model m = build_model(scene);
  ElasticModel& sys = *m.system;
  const double L = 0.1, d = 0.008, E = 2e11, I = std::numbers::pi * std::pow(d, 4) / 64, A = std::numbers::pi * d * d / 4;
  const double EI = E * I, rhoA = 7850 * A, omega = 60;
  for (double deg : {20.0, 75.0, 160.0, 250.0, 330.0}) {
    sys.set_drive({0.0, deg * std::numbers::pi / 180, omega, 0.0});
    const Eigen::VectorXd u = static_solution(sys);
    const double th = sys.rigid().motion[0].theta;
    const Eigen::Vector2d ex(std::cos(th), std::sin(th)), ey(-ex.y(), ex.x());
    const Eigen::Vector2d F = -sys.rigid().hinge_force[1];  // on the crank by the rod
    const double P = F.dot(ey), N = F.dot(ex) + rhoA * omega * omega * L * L / 3;
    const double k = std::sqrt(std::abs(N) / EI), kL = k * L;
    const double v_hand = N > 0 ? P * (kL - std::tanh(kL)) / (EI * k * k * k) : P * (std::tan(kL) - kL) / (EI * k * k * k);
    const double m_hand = P * L - N * v_hand;
    Eigen::VectorXd q;
    sys.local_values(0, u, q);
    Eigen::Vector2d tip;
    ASSERT_TRUE(sys.element(0).hinge_displacement(q, 1, tip));
    EXPECT_NEAR(tip.dot(ey), v_hand, 3e-3 * std::abs(v_hand)) << deg << " N = " << N;
    EXPECT_NEAR(root_moment(sys, 0, u), m_hand, 3e-3 * std::abs(m_hand)) << deg << " N = " << N;
  }
}

// Consistency: the clamped cantilever, the pinned crank (drive torque on its root rotation, tip
// held across its chord and free along it) and lumped_fd (pinned in its chord frame) carry the same
// bending moment M(x) = -T (1 - x/L) at constant speed, where the crank has no transverse load of
// its own.
TEST(HermiteFeLoadPath, ClampedPinnedAndLumpedCranksCarryTheSameMoment) {
  for (const std::string& root : {std::string("clamped"), std::string("pinned")})
    for (const std::string& element : {std::string("hermite_fe"), std::string("lumped_fd")}) {
      if (element == "lumped_fd" && root == "pinned") continue;
      const std::string text = with_fe_crank_root(slider_crank_rigid_rod(root, element, false), root, element);
      const Scene scene = load_scene(test::write_scene(text, root + element));
      Model m = build_model(scene);
      ElasticModel& sys = *m.system;
      if (element == "hermite_fe" && root == "pinned") {
        const auto& crank = dynamic_cast<const HermiteFeLink&>(sys.element(0));
        EXPECT_EQ(crank.end(1).translation, T::slide);  // held across its chord, along it free
        EXPECT_EQ(crank.end(1).guide_link, &crank);
      }
      for (double deg : {40.0, 200.0}) {
        sys.set_drive({0.0, deg * std::numbers::pi / 180, 60.0, 0.0});
        const Eigen::VectorXd u = static_solution(sys);
        Eigen::VectorXd q;
        sys.local_values(0, u, q);
        StationOutput out;
        sys.element(0).output(q, kMoment, out);
        const double Tq = sys.rigid().drive_torque;
        const Eigen::VectorXd& x = sys.element(0).stations();
        for (Eigen::Index i = 0; i < x.size(); ++i)
          EXPECT_NEAR(out.moment[i], -Tq * (1 - x[i] / 0.1), 1e-8 * std::abs(Tq)) << root << " " << element << " " << deg << " " << i;
      }
    }
}

// The Stephenson six-bar of input/stephenson_sixbar.yaml with finite-element links (crank 4, the
// rods 6 elements). `plate_mass` is the coupler plate's.
std::string stephenson_fe(double plate_mass, int steps, const std::string& crank_root = "clamped") {
  return R"(schema: 1
mechanism:
  type: linkage
  material: {E: 2.0e11, density: 7850}
  section: {circle: {diameter: 0.008}}
  points:
    O1: [0.0, 0.0]
    O2: [0.3, 0.0]
    O3: [0.05, 0.45]
    A:  [0.1, 0.0]
    B:  [0.35, 0.244948974278]
    E:  [0.050210266082, 0.193703336049]
    F:  [0.231456141248, 0.365894894307]
  links:
    crank:   {points: [O1, A], length: 0.1, elements: 4}
    coupler: {points: [A, B, E], mass: )" + std::to_string(plate_mass) + R"(, inertia: 3.0e-4}
    rocker:  {points: [O2, B], length: 0.25, elements: 6}
    link:    {points: [E, F], length: 0.25, elements: 6}
    output:  {points: [O3, F], length: 0.2, elements: 4}
  joints:
    O1: {type: revolute, links: [ground, crank]}
    A:  {type: revolute, links: [crank, coupler]}
    B:  {type: revolute, links: [coupler, rocker]}
    O2: {type: revolute, links: [ground, rocker]}
    E:  {type: revolute, links: [coupler, link]}
    F:  {type: revolute, links: [link, output]}
    O3: {type: revolute, links: [ground, output]}
  driven_joint: O1
  drive: {law: spin_up, theta0_deg: 0, speed: 20, ramp_time: 0.5}
model: {element: hermite_fe, crank_root: )" + crank_root + R"(}
time: {end: 1.0, steps: )" + std::to_string(steps) + R"(}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
)";
}

struct RootPeak {
  double stress = 0, torque = 0, t = 0;  // |root stress| at its peak, |T| and t there
};

RootPeak crank_root_peak(const std::string& text, const std::string& suffix) {
  const Scene scene = load_scene(test::write_scene(text, suffix));
  Model m = build_model(scene);
  const ElasticModel& sys = *m.system;
  const double c_over_I = sys.element(0).stress_per_moment();
  RootPeak peak;
  simulate(scene, m, [&](const State& s, const RigidState& r) {
    const double sigma = std::abs(root_moment(sys, 0, s.u)) * c_over_I;
    if (sigma > peak.stress) peak = {sigma, std::abs(r.drive_torque), s.t};
  });
  return peak;
}

// Which translations stay held, by the rule (rank of the rigid-body modes): the clamped crank's
// tip A meets the plate and is free; the rocker O2 -> B is held at B across its chord only; the
// link E -> F, whose far end F is shared with the output rocker on O3, is held in both directions
// at E (the pair has two rigid-body modes besides O3's). K_e is positive definite.
TEST(HermiteFeLoadPath, SixBarEndsMeetingThePlateAndTheMatrixStaysDefinite) {
  for (const std::string& root : {std::string("clamped"), std::string("pinned")}) {
    const Scene scene = load_scene(test::write_scene(stephenson_fe(0.2, 10, root), root));
    Model m = build_model(scene);
    const ElasticModel& sys = *m.system;
    auto end = [&](int k, int w) { return dynamic_cast<const HermiteFeLink&>(sys.element(k)).end(w); };
    EXPECT_EQ(end(0, 1).translation, root == "clamped" ? T::shared : T::slide) << root;
    EXPECT_EQ(end(1, 1).translation, T::slide);  // rocker at B: along its own chord
    EXPECT_EQ(end(1, 1).guide_link, &sys.element(1));
    EXPECT_EQ(end(2, 0).translation, T::fixed);  // link at E
    EXPECT_EQ(end(2, 1).translation, T::shared);  // F, shared with the output
    m.system->set_time(0.3);
    SparseMatrix K = sys.pattern();
    sys.assemble(0.0, 0.0, 1.0, K);
    const Eigen::MatrixXd Kd(K);
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(Kd).info(), Eigen::Success) << root;
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Kd).eigenvalues();
    EXPECT_GT(ev.minCoeff(), 1e-8 * ev.maxCoeff()) << root;
  }
}

// The defect this fixes: the clamped crank's root stress is the drive torque's, |T| c / I, at the
// peak (within 5 %), and follows the plate's mass as the drive torque does. Measured at 2000 steps:
// -0.17 % (plate 0.2 kg) and -1.0 % (2.0 kg); root stress x 4.968 for drive torque x 5.010. Holding
// the crank's tip, as before, gave 0.036 MPa whatever the plate.
TEST(HermiteFeLoadPath, SixBarCrankRootStressIsTheDriveTorques) {
  const RootPeak light = crank_root_peak(stephenson_fe(0.2, 2000), "light");
  const RootPeak heavy = crank_root_peak(stephenson_fe(2.0, 2000), "heavy");
  const double d = 0.008, c_over_I = (d / 2) / (std::numbers::pi * std::pow(d, 4) / 64);
  for (const RootPeak& p : {light, heavy}) {
    const double hand = p.torque * c_over_I;
    EXPECT_NEAR(p.stress, hand, 0.05 * hand) << "t = " << p.t;
  }
  // Ten times the plate: the drive torque grows, and with it the root stress.
  EXPECT_GT(heavy.stress, 2.0 * light.stress);
  EXPECT_NEAR(heavy.stress / light.stress, heavy.torque / light.torque, 0.05 * heavy.torque / light.torque);
}

}  // namespace
}  // namespace flexlink

namespace flexlink {
namespace {

// The Watt six-bar of input/watt_sixbar.yaml with finite-element links, at constant speed, K = K_e.
std::string watt_fe() {
  return R"(schema: 1
mechanism:
  type: linkage
  material: {E: 2.0e11, density: 7850}
  section: {circle: {diameter: 0.008}}
  points:
    O1: [0.0, 0.0]
    O2: [0.3, 0.0]
    O3: [0.55, 0.25]
    A:  [0.1, 0.0]
    B:  [0.35, 0.244948974278]
    C:  [0.497822200612, 0.029434281801]
    D:  [0.775703396907, 0.142491969488]
  links:
    crank:    {points: [O1, A], length: 0.1, elements: 4}
    coupler1: {points: [A, B], length: 0.35, elements: 8}
    rocker:   {points: [O2, B, C], mass: 0.15, inertia: 2.0e-4}
    coupler2: {points: [C, D], length: 0.3, elements: 8}
    output:   {points: [O3, D], length: 0.25, elements: 6}
  joints:
    O1: {type: revolute, links: [ground, crank]}
    A:  {type: revolute, links: [crank, coupler1]}
    B:  {type: revolute, links: [coupler1, rocker]}
    O2: {type: revolute, links: [ground, rocker]}
    C:  {type: revolute, links: [rocker, coupler2]}
    D:  {type: revolute, links: [coupler2, output]}
    O3: {type: revolute, links: [ground, output]}
  driven_joint: O1
  drive: {law: constant_speed, theta0_deg: 0, omega: 20}
model: {element: hermite_fe, geometric_stiffness: false}
time: {end: 0.1, steps: 10}
)";
}

// The Watt six-bar's clamped crank shares A with the flexible coupler, whose far end B meets the
// rigid rocker plate: the clamp and A leave one rigid-body mode (the coupler's rotation about A), so
// B is held across the coupler's chord only and the pair is statically determinate. At constant
// speed (the crank has no transverse load of its own) and with K = K_e, the quasi-static root moment
// is then exactly -T: the coupler hands the crank the rigid hinge force at A. The second loop
// (plate -> coupler2 -> output on O3) keeps C held in both directions.
TEST(HermiteFeLoadPath, WattCrankAndCouplerToThePlateAreDeterminate) {
  const Scene scene = load_scene(test::write_scene(watt_fe()));
  Model m = build_model(scene);
  ElasticModel& sys = *m.system;
  auto end = [&](int k, int w) { return dynamic_cast<const HermiteFeLink&>(sys.element(k)).end(w); };
  EXPECT_EQ(end(0, 1).translation, T::shared);  // A, shared with coupler1
  EXPECT_EQ(end(1, 1).translation, T::slide);   // B on the plate: along coupler1's chord
  EXPECT_EQ(end(1, 1).guide_link, &sys.element(1));
  EXPECT_EQ(end(2, 0).translation, T::fixed);   // C on the plate
  for (double deg : {0.0, 50.0, 130.0, 220.0, 300.0}) {
    sys.set_drive({0.0, deg * std::numbers::pi / 180, 20.0, 0.0});
    const Eigen::VectorXd u = static_solution(sys);
    const double Tq = sys.rigid().drive_torque;
    EXPECT_NEAR(root_moment(sys, 0, u), -Tq, 1e-8 * std::abs(Tq)) << deg;
  }
}

}  // namespace
}  // namespace flexlink
