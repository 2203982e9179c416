// Measured convergence order of every integrator on a smooth, damped, time-varying 3-DOF problem:
// the step is halved four times and the order is read from successive differences
// p = log2(|u_h - u_h/2| / |u_h/2 - u_h/4|) at the end time.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "DenseTestSystem.hpp"
#include "integrators/CentralDifference.hpp"
#include "integrators/DormandPrince.hpp"
#include "integrators/ExponentialMidpoint.hpp"
#include "integrators/GeneralizedAlpha.hpp"
#include "integrators/Newmark.hpp"
#include "integrators/RungeKutta4.hpp"
#include "integrators/WilsonTheta.hpp"

namespace flexlink {
namespace {

using testing::DenseTestSystem;
using Factory = std::function<std::unique_ptr<Integrator>()>;

Eigen::MatrixXd stiffness0() {
  Eigen::MatrixXd K(3, 3);
  K << 60, -20, 0, -20, 50, -15, 0, -15, 30;
  return K;
}

DenseTestSystem smooth_damped_problem() {
  const Eigen::MatrixXd M = Eigen::Vector3d(1.0, 2.0, 1.5).asDiagonal();
  const Eigen::MatrixXd C = 0.05 * M + 0.002 * stiffness0();
  return DenseTestSystem(
      M, C, [](double t) { return Eigen::MatrixXd(stiffness0() * (1 + 0.2 * std::sin(1.3 * t))); },
      [](double t) { return Vector(Eigen::Vector3d(std::sin(2 * t), std::cos(t), 1 - std::exp(-t))); });
}

struct Trajectory {
  Eigen::MatrixXd u;  // u at t = 0.2, 0.4, ..., 2.0 (columns)
  IntegratorStats stats;
};

// From rest (v0 given) with a consistent initial acceleration, `steps` steps over [0, 2] s
// (a multiple of 10), recording u at the 10 sample times.
Trajectory solve(const Factory& make, long steps) {
  DenseTestSystem sys = smooth_damped_problem();
  auto integrator = make();
  auto solver = make_linear_solver("dense", true);
  State s;
  s.t = 0;
  s.u = Vector::Zero(3);
  s.v = Eigen::Vector3d(0.1, 0.0, -0.1);
  integrator->start(sys, *solver, s, true);
  const double dt = 2.0 / static_cast<double>(steps);
  Trajectory r{Eigen::MatrixXd(3, 10), {}};
  for (long k = 1; k <= steps; ++k) {
    integrator->step(sys, *solver, dt, s);
    if (k % (steps / 10) == 0) r.u.col(k / (steps / 10) - 1) = s.u;
  }
  r.stats = integrator->statistics();
  return r;
}

// Max over the samples and DOFs of |u - u_ref|, relative to max |u_ref|.
double error(const Trajectory& r, const Trajectory& ref) {
  return (r.u - ref.u).cwiseAbs().maxCoeff() / ref.u.cwiseAbs().maxCoeff();
}

const Trajectory& reference() {
  static const Trajectory ref = solve([] { return std::make_unique<RungeKutta4>(); }, 20000);
  return ref;
}

// Orders from 5 runs with steps base, 2 base, ..., 16 base: p = log2(e(h) / e(h/2)).
std::vector<double> measured_orders(const Factory& make, long base) {
  std::vector<double> e, p;
  for (int k = 0; k < 5; ++k) e.push_back(error(solve(make, base << k), reference()));
  for (int k = 0; k + 1 < 5; ++k) p.push_back(std::log2(e[k] / e[k + 1]));
  std::printf("  errors %.3e .. %.3e\n", e.front(), e.back());
  return p;
}

void expect_order(const char* what, const Factory& make, double order, long base = 40) {
  const std::vector<double> p = measured_orders(make, base);
  for (double x : p) std::printf("  %-28s p = %.4f\n", what, x);
  EXPECT_NEAR(p.back(), order, 0.1) << what;
}

TEST(IntegratorOrder, SecondOrderFamily) {
  expect_order("newmark average", [] { return std::make_unique<Newmark>(0.25, 0.5); }, 2);
  expect_order("newmark linear", [] { return std::make_unique<Newmark>(1.0 / 6, 0.5); }, 2);
  expect_order("newmark fox-goodwin", [] { return std::make_unique<Newmark>(1.0 / 12, 0.5); }, 2);
  expect_order("wilson theta 1.4", [] { return std::make_unique<WilsonTheta>(1.4); }, 2);
  expect_order("hht -0.1", [] { return std::make_unique<GeneralizedAlpha>(GeneralizedAlpha::hht(-0.1)); }, 2);
  expect_order("hht -1/3", [] { return std::make_unique<GeneralizedAlpha>(GeneralizedAlpha::hht(-1.0 / 3)); }, 2);
  expect_order("gen-alpha 0.8",
               [] { return std::make_unique<GeneralizedAlpha>(GeneralizedAlpha::chung_hulbert(0.8)); }, 2);
  expect_order("gen-alpha 0",
               [] { return std::make_unique<GeneralizedAlpha>(GeneralizedAlpha::chung_hulbert(0.0)); }, 2);
  expect_order("central difference", [] { return std::make_unique<CentralDifference>(); }, 2);
  expect_order("exponential midpoint", [] { return std::make_unique<ExponentialMidpoint>(); }, 2);
}

TEST(IntegratorOrder, Rk4IsFourthOrder) {
  expect_order("rk4", [] { return std::make_unique<RungeKutta4>(); }, 4, 20);
}

TEST(IntegratorOrder, HhtWithAlphaZeroIsNewmarkAverageAcceleration) {
  const Trajectory a = solve([] { return std::make_unique<Newmark>(0.25, 0.5); }, 100);
  const Trajectory b = solve([] { return std::make_unique<GeneralizedAlpha>(GeneralizedAlpha::hht(0.0)); }, 100);
  EXPECT_LT((a.u - b.u).cwiseAbs().maxCoeff(), 1e-13 * a.u.cwiseAbs().maxCoeff());
}

TEST(IntegratorOrder, AdaptiveMeetsItsTolerance) {
  double previous = 0;
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    // 10 output steps: the adaptive scheme chooses its own internal steps inside each.
    const Trajectory r = solve([tol] { return std::make_unique<DormandPrince>(tol, tol * 1e-3, tol * 1e-3); }, 10);
    const double err = error(r, reference());
    std::printf("  dopri5 rtol %.0e: relative error %.3e, %ld steps, %ld rejected\n", tol, err, r.stats.steps,
                r.stats.rejected);
    EXPECT_LT(err, 10 * tol) << "rtol " << tol;
    EXPECT_GT(r.stats.steps, 10);
    if (previous > 0) EXPECT_LT(err, previous / 10) << "tightening rtol 100x must pay";
    previous = err;
  }
}

}  // namespace
}  // namespace flexlink
