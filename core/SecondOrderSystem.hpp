#pragma once
// What an integrator sees of the model: M u'' + C u' + K(t) u = F(t), nothing about elements.
//
// Contract: set_time(t) evaluates every time-varying coefficient at t (and may throw
// KinematicsError); until the next set_time, assemble/apply/load use the coefficients at time().
// H = cM M + cC C + cK K always has the sparsity of pattern().
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstdint>

namespace flexlink {

using Vector = Eigen::VectorXd;
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class SecondOrderSystem {
 public:
  virtual ~SecondOrderSystem() = default;
  virtual Eigen::Index size() const = 0;
  // True when H is symmetric for all coefficients (then a Cholesky solver may be tried).
  virtual bool symmetric() const = 0;
  virtual void set_time(double t) = 0;
  virtual double time() const = 0;
  virtual const SparseMatrix& pattern() const = 0;
  // Writes the values of H into H, which must have pattern()'s structure.
  virtual void assemble(double cM, double cC, double cK, SparseMatrix& H) const = 0;
  // y = (cM M + cC C + cK K) x; y is resized if needed.
  virtual void apply(double cM, double cC, double cK, const Vector& x, Vector& y) const = 0;
  virtual void load(Vector& F) const = 0;
  // Changes whenever set_time() changed any value of M, C or K; equal revisions mean equal
  // matrices, so a factorization of H may be reused.
  virtual std::uint64_t matrix_revision() const = 0;
  // False when C = 0: schemes then skip every product with C.
  virtual bool has_damping() const = 0;
  // True when M is diagonal at every time; explicit schemes then need no mass solve.
  virtual bool mass_is_diagonal() const { return false; }
  // d = diag(M) at time(), resized. Meaningful as M itself only when mass_is_diagonal().
  virtual void mass_diagonal(Vector& d) const {
    Vector ones = Vector::Ones(size());
    apply(1.0, 0.0, 0.0, ones, d);
  }
  // Optional: the time-invariant part H0 = cM M + cC C + cK K_e, where M and C are constant and K_e
  // is the constant part of K(t) (K(t) - K_e is the time-varying stiffness). Writes H0 into H (which
  // must have pattern()'s structure) and returns true; returns false and leaves H untouched when the
  // system does not separate a constant part (the default). Schemes that work in the modal basis of
  // (K_e, M) need it.
  virtual bool constant_part(double /*cM*/, double /*cC*/, double /*cK*/, SparseMatrix& /*H*/) const {
    return false;
  }
};

}  // namespace flexlink
