#pragma once
// The LU factorization of a linkage's scaled constraint Jacobian Js = Dr Phi_q Dc (square, one row
// per constraint and one column per coordinate), behind one interface with two kinds:
//  - dense: Eigen's partial-pivoting LU, O(r^3) for r rows; the kind for small linkages (one or two
//    loops), where it is cheapest;
//  - sparse: SuiteSparse KLU on a pattern analysed once per linkage (BTF and AMD orderings,
//    klu_analyze), each factorization numeric only (klu_factor). Every joint couples two bodies,
//    so the Jacobian of a chain of L loops has O(L) entries and its factors O(L) fill: the
//    factorization and solves are O(L).
// The sparse pattern and its analysis are shared by every factor of one linkage (SparsePattern).
#include <Eigen/Core>

#include <memory>
#include <vector>

namespace flexlink {

class ConstraintFactor {
 public:
  virtual ~ConstraintFactor() = default;
  virtual Eigen::VectorXd solve(const Eigen::VectorXd& b) const = 0;            // Js x = b
  virtual Eigen::VectorXd solve_transpose(const Eigen::VectorXd& b) const = 0;  // Js^T x = b
  // Reciprocal condition number estimate in the 1-norm (Hager-Higham, as LAPACK's dgecon and
  // Eigen's rcond()); 0 when singular.
  virtual double rcond() const = 0;
  // Sign of det Js (0 when a pivot is exactly zero in the sparse kind).
  virtual double det_sign() const = 0;
  // det Js / prod_k norms[k] (norms: the column norms of Js), 0 when a norm is 0.
  virtual double det_over(const Eigen::VectorXd& norms) const = 0;
};

// The Jacobian's structure for the sparse kind: the CSC pattern of Js and, per entry that the
// Jacobian assembly emits (in its fixed order), where its value goes and its scale factor.
class SparsePattern : public std::enable_shared_from_this<SparsePattern> {
 public:
  // rows x rows matrix with entries (row[k], col[k]) in emission order k; scale[k] multiplies the
  // k-th emitted value (Dr and Dc). Analyses the pattern (KLU).
  SparsePattern(int rows, const std::vector<int>& row, const std::vector<int>& col, const std::vector<double>& scale);
  ~SparsePattern();
  SparsePattern(const SparsePattern&) = delete;
  SparsePattern& operator=(const SparsePattern&) = delete;
  int rows() const { return n_; }
  int emitted() const { return static_cast<int>(slot_.size()); }
  // Factors the matrix whose k-th emitted (unscaled) value is values[k]. The pattern must be held
  // by a shared_ptr (each factor keeps it alive).
  std::shared_ptr<const ConstraintFactor> factor(const double* values) const;

 private:
  friend class KluFactor;
  int n_ = 0;
  std::vector<int> Ap_, Ai_;
  std::vector<int> slot_;       // per emitted entry: its index in the CSC values
  std::vector<double> scale_;   // per emitted entry
  void* symbolic_ = nullptr;    // klu_symbolic
};

std::shared_ptr<const ConstraintFactor> dense_constraint_factor(const Eigen::MatrixXd& Js);

}  // namespace flexlink
