#pragma once
// Sparse linear solvers behind one interface: analyze(pattern) once per sparsity pattern,
// factorize(values) whenever the values change, solve(b) any number of times.
//   cholmod   - SuiteSparse CHOLMOD (Eigen CholmodSupport), symmetric positive definite only
//   umfpack   - SuiteSparse UMFPACK (Eigen UmfPackSupport), general
//   sparse_lu - Eigen's SparseLU, general, no external library
//   dense     - Eigen's dense partial-pivoting LU, for tiny systems
//   banded    - LAPACK banded Cholesky (dpbtrf) per diagonal block of H, banded LU (dgbtrf) for a
//               block that is not positive definite or not symmetric. The blocks are found from the
//               pattern (under rigid-reaction coupling, one per link); a block whose values did not
//               change since its last factorization is not factored again.
//   auto      - banded when H is block-banded with narrow bands (the lumped_fd links in either form),
//               otherwise cholmod for a symmetric system (umfpack for good the first time CHOLMOD
//               finds H not positive definite) and umfpack for the rest. name() says which ran.
#include <memory>
#include <string>
#include <vector>

#include "core/SecondOrderSystem.hpp"

namespace flexlink {

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual std::string name() const = 0;
  virtual bool needs_spd() const = 0;
  virtual void analyze(const SparseMatrix& A) = 0;
  // Throws NumericalError when A is singular (or not positive definite for needs_spd()).
  virtual void factorize(const SparseMatrix& A) = 0;
  virtual void solve(const Vector& b, Vector& x) = 0;
  // A x_c = b_c for several right-hand sides at once, stored row by row (a ReplicatedSystem's
  // layout): row i holds entry i of right-hand sides 0 .. w_i - 1 at [start[i], start[i + 1])
  // (w_i = start[i + 1] - start[i] >= 1, start has n + 1 entries; w_i = m for all i is the n x m
  // row-major matrix). Right-hand side c is zero, and its solution left out, on the rows with
  // w_i <= c, which must be a union of A's independent diagonal blocks (its solution is zero there).
  // Each solution as solve() would give it. The default solves one right-hand side after the other;
  // the banded solver runs its kernels over all of them together.
  virtual void solve_rows(const double* b, double* x, const std::vector<int>& start);
  // A fresh, unanalyzed and unfactored solver of the same kind and options. Every FactoredOperator
  // and MassSolver factors its own matrix in a clone of the solver it is handed, so two operators on
  // one system never solve with each other's factors.
  virtual std::unique_ptr<LinearSolver> clone() const = 0;
  // Number of numeric factorizations done so far (calls that factored anything), including those
  // that FactoredOperators reported for their clones of this solver (report_clone()).
  long factorizations() const { return factorizations_; }
  // name() of the clone that last did work for this solver (after report_clone()), else name():
  // what a run's summary calls the solver (auto decides in its clones).
  std::string used_name() const { return used_name_.empty() ? name() : used_name_; }
  // Called by the owner of a clone after it factorized: adds its new factorizations and its name.
  void report_clone(const LinearSolver& clone, long new_factorizations) {
    factorizations_ += new_factorizations;
    used_name_ = clone.name();
  }

 protected:
  long factorizations_ = 0;

 private:
  std::string used_name_;
  Vector rows_b_, rows_x_;  // solve_rows' default: one right-hand side at a time, kept between calls
};

// type: auto | banded | cholmod | umfpack | sparse_lu | dense. `symmetric` is the system's promise.
// For auto the choice needs the pattern: it is made in analyze().
std::unique_ptr<LinearSolver> make_linear_solver(const std::string& type, bool symmetric);


}  // namespace flexlink
