#include "integrators/Newmark.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/Error.hpp"

namespace flexlink {

Newmark::Newmark(double beta, double gamma) : beta_(beta), gamma_(gamma) {}

Newmark::Newmark(const SceneNode& node) {
  node.allow({"type", "preset", "beta", "gamma"});
  const std::string preset = node.choice("preset", "average_acceleration",
                                         {"average_acceleration", "linear_acceleration", "fox_goodwin"});
  beta_ = preset == "linear_acceleration" ? 1.0 / 6 : preset == "fox_goodwin" ? 1.0 / 12 : 0.25;
  gamma_ = 0.5;
  if (node.has("beta")) beta_ = node.at("beta").positive();
  if (node.has("gamma")) gamma_ = node.at("gamma").positive();
  if (gamma_ < 0.5) node.at("gamma").fail("gamma < 1/2 makes Newmark's method unstable");
  if (beta_ > 0.5) node.at("beta").fail("beta must not exceed 1/2");
}

std::string Newmark::name() const { return fmt::format("newmark(beta={:g}, gamma={:g})", beta_, gamma_); }

double Newmark::stability_limit() const {
  if (2 * beta_ >= gamma_) return std::numeric_limits<double>::infinity();
  return 1.0 / std::sqrt(gamma_ / 2 - beta_);
}

void Newmark::start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) {
  start_at_rest_or_consistent(sys, solver, s, consistent);
}

void Newmark::step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) {
  const double b = beta_, g = gamma_;
  const double a0 = 1.0 / (b * dt * dt), a1 = 1.0 / (b * dt), a2 = 1.0 / (2 * b) - 1.0;
  const double c0 = g / (b * dt), c1 = 1.0 - g / b, c2 = dt * (1.0 - g / (2 * b));
  sys.set_time(s.t + dt);
  H_.update(sys, solver, a0, c0, 1.0);
  // a_{n+1} = a0 du - a1 v_n - a2 a_n ;  v_{n+1} = c0 du + c1 v_n + c2 a_n
  // (a0 M + c0 C + K) du = F - K u_n + M (a1 v_n + a2 a_n) - C (c1 v_n + c2 a_n)
  sys.load(F_);
  sys.apply(0.0, 0.0, 1.0, s.u, work_);
  rhs_ = F_ - work_;
  work_ = a1 * s.v + a2 * s.a;
  Vector& mv = du_;  // reuse as scratch before the solve
  sys.apply(1.0, 0.0, 0.0, work_, mv);
  rhs_ += mv;
  if (sys.has_damping()) {
    work_ = c1 * s.v + c2 * s.a;
    sys.apply(0.0, 1.0, 0.0, work_, mv);
    rhs_ -= mv;
  }
  H_.solve(solver, rhs_, du_);
  s.u += du_;
  work_ = a0 * du_ - a1 * s.v - a2 * s.a;  // a_{n+1}
  s.v = c0 * du_ + c1 * s.v + c2 * s.a;
  s.a = work_;
  s.t += dt;
  ++stats_.steps;
}

}  // namespace flexlink
