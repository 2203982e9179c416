// Slider-crank: loop closure, the closed-form slider position, finite-difference derivatives,
// free-body equilibrium, power balance, the rod's first frequency, load form = moment form.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "MechanismTestKit.hpp"
#include "model/ElasticModel.hpp"
#include "core/Error.hpp"
#include "analyses/Simulation.hpp"
#include "mechanisms/MechanismRegistry.hpp"
#include "mechanisms/SliderCrank.hpp"

namespace flexlink {
namespace {

using testkit::cross;
using testkit::unit;
constexpr double kPi = std::numbers::pi;

std::string mechanism_yaml(const std::string& branch, const std::string& drive, int rod_points = 11,
                           const std::string& crank = "{length: 0.15, mass_points: 5}") {
  return "type: slider_crank\noffset: 0.04\nbranch: " + branch +
         "\nmaterial: {E: 2.0e11, density: 7870}\nsection: {circle: {diameter: 0.006}}\n"
         "links:\n  crank: " + crank + "\n  rod: {length: 0.3, mass_points: " + std::to_string(rod_points) +
         "}\nslider: {mass: 0.05}\ndrive: " + drive + "\n";
}
const char* kAccelerating = "{theta0_deg: 20, omega0: 30, alpha: 40}";

testkit::Built<SliderCrank> make(const std::string& branch = "right", const char* drive = kAccelerating) {
  return {read_slider_crank(testkit::yaml_node(mechanism_yaml(branch, drive)), "load")};
}

TEST(SliderCrank, LoopClosesOverAFullTurnOnBothBranches) {
  for (const char* branch : {"right", "left"}) {
    const auto built = make(branch);
    const SliderCrank& sc = built.get();
    const double r = sc.crank_length(), l = sc.rod_length(), e = sc.offset();
    double worst = 0;
    for (int i = 0; i < 3600; ++i) {
      const double th = 2 * kPi * i / 3600.0;
      const SliderCrankKinematics k = sc.kinematics(th, 1.3, 0.7, 0.0);
      worst = std::max(worst, (k.A.p + l * unit(k.theta[1]) - k.B.p).norm());
      worst = std::max(worst, std::abs(k.B.p.y() - e));
      worst = std::max(worst, std::abs(k.A.p.norm() - r));
    }
    EXPECT_LE(worst, 1e-12) << branch;
  }
}

TEST(SliderCrank, SliderPositionIsTheClosedForm) {
  for (const char* branch : {"right", "left"}) {
    const auto built = make(branch);
    const SliderCrank& sc = built.get();
    const double r = sc.crank_length(), l = sc.rod_length(), e = sc.offset();
    const double sign = std::string(branch) == "right" ? 1.0 : -1.0;
    for (int i = 0; i < 360; ++i) {
      const double th = 2 * kPi * i / 360.0;
      const double closed = r * std::cos(th) + sign * std::sqrt(l * l - std::pow(r * std::sin(th) - e, 2));
      EXPECT_NEAR(sc.kinematics(th, 0, 0, 0).B.p.x(), closed, 1e-14) << branch << " " << i;
    }
  }
}

TEST(SliderCrank, VelocitiesAndAccelerationsEqualFiniteDifferences) {
  for (const char* branch : {"right", "left"}) {
    const auto built = make(branch);
    const SliderCrank& sc = built.get();
    const double h = 1e-6;  // truncation h^2 r omega^4 / 6 and round-off eps r omega / h both < 1e-8 relative
    double worst = 0;
    for (int i = 0; i <= 40; ++i) {
      const double t = 0.05 * i;  // 2 s: the crank turns about 15 times, speeding up
      auto at = [&](double tt) {
        const DriveValue d = sc.drive().at(tt);
        return sc.kinematics(d.theta, d.omega, d.alpha, tt);
      };
      const SliderCrankKinematics k = at(t), kp = at(t + h), km = at(t - h);
      const double w_scale = std::abs(k.omega[0]) + 1, a_scale = k.omega[0] * k.omega[0] + std::abs(k.alpha[0]) + 1;
      auto rel = [&](double fd, double exact, double scale) { return std::abs(fd - exact) / scale; };
      worst = std::max(worst, rel(std::remainder(kp.theta[1] - km.theta[1], 2 * kPi) / (2 * h), k.omega[1], w_scale));
      worst = std::max(worst, rel((kp.omega[1] - km.omega[1]) / (2 * h), k.alpha[1], a_scale));
      for (int c = 0; c < 2; ++c) {
        worst = std::max(worst, rel((kp.B.p[c] - km.B.p[c]) / (2 * h), k.B.v[c], w_scale * sc.crank_length()));
        worst = std::max(worst, rel((kp.B.v[c] - km.B.v[c]) / (2 * h), k.B.a[c], a_scale * sc.crank_length()));
        worst = std::max(worst, rel((kp.A.v[c] - km.A.v[c]) / (2 * h), k.A.a[c], a_scale * sc.crank_length()));
      }
    }
    EXPECT_LE(worst, 1e-7) << branch;
  }
}

TEST(SliderCrank, EveryFreeBodyIsInEquilibrium) {
  for (const char* branch : {"right", "left"}) {
    const auto built = make(branch);
    const SliderCrank& sc = built.get();
    RigidState s;
    double worst = 0, scale = 0;
    for (int i = 0; i <= 100; ++i) {
      const double t = 0.02 * i;
      sc.evaluate(t, s);
      const DriveValue d = sc.drive().at(t);
      const SliderCrankKinematics k = sc.kinematics(d.theta, d.omega, d.alpha, t);
      const InertiaResultant D0 = inertia_resultant(sc.link(0), s.motion[0]);
      const InertiaResultant D1 = inertia_resultant(sc.link(1), s.motion[1]);
      const Eigen::Vector2d FO = s.hinge_force[0], FA = s.hinge_force[1], FB = s.hinge_force[2];
      const Eigen::Vector2d N = s.hinge_force[3];
      const double r = sc.crank_length(), l = sc.rod_length();
      scale = std::max({scale, FO.norm(), FA.norm(), FB.norm(), N.norm(), std::abs(s.drive_torque) / r});
      // crank: forces and moments about O
      worst = std::max(worst, (FO - FA + D0.force).norm());
      worst = std::max(worst, std::abs(s.drive_torque + cross(r * unit(s.motion[0].theta), -FA) + D0.moment_about_start) / r);
      // rod: forces and moments about A
      worst = std::max(worst, (FA - FB + D1.force).norm());
      worst = std::max(worst, std::abs(cross(l * unit(s.motion[1].theta), -FB) + D1.moment_about_start) / l);
      // slider: ground force along y only, d'Alembert -m a_B
      EXPECT_EQ(N.x(), 0.0);
      worst = std::max(worst, (FB + N - sc.slider_mass() * k.B.a).norm());
      // the rod's chord frame starts at A with A's acceleration
      worst = std::max(worst, (s.motion[1].origin - k.A.p).norm() + (s.motion[1].origin_acc - k.A.a).norm());
    }
    EXPECT_LE(worst, 1e-12 * scale) << branch << ", force scale " << scale << " N";
  }
}

TEST(SliderCrank, SliderMassEntersTheRodsEndLoadAndAxialForce) {
  // The rod's axial force starts at Q_A = F_A . e2 and grows by the chord-x d'Alembert forces of
  // its masses, D_xj = -m_j (a_A . e2 - x_j omega^2); past the last mass it must balance the
  // slider, whose pull on the rod is -F_B: N_N = F_B . e2.
  const auto built = make("right");
  const SliderCrank& sc = built.get();
  const LinkElement& rod = built.element(1);
  RigidState s;
  double worst = 0, scale = 0;
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.04 * i;
    sc.evaluate(t, s);
    const LinkMotion& m = s.motion[1];
    const Eigen::Vector2d e2 = unit(m.theta);
    EXPECT_EQ(s.coupling[1].axial_start, s.hinge_force[1].dot(e2));
    EXPECT_EQ(s.coupling[0].start_moment, -s.drive_torque);
    double axial = s.coupling[1].axial_start;
    const double mj = rod.mass() / rod.dofs();
    for (int j = 0; j < rod.dofs(); ++j) axial -= mj * (m.origin_acc.dot(e2) - rod.stations()[j] * m.omega * m.omega);
    const Eigen::Vector2d FB = s.hinge_force[2];
    worst = std::max(worst, std::abs(axial - FB.dot(e2)));
    scale = std::max(scale, FB.norm());
  }
  EXPECT_GT(scale, 1.0);  // the slider's inertia is a real load here
  EXPECT_LE(worst, 1e-12 * scale);
}

TEST(SliderCrank, DrivePowerEqualsRateOfKineticEnergy) {
  const auto built = make("right");
  const SliderCrank& sc = built.get();
  auto energy = [&](double t) {
    const DriveValue d = sc.drive().at(t);
    const SliderCrankKinematics k = sc.kinematics(d.theta, d.omega, d.alpha, t);
    return testkit::kinetic_energy(built.element(0), k.theta[0], k.omega[0], Eigen::Vector2d::Zero()) +
           testkit::kinetic_energy(built.element(1), k.theta[1], k.omega[1], k.A.v) +
           0.5 * sc.slider_mass() * k.B.v.squaredNorm();
  };
  RigidState s;
  double worst = 0, scale = 0;
  const double h = 1e-6;
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 + 0.02 * i;
    sc.evaluate(t, s);
    const double power = s.drive_torque * s.drive_speed;
    const double rate = (energy(t + h) - energy(t - h)) / (2 * h);
    worst = std::max(worst, std::abs(power - rate));
    scale = std::max(scale, std::abs(power));
  }
  EXPECT_GT(scale, 1.0);  // watts: the test sees real power
  EXPECT_LE(worst, 1e-7 * scale) << "max |T w| = " << scale << " W";
}

