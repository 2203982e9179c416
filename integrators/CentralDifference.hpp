#pragma once
// Central difference in its velocity (explicit Newmark beta = 0, gamma = 1/2) form
// (N. M. Newmark 1959; T. Belytschko, W. K. Liu, B. Moran, "Nonlinear Finite Elements for Continua
// and Structures", 2000, sec. 6.2):
//     u_{n+1} = u_n + dt v_n + dt^2/2 a_n,
//     M a_{n+1} = F_{n+1} - K_{n+1} u_{n+1} - C v*_{n+1},   v*_{n+1} = v_n + dt a_n,
//     v_{n+1} = v_n + dt/2 (a_n + a_{n+1}).
// The damping force uses the predicted velocity v* (error O(dt^2)), which keeps the scheme explicit
// and second order; undamped it is the classical central difference. M^-1 is a division for a
// diagonal mass (load form); a dense mass (moment form) is factored once per step.
// Stable for omega dt <= 2 (undamped).
#include "integrators/Integrator.hpp"
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class CentralDifference final : public Integrator {
 public:
  CentralDifference() = default;
  explicit CentralDifference(const CentralDifferenceParams&) {}

  std::string name() const override { return "central_difference"; }
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) override;
  void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) override;
  double stability_limit() const override { return 2.0; }

 private:
  MassSolver mass_;
  Vector predicted_, a_;
};

}  // namespace flexlink
