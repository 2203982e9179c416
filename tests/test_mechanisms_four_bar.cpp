// Four-bar rigid kinematics, rigid reactions and drive torque (seed 8-29 corrected, 41-66).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "MechanismTestKit.hpp"
#include "TestSupport.hpp"
#include "core/Error.hpp"
#include "mechanisms/FourBar.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
Eigen::Vector2d unit(double a) { return {std::cos(a), std::sin(a)}; }

testkit::Built<FourBar> seed_four_bar(const std::string& branch = "open", const std::string& form = "load") {
  const Scene s = load_scene(test::seed_scene_path(), {"mechanism.branch=" + branch});
  return {read_four_bar(s.mechanism, form)};
}

TEST(FourBar, SeedBranchAnglesAtThirtyDegrees) {
  const auto fb = seed_four_bar();
  const FourBarKinematics k = fb->kinematics(30 * kPi / 180, 0.1, 0.85, 0);
  EXPECT_NEAR(k.theta[1] * 180 / kPi, 29.350, 5e-4);
  EXPECT_NEAR(k.theta[2] * 180 / kPi, 64.625, 5e-4);
  EXPECT_GT(k.B.y(), 0.0);
}

TEST(FourBar, LoopClosesOverAFullTurnOnBothBranches) {
  for (const char* branch : {"open", "crossed"}) {
    const auto fb = seed_four_bar(branch);
    double worst = 0;
    for (int d = 0; d < 360; ++d) {
      const FourBarKinematics k = fb->kinematics(d * kPi / 180, 1.0, 0.5, 0);
      const Eigen::Vector2d r = 0.3 * unit(k.theta[0]) + 0.8 * unit(k.theta[1]) - 0.6 * unit(k.theta[2]) -
                                Eigen::Vector2d(0.7, 0);
      worst = std::max(worst, r.norm());
      // The branch is kept: B stays on its side of the line A -> O2.
      const double side = cross(Eigen::Vector2d(0.7, 0) - k.A, k.B - k.A);
      EXPECT_EQ(side > 0, std::string(branch) == "open") << branch << " at " << d << " deg";
    }
    EXPECT_LE(worst, 1e-12) << branch;
  }
}

TEST(FourBar, VelocitiesAndAccelerationsEqualFiniteDifferences) {
  for (const char* branch : {"open", "crossed"}) {
    const auto fb = seed_four_bar(branch);
    const double w0 = 1.3, a1 = 0.7, h = 1e-5;
    for (double t0 : {0.0, 0.4, 1.1, 2.3, 3.9}) {
      auto at = [&](double t) {
        return fb->kinematics(0.2 + w0 * t + 0.5 * a1 * t * t, w0 + a1 * t, a1, t);
      };
      const FourBarKinematics k = at(t0), kp = at(t0 + h), km = at(t0 - h);
      for (int i = 1; i < 3; ++i) {
        const double fd_omega = std::remainder(kp.theta[i] - km.theta[i], 2 * kPi) / (2 * h);
        const double fd_alpha = (kp.omega[i] - km.omega[i]) / (2 * h);
        EXPECT_NEAR(k.omega[i], fd_omega, 1e-8 * (1 + std::abs(k.omega[i]))) << branch << " link " << i;
        EXPECT_NEAR(k.alpha[i], fd_alpha, 1e-7 * (1 + std::abs(k.alpha[i]))) << branch << " link " << i;
      }
      const Eigen::Vector2d fd_Aacc = (kp.A - 2 * k.A + km.A) / (h * h);
      EXPECT_NEAR((k.A_acc - fd_Aacc).norm(), 0.0, 1e-4 * (1 + k.A_acc.norm()));
    }
  }
}

TEST(FourBar, GrashofClassesOfKnownLinkages) {
  EXPECT_EQ(grashof_class(0.3, 0.8, 0.6, 0.7), "crank-rocker");  // the seed
  EXPECT_EQ(grashof_class(0.5, 0.6, 0.7, 0.2), "double-crank");
  EXPECT_EQ(grashof_class(0.5, 0.2, 0.6, 0.7), "double-rocker");
  EXPECT_EQ(grashof_class(0.5, 0.6, 0.2, 0.7), "rocker-crank");
  EXPECT_EQ(grashof_class(0.5, 0.9, 0.6, 0.3), "triple-rocker");
  EXPECT_EQ(grashof_class(0.3, 0.5, 0.4, 0.6), "change-point");
}

