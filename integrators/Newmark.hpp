#pragma once
// Newmark's beta-gamma family (N. M. Newmark, "A method of computation for structural dynamics",
// J. Eng. Mech. Div. ASCE 85, 1959), equilibrium enforced at t_{n+1} with M, C, K, F evaluated
// there, solved for the increment du = u_{n+1} - u_n (the total form loses digits to cancellation
// at very small steps). Presets: average_acceleration (beta 1/4, gamma 1/2, default),
// linear_acceleration (1/6, 1/2), fox_goodwin (1/12, 1/2).
#include "integrators/Integrator.hpp"
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class Newmark final : public Integrator {
 public:
  Newmark(double beta, double gamma);
  explicit Newmark(const NewmarkParams& p) : Newmark(p.beta, p.gamma) {}

  std::string name() const override;
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) override;
  void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) override;
  // Unconditionally stable when 2 beta >= gamma >= 1/2; otherwise omega dt <= 1 / sqrt(gamma/2 - beta)
  // (undamped): sqrt(12) for linear acceleration, sqrt(6) for Fox-Goodwin, 2 for beta = 0.
  double stability_limit() const override;
  bool ends_on_equilibrium() const override { return true; }

  double beta() const { return beta_; }
  double gamma() const { return gamma_; }

 private:
  double beta_, gamma_;
  FactoredOperator H_;
  Vector rhs_, work_, du_, F_;  // scratch kept between steps: the loop allocates nothing
};

}  // namespace flexlink
