// Crank-shaper quick-return: loop closure, finite-difference derivatives, free-body equilibrium of
// crank, block, rocker, link and ram, power balance, the time ratio, the block's point load.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "MechanismTestKit.hpp"
#include "core/Error.hpp"
#include "analyses/Simulation.hpp"
#include "mechanisms/MechanismRegistry.hpp"
#include "mechanisms/QuickReturn.hpp"

namespace flexlink {
namespace {

using testkit::cross;
using testkit::unit;
constexpr double kPi = std::numbers::pi;

std::string mechanism_yaml(const std::string& branch, const std::string& drive) {
  return "type: quick_return\npivot_distance: 0.3\nram_height: 0.5\nbranch: " + branch +
         "\nmaterial: {E: 2.0e11, density: 7850}\nsection: {rectangle: {width: 0.01, height: 0.02}}\n"
         "links:\n  crank: {length: 0.1, mass_points: 5}\n  rocker: {length: 0.5, mass_points: 15}\n"
         "  link: {length: 0.25, mass_points: 7}\nblock: {mass: 0.1}\nram: {mass: 2.0}\ndrive: " + drive + "\n";
}
const char* kAccelerating = "{theta0_deg: 10, omega0: 5, alpha: 8}";

testkit::Built<QuickReturn> make(const std::string& branch = "right", const std::string& drive = kAccelerating) {
  return {read_quick_return(testkit::yaml_node(mechanism_yaml(branch, drive)), "load")};
}

TEST(QuickReturn, LoopClosesOverAFullTurnOnBothBranches) {
  for (const char* branch : {"right", "left"}) {
    const auto built = make(branch);
    const QuickReturn& q = built.get();
    const Eigen::Vector2d O2(0, q.pivot_distance());
    double worst = 0;
    for (int i = 0; i < 3600; ++i) {
      const QuickReturnKinematics k = q.kinematics(2 * kPi * i / 3600.0, 1.1, 0.4, 0.0);
      worst = std::max(worst, std::abs((k.A.p - O2).norm() - q.crank_length()));       // crank
      worst = std::max(worst, (k.s * unit(k.theta[1]) - k.A.p).norm());                 // block in the slot
      worst = std::max(worst, (q.rocker_length() * unit(k.theta[1]) - k.C.p).norm());   // rocker
      worst = std::max(worst, (k.C.p + q.ram_dyad().rod_length() * unit(k.theta[2]) - k.D.p).norm());  // link
      worst = std::max(worst, std::abs(k.D.p.y() - q.ram_dyad().offset()));             // ram on its guide
      EXPECT_GT(k.s, 0.0);
      EXPECT_LT(k.s, q.rocker_length());
    }
    EXPECT_LE(worst, 1e-12) << branch;
  }
}

TEST(QuickReturn, VelocitiesAndAccelerationsEqualFiniteDifferences) {
  for (const char* branch : {"right", "left"}) {
    const auto built = make(branch);
    const QuickReturn& q = built.get();
    const double h = 1e-5;
    double worst = 0;
    auto at = [&](double t) {
      const DriveValue d = q.drive().at(t);
      return q.kinematics(d.theta, d.omega, d.alpha, t);
    };
    for (int i = 0; i <= 40; ++i) {
      const double t = 0.1 * i;  // 4 s: about 6 turns, speeding up
      const QuickReturnKinematics k = at(t), kp = at(t + h), km = at(t - h);
      const double ws = std::abs(k.omega[0]) + 1, as = k.omega[0] * k.omega[0] + std::abs(k.alpha[0]) + 1;
      auto rel = [&](double fd, double exact, double scale) { return std::abs(fd - exact) / scale; };
      for (int j = 1; j < 3; ++j) {
        worst = std::max(worst, rel(std::remainder(kp.theta[j] - km.theta[j], 2 * kPi) / (2 * h), k.omega[j], ws));
        worst = std::max(worst, rel((kp.omega[j] - km.omega[j]) / (2 * h), k.alpha[j], as));
      }
      worst = std::max(worst, rel((kp.s - km.s) / (2 * h), k.s_rate, ws * q.crank_length()));
      for (int c = 0; c < 2; ++c) {
        worst = std::max(worst, rel((kp.C.p[c] - km.C.p[c]) / (2 * h), k.C.v[c], ws));
        worst = std::max(worst, rel((kp.C.v[c] - km.C.v[c]) / (2 * h), k.C.a[c], as));
        worst = std::max(worst, rel((kp.D.p[c] - km.D.p[c]) / (2 * h), k.D.v[c], ws));
        worst = std::max(worst, rel((kp.D.v[c] - km.D.v[c]) / (2 * h), k.D.a[c], as));
      }
    }
    EXPECT_LE(worst, 1e-7) << branch;
  }
}

TEST(QuickReturn, EveryFreeBodyIsInEquilibrium) {
  for (const char* branch : {"right", "left"}) {
    const auto built = make(branch);
    const QuickReturn& q = built.get();
    RigidState s;
    double worst = 0, scale = 0;
    for (int i = 0; i <= 100; ++i) {
      const double t = 0.04 * i;
      q.evaluate(t, s);
      const DriveValue d = q.drive().at(t);
      const QuickReturnKinematics k = q.kinematics(d.theta, d.omega, d.alpha, t);
      InertiaResultant D[3];
      for (int j = 0; j < 3; ++j) D[j] = inertia_resultant(q.link(j), s.motion[j]);
      const auto& f = s.hinge_force;  // O2, A, block, O1, C, D, guide
      for (const auto& x : f) scale = std::max(scale, x.norm());
      const double r = q.crank_length(), L = q.rocker_length(), l = q.ram_dyad().rod_length();
      const Eigen::Vector2d e2 = unit(k.theta[1]);
      // crank about O2
      worst = std::max(worst, (f[0] - f[1] + D[0].force).norm());
      worst = std::max(worst, std::abs(s.drive_torque + cross(r * unit(k.theta[0]), -f[1]) + D[0].moment_about_start) / r);
      // block: crank pin force, slot force (normal to the slot), d'Alembert force
      worst = std::max(worst, std::abs(f[2].dot(e2)));
      worst = std::max(worst, (f[1] + f[2] - q.block_mass() * k.A.a).norm());
      // rocker about O1: ground, block at s, link at C
      worst = std::max(worst, (f[3] - f[2] - f[4] + D[1].force).norm());
      worst = std::max(worst, std::abs(cross(k.s * e2, -f[2]) + cross(L * e2, -f[4]) + D[1].moment_about_start) / L);
      // link about C
      worst = std::max(worst, (f[4] - f[5] + D[2].force).norm());
      worst = std::max(worst, std::abs(cross(l * unit(k.theta[2]), -f[5]) + D[2].moment_about_start) / l);
      // ram: guide force along y only
      EXPECT_EQ(f[6].x(), 0.0);
      worst = std::max(worst, (f[5] + f[6] - q.ram_mass() * k.D.a).norm());
      // the rocker's elastic load: the block's force on it, chord-y component, at station s
      EXPECT_DOUBLE_EQ(s.coupling[1].point_station, k.s);
      EXPECT_NEAR(s.coupling[1].point_force, -f[2].dot(Eigen::Vector2d(-e2.y(), e2.x())), 1e-12 * scale);
    }
    EXPECT_GT(scale, 1.0);
    EXPECT_LE(worst, 1e-12 * scale) << branch << ", force scale " << scale << " N";
  }
}

TEST(QuickReturn, DrivePowerEqualsRateOfKineticEnergy) {
  const auto built = make("right");
  const QuickReturn& q = built.get();
  auto energy = [&](double t) {
    const DriveValue d = q.drive().at(t);
    const QuickReturnKinematics k = q.kinematics(d.theta, d.omega, d.alpha, t);
    return testkit::kinetic_energy(built.element(0), k.theta[0], k.omega[0], Eigen::Vector2d::Zero()) +
           testkit::kinetic_energy(built.element(1), k.theta[1], k.omega[1], Eigen::Vector2d::Zero()) +
           testkit::kinetic_energy(built.element(2), k.theta[2], k.omega[2], k.C.v) +
           0.5 * q.block_mass() * k.A.v.squaredNorm() + 0.5 * q.ram_mass() * k.D.v.squaredNorm();
  };
  RigidState s;
  double worst = 0, scale = 0;
  const double h = 1e-6;
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 + 0.04 * i;
    q.evaluate(t, s);
    const double power = s.drive_torque * s.drive_speed;
    worst = std::max(worst, std::abs(power - (energy(t + h) - energy(t - h)) / (2 * h)));
    scale = std::max(scale, std::abs(power));
  }
  EXPECT_GT(scale, 1.0);
  EXPECT_LE(worst, 1e-7 * scale) << "max |T w| = " << scale << " W";
}

TEST(QuickReturn, ForwardAndReturnStrokesTakeTheQuickReturnTimeRatio) {
  // At constant crank speed the ram reverses where the rocker does (phi' = 0); time the strokes
  // between the two reversals of one turn, located by bisection.
  const auto built = make("right", "{law: constant_speed, omega: 1.0}");
  const QuickReturn& q = built.get();
  auto rocker_rate = [&](double th) { return q.kinematics(th, 1.0, 0.0, 0.0).omega[1]; };
  std::vector<double> reversals;
  const int n = 720;
  for (int i = 0; i < n; ++i) {
    double a = 2 * kPi * i / n, b = 2 * kPi * (i + 1) / n;
    if ((rocker_rate(a) > 0) == (rocker_rate(b) > 0)) continue;
    for (int it = 0; it < 100; ++it) {
      const double m = 0.5 * (a + b);
      ((rocker_rate(a) > 0) == (rocker_rate(m) > 0) ? a : b) = m;
    }
    reversals.push_back(0.5 * (a + b));
  }
  ASSERT_EQ(reversals.size(), 2u);
  const double one = reversals[1] - reversals[0], other = 2 * kPi - one;
  EXPECT_NEAR(std::max(one, other) / std::min(one, other), q.time_ratio(), 1e-12);
  EXPECT_NEAR(q.time_ratio(), (kPi + 2 * std::asin(1.0 / 3)) / (kPi - 2 * std::asin(1.0 / 3)), 1e-15);
}

TEST(QuickReturn, RegisteredAndRefusesImpossibleProportions) {
  EXPECT_EQ(mechanisms().make(testkit::yaml_node(mechanism_yaml("right", kAccelerating)), "load")->mechanism->type(),
            "quick_return");
  std::string text = mechanism_yaml("right", kAccelerating);
  text.replace(text.find("pivot_distance: 0.3"), 19, "pivot_distance: 0.05");
  EXPECT_THROW(read_quick_return(testkit::yaml_node(text), "load"), InputError);  // crank longer than d
  text = mechanism_yaml("right", kAccelerating);
  text.replace(text.find("rocker: {length: 0.5"), 20, "rocker: {length: 0.35");
  EXPECT_THROW(read_quick_return(testkit::yaml_node(text), "load"), InputError);  // block runs off the rocker
}

TEST(QuickReturn, LoadFormAndMomentFormGiveTheSameTrajectory) {
  // The rocker carries the block's moving point load: both forms must agree to round-off.
  std::string indented;
  const std::string m = mechanism_yaml("right", "{law: spin_up, speed: 15, ramp_time: 0.2}");
  for (std::size_t i = 0, j; i < m.size(); i = j + 1) {
    j = m.find('\n', i);
    indented += "  " + m.substr(i, j - i) + "\n";
  }
  std::vector<Vector> out[2];
  int f = 0;
  for (const char* form : {"load", "moment"}) {
    const std::string text = "schema: 1\nmechanism:\n" + indented + "model: {form: " + form +
                             "}\ntime: {end: 0.3, steps: 600}\noutput: {fields: [deflection]}\n";
    const Scene scene = load_scene(testkit::write_temp(text, "quick_return").string());
    Model model = build_model(scene);
    simulate(scene, model, [&](const State& s, const RigidState&) { out[f].push_back(s.u); });
    ++f;
  }
  ASSERT_EQ(out[0].size(), 601u);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < out[0].size(); ++i) {
    worst = std::max(worst, (out[0][i] - out[1][i]).cwiseAbs().maxCoeff());
    scale = std::max(scale, out[0][i].cwiseAbs().maxCoeff());
  }
  EXPECT_GT(scale, 1e-5);
  EXPECT_LE(worst, 1e-9 * scale) << "max |v| = " << scale << " m";
}

}  // namespace
}  // namespace flexlink
