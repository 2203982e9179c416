// Process loads, springs and dampers in the rigid reactions: the drive torque against virtual work.
// For a rigid linkage with one degree of freedom driven at theta, the drive torque T balances
// inertia and gravity (T0, the scene without loads) and the applied loads:
//   T = T0 - sum_forces F . dr_P/dtheta - sum_torques tau dphi/dtheta + dV/dtheta + c l' dl/dtheta
// (the power of the drive T omega equals d(KE)/dt minus the power of the applied loads; a spring's
// force is -grad V, a damper's tension c l' does -c l'^2 of work a second). The derivatives are
// fourth-order central differences of the rigid kinematics, independent of the reactions.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include "TestSupport.hpp"
#include "analyses/Simulation.hpp"
#include "core/Scene.hpp"
#include "mechanisms/FourBar.hpp"
#include "mechanisms/QuickReturn.hpp"
#include "mechanisms/SliderCrank.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;
std::string input(const std::string& name) { return std::string(FLEXLINK_SOURCE_DIR "/input/") + name; }

Model model_of(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return build_model(load_scene(input(file), overrides));
}

RigidState state(const Model& m, double theta, double omega, double alpha = 0.0) {
  RigidState r;
  m.mechanism->evaluate(DriveValue{0.0, theta, omega, alpha}, r);
  return r;
}

// d f / d theta at theta: fourth-order central difference (error ~ h^4 f^(5)).
template <class F>
auto derivative(F f, double theta, double h = 1e-3) {
  using Value = std::decay_t<decltype(f(theta))>;  // a plain value, not an expression on temporaries
  const Value d = (-f(theta + 2 * h) + 8.0 * f(theta + h) - 8.0 * f(theta - h) + f(theta - 2 * h)) / (12 * h);
  return d;
}

// The press force's table (angle_deg, values) as the tests give it, evaluated independently.
double press_x(double theta) {
  const std::vector<double> a{0, 90, 180, 270}, v{0, -400, -900, -100};
  double d = std::fmod(theta * 180 / kPi, 360.0);
  if (d < 0) d += 360;
  for (std::size_t k = 0; k + 1 < a.size(); ++k)
    if (d <= a[k + 1]) return v[k] + (d - a[k]) / (a[k + 1] - a[k]) * (v[k + 1] - v[k]);
  return v.back() + (d - a.back()) / (360 - a.back()) * (v.front() - v.back());
}
constexpr double kPressY = 50;
const std::string kPress =
    "mechanism.loads={press: {at: slider, force: [{angle_deg: [0, 90, 180, 270], values: [0, -400, -900, -100]}, 50]}}";
// A spring-damper from the rod's station 0.1 m to a ground point.
constexpr double kK = 800, kL0 = 0.25, kPre = 15, kC = 0.3, kStation = 0.1;
const Eigen::Vector2d kAnchor(0.2, 0.3);
const std::string kSpring =
    "mechanism.springs={ret: {between: [{link: rod, at: 0.1}, {ground: [0.2, 0.3]}], stiffness: 800, free_length: 0.25, "
    "preload: 15, damping: 0.3}}";
double spring_energy(double l) { return 0.5 * kK * (l - kL0) * (l - kL0) + kPre * (l - kL0); }

double relative(double a, double b, double scale) { return std::abs(a - b) / scale; }

// The slider-crank (dedicated or linkage): slider position and the spring's length at theta, from
// the rigid state's chord frames (rod = link 1) and the slider's position `slider(state)`.
void check_slider_crank(const Model& base, const Model& loaded, const std::function<Eigen::Vector2d(const RigidState&)>& slider,
                        double* worst) {
  const double omega = 150;
  for (int i = 0; i < 48; ++i) {
    const double theta = 2 * kPi * (i + 0.37) / 48;
    const RigidState r0 = state(base, theta, omega, 40.0), r = state(loaded, theta, omega, 40.0);
    auto B = [&](double th) { return slider(state(base, th, 0.0)); };
    auto length = [&](double th) {
      const RigidState s = state(base, th, 0.0);
      const LinkMotion& rod = s.motion[1];
      const Eigen::Vector2d p = rod.origin + kStation * Eigen::Vector2d(std::cos(rod.theta), std::sin(rod.theta));
      return (kAnchor - p).norm();
    };
    const Eigen::Vector2d dB = derivative(B, theta);
    const double dl = derivative(length, theta);
    const double dV = derivative([&](double th) { return spring_energy(length(th)); }, theta);
    const Eigen::Vector2d F(press_x(theta), kPressY);
    const double loads = -F.dot(dB), springs = dV + kC * (omega * dl) * dl;
    const double expected = r0.drive_torque + loads + springs;
    const double scale = std::abs(r0.drive_torque) + std::abs(loads) + std::abs(springs);
    worst[0] = std::max(worst[0], relative(r.drive_torque, expected, scale));
    worst[1] = std::max(worst[1], relative(r.applied.torque_inertia, r0.drive_torque, scale));
    worst[2] = std::max(worst[2], relative(r.applied.torque_loads, loads, scale));
    worst[3] = std::max(worst[3], relative(r.applied.torque_springs, springs, scale));
    const double sum = r.applied.torque_inertia + r.applied.torque_loads + r.applied.torque_springs;
    worst[4] = std::max(worst[4], relative(sum, r.drive_torque, scale));
  }
}