// Lowest frequency of the rod at rest (no rigid motion: no axial force, no centrifugal term).
double rod_first_frequency(int n) {
  MechanismParts parts =
      read_slider_crank(testkit::yaml_node(mechanism_yaml("right", "{theta0_deg: 60}", n, "{length: 0.15, rigid: true}")),
                        "load");
  ElasticModel sys(std::move(parts.mechanism), std::move(parts.elements), 0.0, 0.0);
  sys.set_time(0.0);
  SparseMatrix M = sys.pattern(), K = sys.pattern();
  sys.assemble(1.0, 0.0, 0.0, M);
  sys.assemble(0.0, 0.0, 1.0, K);
  const Eigen::MatrixXd Kd(K), Md(M);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kd, Md);
  return std::sqrt(eig.eigenvalues()[0]);
}

TEST(SliderCrank, RodFirstFrequencyConvergesToPinnedPinnedAsNToTheMinus2) {
  const double L = 0.3, d = 0.006, E = 2.0e11, rho = 7870;
  const double A = kPi * d * d / 4, I = kPi * std::pow(d, 4) / 64;
  const double exact = std::pow(kPi / L, 2) * std::sqrt(E * I / (rho * A));  // 829.23 rad/s
  // A uniform chain of lumped masses at spacing h = L/N has omega_h / omega = [sin(pi h/2L) /
  // (pi h/2L)]^2 ~ 1 - pi^2/(12 N^2): the relative error times N^2 tends to -pi^2/12 from above
  // (the half cells at the hinges only slow the approach).
  const double limit = kPi * kPi / 12;
  double previous = 0, previous_ratio = 0;
  for (int n : {5, 10, 20, 40, 80}) {
    const double error = (rod_first_frequency(n) - exact) / exact;
    EXPECT_LT(error, 0.0) << "N = " << n;  // lumped masses lower the frequency
    EXPECT_LT(-error * n * n, limit) << "N = " << n;
    if (previous != 0) {
      const double ratio = previous / error;  // -> 4
      EXPECT_GT(ratio, previous_ratio) << "N = " << n;
      EXPECT_LT(ratio, 4.0) << "N = " << n;
      previous_ratio = ratio;
    }
    previous = error;
  }
  EXPECT_GT(previous_ratio, 3.9);
  EXPECT_NEAR(-previous * 80 * 80, limit, 0.02 * limit);
}

