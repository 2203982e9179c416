// type: linkage with a sparse constraint Jacobian (mechanisms/ConstraintFactor, KLU on a pattern
// analysed once): generated fans of 1 to 20 four-bar loops give the dense LU's positions,
// velocities, accelerations, reactions and toggle measure to 1e-12; and a driven joint that lists
// ground second (theta = -phi_crank) runs the seed four-bar driven the other way round exactly as
// the original.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "TestSupport.hpp"
#include "analyses/Simulation.hpp"
#include "mechanisms/Linkage.hpp"
#include "model/ElasticModel.hpp"

namespace flexlink {
namespace {

// L four-bar loops on one crank O -> A (bench/bench_linkage.cpp's generator): loop k has a coupler
// A -> B_k and a rocker P_k -> B_k, P_k the seed's O2 turned by 2 pi k / L about O.
std::string fan_scene(int loops) {
  const double pi = std::numbers::pi, th0 = 30 * pi / 180, r = 0.3, l2 = 0.8, l3 = 0.6, g = 0.7;
  std::string points = "    O: [0, 0]\n", links = "    crank: {points: [O, A], length: 0.3, mass_points: 5}\n";
  std::string joints = "    O: {type: revolute, links: [ground, crank]}\n";
  const double ax = r * std::cos(th0), ay = r * std::sin(th0);
  points += fmt::format("    A: [{}, {}]\n", ax, ay);
  for (int k = 0; k < loops; ++k) {
    const double beta = 2 * pi * k / loops;
    const double px = g * std::cos(beta), py = g * std::sin(beta);
    const double dx = px - ax, dy = py - ay, d = std::hypot(dx, dy);
    const double phi = std::acos((l2 * l2 + d * d - l3 * l3) / (2 * l2 * d));
    const double th2 = std::atan2(dy, dx) + phi;
    points += fmt::format("    P{0}: [{1}, {2}]\n    B{0}: [{3}, {4}]\n", k, px, py, ax + l2 * std::cos(th2),
                          ay + l2 * std::sin(th2));
    links += fmt::format("    coupler{0}: {{points: [A, B{0}], length: 0.8, mass_points: 5}}\n"
                         "    rocker{0}: {{points: [P{0}, B{0}], length: 0.6, mass_points: 5}}\n", k);
    joints += fmt::format("    A{0}: {{type: revolute, links: [crank, coupler{0}], at: A}}\n"
                          "    B{0}: {{type: revolute, links: [coupler{0}, rocker{0}]}}\n"
                          "    P{0}: {{type: revolute, links: [ground, rocker{0}]}}\n", k);
  }
  return "schema: 1\nmechanism:\n  type: linkage\n  material: {E: 200.0e9, density: 7800}\n"
         "  section: {I: 2.0e-10, area: 5.0e-5, fibre_distance: 0.004}\n  points:\n" + points + "  links:\n" + links +
         "  joints:\n" + joints + "  driven_joint: O\n  drive: {theta0_deg: 30, omega0: 0.1, alpha: 0.85}\n"
         "time: {end: 3.0, steps: 3000}\noutput: {fields: [deflection], every: 3000}\n";
}

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

TEST(LinkageSparse, FansOfLoopsEqualTheDenseJacobian) {
  for (int loops : {1, 2, 5, 20}) {
    const Scene scene = load_scene(test::write_scene(fan_scene(loops), fmt::format("fan{}", loops)));
    Model model = build_model(scene);
    const auto& linkage = dynamic_cast<const Linkage&>(*model.mechanism);
    EXPECT_EQ(linkage.kinematics().sparse_jacobian(), linkage.kinematics().rows() > kDenseJacobianRows) << loops;
    const DriveLaw& drive = model.mechanism->drive();
    const LinkageKinematics dense(linkage.kinematics().spec(), drive.at(0.0), 0.0, JacobianKind::dense);
    const LinkageKinematics sparse(linkage.kinematics().spec(), drive.at(0.0), 0.0, JacobianKind::sparse);
    ASSERT_FALSE(dense.sparse_jacobian());
    ASSERT_TRUE(sparse.sparse_jacobian());
    for (double t : {0.0, 0.3, 1.0, 1.7, 2.4, 3.0, 0.9}) {  // back again: continuation from the cache
      const DriveValue d = drive.at(t);
      const LinkagePose a = dense.pose(d, t), b = sparse.pose(d, t);
      const std::string at = fmt::format("{} loops, t = {}", loops, t);
      EXPECT_LE(max_abs(a.q - b.q), 1e-12 * max_abs(a.q)) << at;
      EXPECT_LE(max_abs(a.qd - b.qd), 1e-12 * max_abs(a.qd)) << at;
      EXPECT_LE(max_abs(a.qdd - b.qdd), 1e-12 * max_abs(a.qdd)) << at;
      const LinkageReactions ra = dense.reactions(a), rb = sparse.reactions(b);
      EXPECT_LE(max_abs(ra.lambda - rb.lambda), 1e-12 * max_abs(ra.lambda)) << at;
      EXPECT_NEAR(ra.drive_torque, rb.drive_torque, 1e-12 * max_abs(ra.lambda)) << at;
      const double ga = dense.toggle_measure(a), gb = sparse.toggle_measure(b);
      EXPECT_NEAR(gb / ga, 1.0, 1e-12) << at << ": toggle measure " << ga << " vs " << gb;
      EXPECT_GT(a.factor->rcond(), 0.0);
      EXPECT_GT(b.factor->rcond(), 0.0);
    }
  }
}

struct Trace {
  std::vector<Eigen::VectorXd> u;
  std::vector<std::vector<Eigen::Vector2d>> hinge;
  std::vector<double> torque;
};

Trace run(const Scene& scene) {
  Model model = build_model(scene);
  Trace tr;
  simulate(scene, model, [&](const State& s, const RigidState& r) {
    tr.u.push_back(s.u);
    tr.hinge.push_back(r.hinge_force);
    tr.torque.push_back(r.drive_torque);
  });
  return tr;
}

// `links: [crank, ground]` on the driven joint: theta = phi_ground - phi_crank = -phi_crank. With
// the drive reversed (theta0 -30 deg, omega0 -0.1, alpha -0.85) the crank moves as in the seed:
// the same deflections and drive torque (on the crank), and the joint O1's force, which is the
// force on its second body by its first, reversed.
TEST(LinkageSparse, DrivenJointWithGroundSecondRunsTheSameMotion) {
  const std::string file = FLEXLINK_SOURCE_DIR "/input/linkage_vesal_fourbar.yaml";
  const Trace a = run(load_scene(file, {"time.steps=60"}));
  const Trace b = run(load_scene(file, {"time.steps=60", "mechanism.joints.O1.links=[crank, ground]",
                                        "mechanism.drive.theta0_deg=-30", "mechanism.drive.omega0=-0.1",
                                        "mechanism.drive.alpha=-0.85"}));
  ASSERT_EQ(a.u.size(), b.u.size());
  double su = 0, sh = 0, st = 0;
  for (std::size_t n = 0; n < a.u.size(); ++n) {
    su = std::max(su, max_abs(a.u[n]));
    st = std::max(st, std::abs(a.torque[n]));
    for (const auto& h : a.hinge[n]) sh = std::max(sh, h.cwiseAbs().maxCoeff());
  }
  ASSERT_GT(su, 0);
  for (std::size_t n = 0; n < a.u.size(); ++n) {
    EXPECT_LE(max_abs(a.u[n] - b.u[n]), 1e-12 * su) << n;
    EXPECT_NEAR(a.torque[n], b.torque[n], 1e-12 * st) << n;
    ASSERT_EQ(a.hinge[n].size(), 4u);
    EXPECT_LE((a.hinge[n][0] + b.hinge[n][0]).cwiseAbs().maxCoeff(), 1e-12 * sh) << "O1, step " << n;
    for (int h = 1; h < 4; ++h) EXPECT_LE((a.hinge[n][h] - b.hinge[n][h]).cwiseAbs().maxCoeff(), 1e-12 * sh) << n;
  }
}

}  // namespace
}  // namespace flexlink
