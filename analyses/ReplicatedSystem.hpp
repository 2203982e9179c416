#pragma once
// m copies of one SecondOrderSystem side by side, so that one pass of an integrator over one time
// interval propagates m initial states at once (the columns of a monodromy matrix and a particular
// solution, docs/analyses.md). All copies share the base system's coefficients: one set_time()
// evaluates the mechanism once for all of them.
//
// Layout: entry i of copy c is at index i m + c (m = copies), so a vector of the replicated system
// read row-major is the n x m matrix of the copies' vectors (n = base size), row i holding entry i
// of every copy contiguously: every product and solve then runs over the copies in its innermost,
// contiguous loop. The pattern is the base pattern with every entry (i, j) repeated as (i m + c,
// j m + c) for every copy c; the values of column j m + c are those of the base's column j.
// Copy 0 carries the base load F(t) when `forced`; every other copy (and copy 0 when not forced) is
// homogeneous, F = 0, so it propagates the linear part of the map only.
#include <memory>
#include <vector>

#include "core/LinearSolver.hpp"
#include "core/SecondOrderSystem.hpp"

namespace flexlink {

class ReplicatedSystem final : public SecondOrderSystem {
 public:
  // The base system must outlive this one; copies >= 1.
  ReplicatedSystem(SecondOrderSystem& base, int copies, bool forced);

  int copies() const { return copies_; }
  Eigen::Index base_size() const { return n_; }

  Eigen::Index size() const override { return n_ * copies_; }
  bool symmetric() const override { return base_.symmetric(); }
  void set_time(double t) override { base_.set_time(t); }
  double time() const override { return base_.time(); }
  const SparseMatrix& pattern() const override { return pattern_; }
  void assemble(double cM, double cC, double cK, SparseMatrix& H) const override;
  // One product with the assembled base matrix for all copies (its zero entries skipped).
  void apply(double cM, double cC, double cK, const Vector& x, Vector& y) const override;
  void load(Vector& F) const override;
  std::uint64_t matrix_revision() const override { return base_.matrix_revision(); }
  bool has_damping() const override { return base_.has_damping(); }
  bool mass_is_diagonal() const override { return base_.mass_is_diagonal(); }
  void mass_diagonal(Vector& d) const override;

 private:
  // scratch_ = cM M + cC C + cK K of the base at its current matrices (cached).
  void base_matrix(double cM, double cC, double cK) const;
  // scratch_'s non-zero entries row by row in nz_start_ / nz_column_ / nz_value_ (columns scaled by
  // the copies), for apply(); assemble() does not need them.
  void compact_rows() const;

  SecondOrderSystem& base_;
  int copies_;
  bool forced_;
  Eigen::Index n_;
  SparseMatrix pattern_;
  mutable SparseMatrix scratch_;
  mutable bool cached_ = false, compact_ = false;
  mutable double cM_ = 0, cC_ = 0, cK_ = 0;
  mutable std::uint64_t revision_ = 0;
  mutable Vector base_vector_;
  std::vector<int> row_start_, row_column_, row_value_;  // the base pattern by rows
  mutable std::vector<int> nz_start_, nz_column_;
  mutable std::vector<double> nz_value_;
};

// The solver to pair with a ReplicatedSystem: it factors only copy 0's block of H (all copies are
// equal by construction) with the inner solver and solves every copy with that one factorization,
// in one multi-right-hand-side solve (LinearSolver::solve_many). Contract: every matrix it is given
// has a ReplicatedSystem's layout for `copies`.
class ReplicatedSolver final : public LinearSolver {
 public:
  ReplicatedSolver(std::unique_ptr<LinearSolver> inner, int copies);
  std::string name() const override { return inner_->name(); }
  bool needs_spd() const override { return inner_->needs_spd(); }
  void analyze(const SparseMatrix& A) override;
  void factorize(const SparseMatrix& A) override;
  void solve(const Vector& b, Vector& x) override;
  std::unique_ptr<LinearSolver> clone() const override {
    return std::make_unique<ReplicatedSolver>(inner_->clone(), copies_);
  }

 private:
  std::unique_ptr<LinearSolver> inner_;
  int copies_;
  SparseMatrix base_;
  std::vector<int> base_values_;  // per value of base_: its index in the replicated matrix's values
};

}  // namespace flexlink
