#pragma once
// Adaptive explicit Runge-Kutta: the Dormand-Prince 5(4) embedded pair (J. R. Dormand,
// P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comput. Appl. Math. 6, 1980) with
// the step-size PI control of E. Hairer, S. P. Norsett, G. Wanner, "Solving Ordinary Differential
// Equations I", 2nd ed., sec. II.4 and IV.2 (their DOPRI5), on the first-order form
// y = (u, v), y' = (v, M^-1 (F - K u - C v)).
//
// Local error control: the embedded 4th-order solution estimates the local error e of each internal
// step; it is accepted when sqrt(mean((e_i / sc_i)^2)) <= 1 with sc_i = atol_i + rtol max(|y0_i|, |y1_i|),
// atol_i = atol for displacements and atol_velocity for velocities. One step(dt) takes as many
// internal steps as the control needs and lands exactly on t + dt; the step proposal carries over.
// statistics() counts accepted internal steps and rejected attempts. Explicit: on stiff elastic
// modes its steps are limited by stability (|h lambda| <= ~3.3), which the controller finds itself.
#include "integrators/Integrator.hpp"
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class DormandPrince final : public Integrator {
 public:
  DormandPrince(double rtol, double atol, double atol_velocity);
  explicit DormandPrince(const DormandPrinceParams& p) : DormandPrince(p.rtol, p.atol, p.velocity_tolerance()) {}

  std::string name() const override;
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) override;
  void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) override;

 private:
  double error_norm(const State& s) const;

  double rtol_, atol_, atol_v_;
  double h_ = 0, err_old_ = 1e-4;
  MassSolver mass_;
  Vector ku_[7], kv_[7], u_, v_, eu_, ev_;
};

}  // namespace flexlink
