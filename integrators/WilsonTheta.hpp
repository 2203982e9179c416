#pragma once
// Wilson's theta method (E. L. Wilson, I. Farhoomand, K.-J. Bathe, "Nonlinear dynamic analysis of
// complex structures", Earthquake Eng. Struct. Dyn. 1, 1973; K.-J. Bathe, "Finite Element
// Procedures", sec. 9.2.3): the acceleration is linear over the extended interval theta*dt,
// equilibrium is enforced at t + theta dt with M, C, K and F evaluated there, and the committed
// state at t + dt is interpolated back from the theta-point. Solved for the increment
// u_theta - u_n. The theta-point never leaves the integrator: on return the state and the system
// are at t + dt. Unconditionally stable for theta >= (1 + sqrt 3)/2 = 1.366; default 1.4.
#include "integrators/Integrator.hpp"
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class WilsonTheta final : public Integrator {
 public:
  explicit WilsonTheta(double theta);
  explicit WilsonTheta(const WilsonThetaParams& p) : WilsonTheta(p.theta) {}

  std::string name() const override;
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) override;
  void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) override;
  double theta() const { return theta_; }

 private:
  double theta_;
  FactoredOperator H_;
  Vector F_, rhs_, work_, mw_, du_, a_;
};

}  // namespace flexlink