TEST(LoadsVirtualWork, SliderCrankForceOnTheSliderAndASpringDamper) {
  const Model base = model_of("slider_crank_ellenbroek.yaml");
  const Model loaded = model_of("slider_crank_ellenbroek.yaml", {kPress, kSpring});
  double worst[5] = {0, 0, 0, 0, 0};
  check_slider_crank(base, loaded, [](const RigidState& s) {
    const LinkMotion& rod = s.motion[1];
    return Eigen::Vector2d(rod.origin + 0.3 * Eigen::Vector2d(std::cos(rod.theta), std::sin(rod.theta)));
  }, worst);
  EXPECT_LT(worst[0], 1e-9) << "drive torque";
  EXPECT_LT(worst[1], 1e-12) << "inertia part";
  EXPECT_LT(worst[2], 1e-9) << "process-load part";
  EXPECT_LT(worst[3], 1e-9) << "spring part";
  EXPECT_LT(worst[4], 1e-13) << "the parts add up";
  std::printf("slider-crank: worst relative error of T %.3g, parts %.3g %.3g %.3g\n", worst[0], worst[1], worst[2], worst[3]);
}

TEST(LoadsVirtualWork, GeneralLinkageSliderCrankForceAndSpringDamper) {
  const std::string press =
      "mechanism.loads={press: {at: slider, force: [{angle_deg: [0, 90, 180, 270], values: [0, -400, -900, -100]}, 50]}}";
  const Model base = model_of("linkage_slider_crank_ellenbroek.yaml");
  const Model loaded = model_of("linkage_slider_crank_ellenbroek.yaml", {press, kSpring});
  double worst[5] = {0, 0, 0, 0, 0};
  check_slider_crank(base, loaded, [](const RigidState& s) { return s.body[2].origin; }, worst);  // body 2: the block
  EXPECT_LT(worst[0], 1e-9) << "drive torque";
  EXPECT_LT(worst[1], 1e-12) << "inertia part";
  EXPECT_LT(worst[2], 1e-9) << "process-load part";
  EXPECT_LT(worst[3], 1e-9) << "spring part";
  EXPECT_LT(worst[4], 1e-12) << "the parts add up";
  std::printf("linkage slider-crank: worst relative error of T %.3g\n", worst[0]);
  // The same loads on the dedicated slider-crank give the same drive torque.
  const Model dedicated = model_of("slider_crank_ellenbroek.yaml", {kPress, kSpring});
  for (int i = 0; i < 12; ++i) {
    const double theta = 2 * kPi * (i + 0.21) / 12;
    const double a = state(loaded, theta, 150.0).drive_torque, b = state(dedicated, theta, 150.0).drive_torque;
    EXPECT_NEAR(a, b, 1e-9 * std::abs(b) + 1e-9);
  }
}

TEST(LoadsVirtualWork, FourBarTorqueOnTheRockerAndAForceOnTheCoupler) {
  // A torque tau on the rocker: T changes by -tau dtheta3/dtheta1. A force given in the coupler's
  // frame at 0.3 m: by -F . dP/dtheta1.
  const Model base = model_of("vesal_fourbar.yaml");
  const Model loaded = model_of(
      "vesal_fourbar.yaml", {"mechanism.loads={brake: {link: rocker, torque: 3.5}, push: {at: {link: coupler, at: 0.3}, "
                             "force: [20, -45], frame: link}}"});
  const auto& fb = static_cast<const FourBar&>(*base.mechanism);
  double worst = 0;
  for (int i = 0; i < 36; ++i) {
    const double theta = 2 * kPi * (i + 0.5) / 36;
    const RigidState r0 = state(base, theta, 2.0, 0.7), r = state(loaded, theta, 2.0, 0.7);
    const double d3 = derivative([&](double th) { return fb.kinematics(th, 0, 0, 0).theta[2]; }, theta);
    auto P = [&](double th) {
      const FourBarKinematics k = fb.kinematics(th, 0, 0, 0);
      return Eigen::Vector2d(k.A + 0.3 * Eigen::Vector2d(std::cos(k.theta[1]), std::sin(k.theta[1])));
    };
    const Eigen::Vector2d dP = derivative(P, theta);
    const double th2 = fb.kinematics(theta, 0, 0, 0).theta[1];
    const Eigen::Vector2d F = Eigen::Vector2d(20 * std::cos(th2) + 45 * std::sin(th2), 20 * std::sin(th2) - 45 * std::cos(th2));
    const double change = -3.5 * d3 - F.dot(dP);
    const double scale = std::abs(r0.drive_torque) + std::abs(change);
    worst = std::max(worst, relative(r.drive_torque, r0.drive_torque + change, scale));
    EXPECT_NEAR(r.applied.torque_loads, change, 1e-9 * scale);
  }
  EXPECT_LT(worst, 1e-9);
  std::printf("four-bar: worst relative error of T %.3g\n", worst);
}

