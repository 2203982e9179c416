#include "integrators/Integrator.hpp"

namespace flexlink {

void FactoredOperator::update(const SecondOrderSystem& sys, LinearSolver& solver, double cM, double cC,
                              double cK) {
  if (valid_ && cM == cM_ && cC == cC_ && cK == cK_ && sys.matrix_revision() == revision_) return;
  if (!analyzed_) {
    H_ = sys.pattern();
    solver.analyze(H_);
    analyzed_ = true;
  }
  sys.assemble(cM, cC, cK, H_);
  solver.factorize(H_);
  cM_ = cM, cC_ = cC, cK_ = cK;
  revision_ = sys.matrix_revision();
  valid_ = true;
}

void consistent_acceleration(SecondOrderSystem& sys, State& s) {
  SparseMatrix M = sys.pattern();
  sys.assemble(1.0, 0.0, 0.0, M);
  Vector F, r, cv;
  sys.load(F);
  sys.apply(0.0, 0.0, 1.0, s.u, r);
  sys.apply(0.0, 1.0, 0.0, s.v, cv);
  auto mass_solver = make_linear_solver("auto", sys.symmetric());
  mass_solver->analyze(M);
  mass_solver->factorize(M);
  mass_solver->solve(F - r - cv, s.a);
}

}  // namespace flexlink