std::string scene_yaml(const std::string& form) {
  std::string m = mechanism_yaml("right", kAccelerating);
  std::string indented;
  for (std::size_t i = 0, j; i < m.size(); i = j + 1) {
    j = m.find('\n', i);
    indented += "  " + m.substr(i, j - i) + "\n";
  }
  return "schema: 1\nmechanism:\n" + indented + "model: {form: " + form +
         "}\ntime: {end: 0.2, steps: 400}\noutput: {fields: [deflection]}\n";
}

TEST(SliderCrank, LoadFormAndMomentFormGiveTheSameTrajectory) {
  std::vector<Vector> load, moment;
  for (const char* form : {"load", "moment"}) {
    const Scene scene = load_scene(testkit::write_temp(scene_yaml(form), "slider_crank").string());
    Model model = build_model(scene);
    auto& out = std::string(form) == "load" ? load : moment;
    simulate(scene, model, [&](const State& s, const RigidState&) { out.push_back(s.u); });
  }
  ASSERT_EQ(load.size(), 401u);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < load.size(); ++i) {
    worst = std::max(worst, (load[i] - moment[i]).cwiseAbs().maxCoeff());
    scale = std::max(scale, load[i].cwiseAbs().maxCoeff());
  }
  EXPECT_GT(scale, 1e-6);
  EXPECT_LE(worst, 1e-9 * scale) << "max |v| = " << scale << " m";
}

TEST(SliderCrank, RegisteredAndRefusesAnUnreachableGuide) {
  EXPECT_EQ(mechanisms().make(testkit::yaml_node(mechanism_yaml("right", kAccelerating)), "load")->mechanism->type(),
            "slider_crank");
  // Offset 0.5 m: the 0.3 m rod cannot reach the guide from a 0.15 m crank.
  std::string text = mechanism_yaml("right", kAccelerating);
  text.replace(text.find("offset: 0.04"), 12, "offset: 0.5");
  try {
    const SceneNode node = testkit::yaml_node(text);
    const MechanismParts parts = read_slider_crank(node, "load");  // builds; the start check refuses
    check_start(*parts.mechanism, node);
    FAIL() << "accepted an unreachable guide";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot reach the slider guide"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flexlink
