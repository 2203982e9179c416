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

// Keeps H = cM M + cC C + cK K assembled and factorized for the system's current matrices.
// update() refactors only when the coefficients or the system's matrix_revision() changed, and
// analyzes the pattern once. Every implicit scheme holds one per distinct H it needs.
class FactoredOperator {
 public:
  void update(const SecondOrderSystem& sys, LinearSolver& solver, double cM, double cC, double cK);
  void solve(LinearSolver& solver, const Vector& b, Vector& x) const { solver.solve(b, x); }

 private:
  SparseMatrix H_;
  bool analyzed_ = false, valid_ = false;
  double cM_ = 0, cC_ = 0, cK_ = 0;
  std::uint64_t revision_ = 0;
};

// Consistent initial acceleration M a = F - K u - C v at the system's current time.
void consistent_acceleration(SecondOrderSystem& sys, State& s);

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  virtual void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) = 0;
  virtual void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) = 0;
};

}  // namespace flexlink
