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
#include <limits>
#include <memory>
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
// Ownership: the operator factors H in its own solver, a clone() of the first solver it is handed
// (the scene's choice), and reports its factorizations and name to that solver
// (LinearSolver::report_clone), so two operators never share factors.
class FactoredOperator {
 public:
  void update(const SecondOrderSystem& sys, LinearSolver& solver, double cM, double cC, double cK);
  // Solves H x = b with this operator's own factors (those of the last update()).
  void solve(const Vector& b, Vector& x) const;

 private:
  std::unique_ptr<LinearSolver> own_;
  SparseMatrix H_;
  bool analyzed_ = false, valid_ = false;
  double cM_ = 0, cC_ = 0, cK_ = 0;
  std::uint64_t revision_ = 0;
};

// Solves M x = b with the system's current mass: a division when sys.mass_is_diagonal(), else a
// factorization of M with the solver it is handed (reused while the matrices do not change).
// Explicit schemes hold one.
class MassSolver {
 public:
  // Reads M at sys.time(); call after every set_time().
  void update(const SecondOrderSystem& sys, LinearSolver& solver);
  // M x = b with the mass of the last update().
  void solve(const Vector& b, Vector& x) const;
  // a = M^-1 (F - K u - C v) at sys.time() (after update()).
  void acceleration(const SecondOrderSystem& sys, const Vector& u, const Vector& v, Vector& a);
  // The same at time t: moves the system there (and reads M) first if it is elsewhere.
  void acceleration_at(SecondOrderSystem& sys, LinearSolver& solver, double t, const Vector& u, const Vector& v,
                       Vector& a);
  // An explicit scheme's start(): the system at s.t, M read, s.a consistent or zero.
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent);

 private:
  bool diagonal_ = false;
  Vector inverse_diagonal_, F_, r_;
  FactoredOperator mass_;
};

// Work counters since start(): internal steps accepted and attempts rejected. A fixed-step scheme
// takes one internal step per step() and rejects none; an adaptive one may take many.
struct IntegratorStats {
  long steps = 0, rejected = 0;
};

// Consistent initial acceleration M a = F - K u - C v at the system's current time, solved with a
// clone of `like` (the scene's solver choice); its factorization is not counted in `like`.
void consistent_acceleration(SecondOrderSystem& sys, const LinearSolver& like, State& s);

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  virtual void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) = 0;
  virtual void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) = 0;
  // Largest omega*dt for which one step() of size dt is stable on the undamped oscillator
  // u'' + omega^2 u = 0 (the scheme's published bound); infinity when it is unconditionally
  // stable or chooses its own internal steps. A run compares it with omega_max * dt.
  virtual double stability_limit() const { return std::numeric_limits<double>::infinity(); }
  // Whether every step ends on the equation of motion at its end time (M a = F - C v - K u), so
  // that (u, v) alone determine the next step: the steady state's shooting then propagates two
  // parts of the state instead of three (analyses/SteadyState). Newmark's family does.
  virtual bool ends_on_equilibrium() const { return false; }
  const IntegratorStats& statistics() const { return stats_; }

 protected:
  // The usual start(): resets the statistics, puts the system at s.t and sets s.a to the
  // consistent initial acceleration, or to zero.
  void start_at_rest_or_consistent(SecondOrderSystem& sys, const LinearSolver& solver, State& s, bool consistent);

  IntegratorStats stats_;  // start() resets it, every internal step counts
};

}  // namespace flexlink
