#include "integrators/WilsonTheta.hpp"

#include <cmath>

namespace flexlink {

WilsonTheta::WilsonTheta(double theta) : theta_(theta) {}

std::string WilsonTheta::name() const { return describe(WilsonThetaParams{.theta = theta_}); }

void WilsonTheta::start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) {
  start_at_rest_or_consistent(sys, solver, s, consistent);
}

void WilsonTheta::step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) {
  const double th = theta_, tau = theta_ * dt;
  const double a0 = 6.0 / (tau * tau), a1 = 3.0 / tau, a2 = 2.0 * a1, a3 = tau / 2;
  // Equilibrium at t + theta dt with d = u_theta - u_n:
  //   (a0 M + a1 C + K) d = F_theta - K u_n + M (a2 v_n + 2 a_n) + C (2 v_n + a3 a_n)
  sys.set_time(s.t + tau);
  H_.update(sys, solver, a0, a1, 1.0);
  sys.load(F_);
  sys.apply(0.0, 0.0, 1.0, s.u, work_);
  rhs_ = F_ - work_;
  work_ = a2 * s.v + 2.0 * s.a;
  sys.apply(1.0, 0.0, 0.0, work_, mw_);
  rhs_ += mw_;
  work_ = 2.0 * s.v + a3 * s.a;
  sys.apply(0.0, 1.0, 0.0, work_, mw_);
  rhs_ += mw_;
  H_.solve(rhs_, du_);
  // Back to t + dt: a_theta = a0 d - a2 v_n - 2 a_n, a_{n+1} = a_n + (a_theta - a_n) / theta.
  a_ = (a0 / th) * du_ - (a2 / th) * s.v + (1.0 - 3.0 / th) * s.a;
  s.u += dt * s.v + (dt * dt / 6) * (a_ + 2.0 * s.a);
  s.v += (dt / 2) * (a_ + s.a);
  s.a = a_;
  s.t += dt;
  sys.set_time(s.t);  // the contract: coefficients at the committed time
  ++stats_.steps;
}

}  // namespace flexlink