TEST(LoadsVirtualWork, QuickReturnForceOnTheRamAndOnTheBlock) {
  const Model base = model_of("quick_return_shaper.yaml");
  const Model loaded = model_of("quick_return_shaper.yaml",
                                {"mechanism.loads={cut: {at: ram, force: [-250, 30]}, pin: {at: block, force: [12, 7]}}"});
  const auto& qr = static_cast<const QuickReturn&>(*base.mechanism);
  double worst = 0;
  for (int i = 0; i < 36; ++i) {
    const double theta = 2 * kPi * (i + 0.5) / 36;
    const RigidState r0 = state(base, theta, 20.0, 3.0), r = state(loaded, theta, 20.0, 3.0);
    const Eigen::Vector2d dD = derivative([&](double th) { return qr.kinematics(th, 0, 0, 0).D.p; }, theta);
    const Eigen::Vector2d dA = derivative([&](double th) { return qr.kinematics(th, 0, 0, 0).A.p; }, theta);
    const double change = -Eigen::Vector2d(-250, 30).dot(dD) - Eigen::Vector2d(12, 7).dot(dA);
    const double scale = std::abs(r0.drive_torque) + std::abs(change);
    worst = std::max(worst, relative(r.drive_torque, r0.drive_torque + change, scale));
  }
  EXPECT_LT(worst, 1e-9);
  std::printf("quick-return: worst relative error of T %.3g\n", worst);
}

// T omega = d(KE + V)/dt - F . v_slider over an accelerating run of the rigid motion, integrated by
// Simpson's rule: KE of the lumped masses and the slider, V of the spring (no damper here).
TEST(LoadsVirtualWork, DrivePowerBalancesKineticAndSpringEnergy) {
  const std::string drive = "mechanism.drive={law: constant_acceleration, theta0_deg: 20, omega0: 5, alpha: 400}";
  const std::string spring =
      "mechanism.springs={ret: {between: [{link: rod, at: 0.1}, {ground: [0.2, 0.3]}], stiffness: 800, free_length: "
      "0.25, preload: 15}}";
  const Model m = model_of("slider_crank_ellenbroek.yaml", {drive, kPress, spring});
  const auto& sc = static_cast<const SliderCrank&>(*m.mechanism);
  const ElasticModel& sys = *m.system;
  auto energy = [&](double t) {
    RigidState r;
    m.mechanism->evaluate(t, r);
    double ke = 0;
    for (int k = 0; k < 2; ++k) {
      const LinkElement& e = sys.element(k);
      const Eigen::Vector2d v = r.body[k].velocity, ey(-std::sin(r.motion[k].theta), std::cos(r.motion[k].theta));
      ke += 0.5 * e.mass() * v.squaredNorm() + e.first_moment() * r.motion[k].omega * v.dot(ey) +
            0.5 * e.second_moment() * r.motion[k].omega * r.motion[k].omega;
    }
    const SliderCrankKinematics k = sc.kinematics(r.drive_angle, r.drive_speed, r.drive_acceleration, t);
    ke += 0.5 * sc.slider_mass() * k.B.v.squaredNorm();
    return ke + r.applied.spring_energy;
  };
  auto power = [&](double t) {  // T omega + F . v_B: the power the drive and the press put in
    RigidState r;
    m.mechanism->evaluate(t, r);
    const SliderCrankKinematics k = sc.kinematics(r.drive_angle, r.drive_speed, r.drive_acceleration, t);
    return r.drive_torque * r.drive_speed + Eigen::Vector2d(press_x(r.drive_angle), kPressY).dot(k.B.v);
  };
  const double t1 = 0.2;
  const int n = 4000;  // Simpson intervals
  double work = 0;
  for (int i = 0; i <= n; ++i) work += (i == 0 || i == n ? 1 : i % 2 ? 4 : 2) * power(t1 * i / n);
  work *= t1 / n / 3;
  const double change = energy(t1) - energy(0.0);
  double scale = 0;
  for (int i = 0; i <= 100; ++i) scale = std::max(scale, std::abs(energy(t1 * i / 100) - energy(0.0)));
  const double error = std::abs(work - change) / scale;
  std::printf("energy balance: work %.12g J, energy change %.12g J, relative error %.3g\n", work, change, error);
  EXPECT_LT(error, 1e-7);
}

}  // namespace
}  // namespace flexlink
