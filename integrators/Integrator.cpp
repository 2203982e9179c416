#include "integrators/Integrator.hpp"

namespace flexlink {

void FactoredOperator::update(const SecondOrderSystem& sys, LinearSolver& solver, double cM, double cC,
                              double cK) {
  if (valid_ && cM == cM_ && cC == cC_ && cK == cK_ && sys.matrix_revision() == revision_) return;
  if (!analyzed_) {
    own_ = solver.clone();
    H_ = sys.pattern();
    own_->analyze(H_);
    analyzed_ = true;
  }
  sys.assemble(cM, cC, cK, H_);
  const long before = own_->factorizations();
  own_->factorize(H_);
  solver.report_clone(*own_, own_->factorizations() - before);
  cM_ = cM, cC_ = cC, cK_ = cK;
  revision_ = sys.matrix_revision();
  valid_ = true;
}

void FactoredOperator::solve(const Vector& b, Vector& x) const { own_->solve(b, x); }

void MassSolver::update(const SecondOrderSystem& sys, LinearSolver& solver) {
  diagonal_ = sys.mass_is_diagonal();
  if (diagonal_) {
    sys.mass_diagonal(inverse_diagonal_);
    inverse_diagonal_ = inverse_diagonal_.cwiseInverse();
  } else {
    mass_.update(sys, solver, 1.0, 0.0, 0.0);
  }
}

void MassSolver::solve(const Vector& b, Vector& x) const {
  if (diagonal_)
    x = inverse_diagonal_.cwiseProduct(b);
  else
    mass_.solve(b, x);
}

void MassSolver::acceleration(const SecondOrderSystem& sys, const Vector& u, const Vector& v, Vector& a) {
  sys.load(F_);
  sys.apply(0.0, 0.0, 1.0, u, r_);
  F_ -= r_;
  sys.apply(0.0, 1.0, 0.0, v, r_);
  F_ -= r_;
  solve(F_, a);
}

void consistent_acceleration(SecondOrderSystem& sys, const LinearSolver& like, State& s) {
  SparseMatrix M = sys.pattern();
  sys.assemble(1.0, 0.0, 0.0, M);
  Vector F, r, cv;
  sys.load(F);
  sys.apply(0.0, 0.0, 1.0, s.u, r);
  sys.apply(0.0, 1.0, 0.0, s.v, cv);
  auto mass_solver = like.clone();
  mass_solver->analyze(M);
  mass_solver->factorize(M);
  mass_solver->solve(F - r - cv, s.a);
}

void MassSolver::acceleration_at(SecondOrderSystem& sys, LinearSolver& solver, double t, const Vector& u,
                                 const Vector& v, Vector& a) {
  if (sys.time() != t) {
    sys.set_time(t);
    update(sys, solver);
  }
  acceleration(sys, u, v, a);
}

void MassSolver::start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) {
  sys.set_time(s.t);
  update(sys, solver);
  if (consistent)
    acceleration(sys, s.u, s.v, s.a);
  else
    s.a = Vector::Zero(sys.size());
}

void Integrator::start_at_rest_or_consistent(SecondOrderSystem& sys, const LinearSolver& solver, State& s,
                                             bool consistent) {
  stats_ = {};
  sys.set_time(s.t);
  if (consistent)
    consistent_acceleration(sys, solver, s);
  else
    s.a = Vector::Zero(sys.size());
}

}  // namespace flexlink