// Every rigid link's free body, built here from its point masses, is in equilibrium under the
// hinge forces and drive torque the mechanism reports: forces, and moments about the far hinge.
TEST(FourBar, EveryFreeBodyIsInEquilibrium) {
  const auto fb = seed_four_bar();
  RigidState r;
  for (double t : {0.0, 0.37, 1.2, 2.05, 2.9}) {
    fb->evaluate(t, r);
    const Eigen::Vector2d O1(0, 0), O2(0.7, 0), A = r.motion[1].origin;
    const Eigen::Vector2d B = A + 0.8 * unit(r.motion[1].theta);
    const Eigen::Vector2d &FO1 = r.hinge_force[0], &FA = r.hinge_force[1], &FB = r.hinge_force[2],
                          &FO2 = r.hinge_force[3];
    double scale = std::abs(r.drive_torque);
    for (const auto& f : r.hinge_force) scale = std::max(scale, f.norm());
    struct Body {
      int link;
      Eigen::Vector2d force;   // sum of hinge forces on the link
      Eigen::Vector2d far;     // far hinge
      double hinge_moment;     // moment of the hinge forces (and T) about the far hinge
    };
    const Body bodies[3] = {
        {0, FO1 - FA, A, cross(O1 - A, FO1) + r.drive_torque},
        {1, FA - FB, B, cross(A - B, FA)},
        {2, FO2 + FB, B, cross(O2 - B, FO2)},
    };
    for (const Body& b : bodies) {
      const LinkElement& e = fb.element(b.link);
      const LinkMotion& m = r.motion[b.link];
      const Eigen::Vector2d ex = unit(m.theta), ey(-ex.y(), ex.x());
      Eigen::Vector2d force = b.force;
      double moment = b.hinge_moment;
      const double mj = e.mass() / e.dofs();
      for (int j = 0; j < e.dofs(); ++j) {
        const double x = e.stations()[j];
        const Eigen::Vector2d rj = m.origin + x * ex;
        const Eigen::Vector2d aj = m.origin_acc + x * (m.alpha * ey - m.omega * m.omega * ex);
        const Eigen::Vector2d D = -mj * aj;  // d'Alembert force of mass point j
        force += D;
        moment += cross(rj - b.far, D);
      }
      EXPECT_LE(force.norm(), 1e-12 * scale) << "link " << b.link << " t " << t;
      EXPECT_LE(std::abs(moment), 1e-12 * scale * 0.8) << "link " << b.link << " t " << t;
    }
  }
}

// Power balance: T * omega1 = d/dt of the rigid kinetic energy of the lumped masses.
TEST(FourBar, DriveTorqueBalancesTheRateOfKineticEnergy) {
  const auto fb = seed_four_bar();
  auto kinetic_energy = [&](double t) {
    RigidState r;
    fb->evaluate(t, r);
    const FourBarKinematics k = fb->kinematics(r.drive_angle, r.drive_speed, r.drive_acceleration, t);
    const Eigen::Vector2d origin_vel[3] = {
        Eigen::Vector2d::Zero(), 0.3 * r.drive_speed * Eigen::Vector2d(-std::sin(k.theta[0]), std::cos(k.theta[0])),
        Eigen::Vector2d::Zero()};
    double ke = 0;
    for (int i = 0; i < 3; ++i) {
      const LinkElement& e = fb.element(i);
      const Eigen::Vector2d ey(-std::sin(k.theta[i]), std::cos(k.theta[i]));
      for (int j = 0; j < e.dofs(); ++j) {
        const Eigen::Vector2d v = origin_vel[i] + e.stations()[j] * k.omega[i] * ey;
        ke += 0.5 * e.mass() / e.dofs() * v.squaredNorm();
      }
    }
    return ke;
  };
  const double h = 1e-3;  // fourth-order central difference: truncation ~h^4, round-off ~1e-16/h
  for (double t : {0.2, 0.9, 1.6, 2.4, 2.95}) {
    RigidState r;
    fb->evaluate(t, r);
    const double power = r.drive_torque * r.drive_speed;
    const double dke = (-kinetic_energy(t + 2 * h) + 8 * kinetic_energy(t + h) - 8 * kinetic_energy(t - h) +
                        kinetic_energy(t - 2 * h)) / (12 * h);
    EXPECT_NEAR(power, dke, 1e-9 * std::abs(power)) << "t " << t;
  }
}

TEST(FourBar, AssemblyFailureAtStartIsAnInputError) {
  const Scene s = load_scene(test::seed_scene_path(),
                             {"mechanism.links.crank.length=0.9", "mechanism.links.coupler.length=0.2",
                              "mechanism.links.rocker.length=0.2"});
  EXPECT_NO_THROW(read_four_bar(s.mechanism, "load"));  // the adapter builds it; build_model checks the start
  try {
    build_model(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot assemble at crank angle 30 deg"), std::string::npos) << e.what();
  }
}

TEST(FourBar, AssemblyFailureDuringTheMotionNamesAngleAndTime) {
  // Non-Grashof linkage driven past its limit position.
  const Scene s = load_scene(test::seed_scene_path(),
                             {"mechanism.links.crank.length=0.5", "mechanism.links.coupler.length=0.45",
                              "mechanism.links.rocker.length=0.45", "mechanism.ground_length=0.6",
                              "mechanism.drive.theta0_deg=10", "mechanism.drive.omega0=2",
                              "mechanism.drive.alpha=0"});
  Model model = build_model(s);
  try {
    simulate(s, model, [](const State&, const RigidState&) {});
    FAIL() << "no error";
  } catch (const KinematicsError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot assemble at crank angle"), std::string::npos) << what;
    EXPECT_NE(what.find("(t = "), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace flexlink
