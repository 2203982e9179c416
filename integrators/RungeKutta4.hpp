#pragma once
// The classical fourth-order Runge-Kutta method (W. Kutta, 1901) on the first-order form
// y = (u, v), y' = (v, M^-1 (F(t) - K(t) u - C v)). Four evaluations of the system per step (at t,
// t + dt/2 twice, t + dt); M^-1 is a division for a diagonal mass, a factorization otherwise.
// On the undamped oscillator |R(i omega dt)| <= 1 exactly for omega dt <= 2 sqrt(2) = 2.828 (the
// imaginary-axis bound; 2.785 is the negative-real-axis bound, relevant to an overdamped mode).
#include "integrators/Integrator.hpp"
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class RungeKutta4 final : public Integrator {
 public:
  RungeKutta4() = default;
  explicit RungeKutta4(const RungeKutta4Params&) {}

  std::string name() const override { return "rk4"; }
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) override;
  void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) override;
  double stability_limit() const override;

 private:
  // a = M^-1 (F - K u - C v) at time t (moves the system to t).
  MassSolver mass_;
  Vector ku_[4], kv_[4], u_, v_;
};

}  // namespace flexlink
