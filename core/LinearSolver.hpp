#pragma once
// Sparse linear solvers behind one interface: analyze(pattern) once per sparsity pattern,
// factorize(values) whenever the values change, solve(b) any number of times.
//   cholmod   - SuiteSparse CHOLMOD (Eigen CholmodSupport), symmetric positive definite only
//   umfpack   - SuiteSparse UMFPACK (Eigen UmfPackSupport), general
//   sparse_lu - Eigen's SparseLU, general, no external library
//   dense     - Eigen's dense partial-pivoting LU, for tiny systems
//   auto      - cholmod when the system says H is symmetric, falling back to umfpack for good the
//               first time CHOLMOD finds H not positive definite; umfpack otherwise. name() says
//               which one ran.
#include <memory>
#include <string>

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
  // Number of numeric factorizations done so far.
  long factorizations() const { return factorizations_; }

 protected:
  long factorizations_ = 0;
};

// type: auto | cholmod | umfpack | sparse_lu | dense. `symmetric` is the system's promise.
std::unique_ptr<LinearSolver> make_linear_solver(const std::string& type, bool symmetric);

}  // namespace flexlink
