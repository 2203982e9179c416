#pragma once
// A time-stepping scheme for M u'' + C u' + K(t) u = F(t). It knows the system only through
// SecondOrderSystem (assemble H, apply, load) and solves with the LinearSolver it is handed.
//
// Contract:
//  - start(sys, solver, state): state.t, state.u, state.v are the initial conditions; start()
//    sets state.a (consistent: M a = F - K u - C v, or zero) and leaves the system at state.t.
//  - step(sys, solver, dt, state): advances the committed state from t to t + dt. Any internal
//    point (a Wilson theta-point, a stage) stays inside; on return `state` is at t + dt and the
//    system's coefficients are at t + dt, so outputs may read both.
#include <string>

#include "core/LinearSolver.hpp"
#include "core/SecondOrderSystem.hpp"

namespace flexlink {

struct State {
  double t = 0;
  Vector u, v, a;  // displacement, velocity, acceleration
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  virtual void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) = 0;
  virtual void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) = 0;
};

}  // namespace flexlink
