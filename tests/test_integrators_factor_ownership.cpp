// Each FactoredOperator (and MassSolver) factors its own matrix in its own clone of the solver it is
// handed: two different H on one system, updated one after the other with one solver, must each
// solve with their own factors. Before clone(), both wrote their factors into the shared solver and
// the first operator solved with the second's H.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "DenseTestSystem.hpp"
#include "core/LinearSolver.hpp"
#include "integrators/Integrator.hpp"

namespace flexlink {
namespace {

testing::DenseTestSystem spd_system() {
  Eigen::MatrixXd M(3, 3), K(3, 3);
  M << 2, 0.5, 0, 0.5, 3, 0.25, 0, 0.25, 1.5;  // symmetric positive definite, not diagonal
  K << 40, -10, 0, -10, 30, -5, 0, -5, 20;
  const Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3, 3);
  return testing::DenseTestSystem(M, C, [K](double) { return K; }, [](double) { return Vector::Ones(3); });
}

TEST(FactoredOperator, TwoOperatorsWithOneSolverKeepTheirOwnFactors) {
  for (const char* kind : {"auto", "banded", "cholmod", "umfpack", "sparse_lu", "dense"}) {
    testing::DenseTestSystem sys = spd_system();
    auto solver = make_linear_solver(kind, true);
    FactoredOperator a, b;
    a.update(sys, *solver, 1.0, 0.0, 0.25);  // H_a = M + K/4
    b.update(sys, *solver, 4.0, 0.0, 1.0);   // H_b = 4 M + K, factored after H_a
    SparseMatrix Ha = sys.pattern(), Hb = sys.pattern();
    sys.assemble(1.0, 0.0, 0.25, Ha);
    sys.assemble(4.0, 0.0, 1.0, Hb);
    const Vector rhs = (Vector(3) << 1.0, -2.0, 0.5).finished();
    Vector xa, xb;
    a.solve(rhs, xa);
    b.solve(rhs, xb);
    const Vector ea = Eigen::MatrixXd(Ha).lu().solve(rhs), eb = Eigen::MatrixXd(Hb).lu().solve(rhs);
    EXPECT_LE((xa - ea).norm(), 1e-13 * ea.norm()) << kind;
    EXPECT_LE((xb - eb).norm(), 1e-13 * eb.norm()) << kind;
    // The operators report their work to the solver they were handed.
    EXPECT_EQ(solver->factorizations(), 2) << kind;
    // Updating again with unchanged coefficients and matrices refactors nothing.
    a.update(sys, *solver, 1.0, 0.0, 0.25);
    EXPECT_EQ(solver->factorizations(), 2) << kind;
  }
}

TEST(FactoredOperator, MassSolverAndOperatorShareASolverSafely) {
  testing::DenseTestSystem sys = spd_system();
  auto solver = make_linear_solver("umfpack", true);
  MassSolver mass;
  FactoredOperator h;
  mass.update(sys, *solver);
  h.update(sys, *solver, 10.0, 0.0, 1.0);
  const Vector rhs = Vector::Ones(3);
  Vector x;
  mass.solve(rhs, x);  // must still be M^-1 rhs, not H^-1 rhs
  SparseMatrix M = sys.pattern();
  sys.assemble(1.0, 0.0, 0.0, M);
  const Vector expected = Eigen::MatrixXd(M).lu().solve(rhs);
  EXPECT_LE((x - expected).norm(), 1e-13 * expected.norm());
}

TEST(ConsistentAcceleration, UsesTheKindOfTheSolverItIsHanded) {
  testing::DenseTestSystem sys = spd_system();
  State s;
  s.u = (Vector(3) << 1e-3, -2e-3, 0.0).finished();
  s.v = Vector::Zero(3);
  auto solver = make_linear_solver("dense", true);
  consistent_acceleration(sys, *solver, s);
  SparseMatrix M = sys.pattern(), K = sys.pattern();
  sys.assemble(1.0, 0.0, 0.0, M);
  sys.assemble(0.0, 0.0, 1.0, K);
  const Vector expected = Eigen::MatrixXd(M).lu().solve(Vector::Ones(3) - Eigen::MatrixXd(K) * s.u);
  EXPECT_LE((s.a - expected).norm(), 1e-13 * expected.norm());
  EXPECT_EQ(solver->factorizations(), 0);  // a clone did the work, not counted as a scheme's
  // The clone is of the same kind: a cholmod prototype refuses a non-symmetric system up front.
  EXPECT_EQ(solver->clone()->name(), "dense");
  EXPECT_EQ(make_linear_solver("umfpack", false)->clone()->name(), "umfpack");
}

}  // namespace
}  // namespace flexlink
