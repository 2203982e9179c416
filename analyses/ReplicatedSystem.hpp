#pragma once
// m copies of one SecondOrderSystem side by side, so that one pass of an integrator over one time
// interval propagates m initial states at once (the columns of a monodromy matrix and a particular
// solution, docs/analyses.md). All copies share the base system's coefficients: one set_time()
// evaluates the mechanism once for all of them.
//
// Widths: row i of the base holds the first w_i copies (1 <= w_i <= m, all m by default); copy c
// lives on the rows with c < w_i only, which must be a union of the base's independent diagonal
// blocks (rows that the pattern couples have equal widths; checked). A block that a copy would
// carry only as zeros (the monodromy columns of a smaller block) so costs nothing.
// Layout: row i's copies are contiguous, entry i of copy c at index(i, c) = start_i + c with
// start_i = w_0 + ... + w_{i-1} (i m + c when every width is m): every product and solve runs over
// the copies of a row in its innermost, contiguous loop. The pattern is the base pattern with every
// entry (i, j) repeated as (index(i, c), index(j, c)) for every copy c < w_i = w_j; the values of
// column index(j, c) are those of the base's column j.
// Copy 0 carries the base load F(t) when `forced`; every other copy (and copy 0 when not forced) is
// homogeneous, F = 0, so it propagates the linear part of the map only.
#include <memory>
#include <vector>

#include "core/LinearSolver.hpp"
#include "core/SecondOrderSystem.hpp"

namespace flexlink {

class ReplicatedSystem final : public SecondOrderSystem {
 public:
  // The base system must outlive this one; copies >= 1; widths empty (every row all copies) or one
  // per base row. Throws std::invalid_argument when the widths are out of range or differ on rows
  // that the pattern couples.
  ReplicatedSystem(SecondOrderSystem& base, int copies, bool forced, std::vector<int> widths = {});

  int copies() const { return copies_; }
  Eigen::Index base_size() const { return n_; }
  const std::vector<int>& widths() const { return widths_; }
  // Index of entry i of copy c (c < widths()[i]) in the replicated vectors.
  Eigen::Index index(Eigen::Index i, int c) const { return start_[i] + c; }

  Eigen::Index size() const override { return start_[n_]; }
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
  // scratch_'s non-zero entries row by row in nz_start_ / nz_column_ / nz_value_ (columns as
  // start_j), for apply(); assemble() does not need them.
  void compact_rows() const;

  SecondOrderSystem& base_;
  int copies_;
  bool forced_;
  Eigen::Index n_;
  std::vector<int> widths_, start_;  // per base row; start_ has n + 1 entries
  std::vector<int> value_start_;     // per base column j: first value of its columns' run in H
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
// in one multi-right-hand-side solve (LinearSolver::solve_rows). Contract: every matrix it is given
// has the layout of a ReplicatedSystem with these copies and widths.
class ReplicatedSolver final : public LinearSolver {
 public:
  ReplicatedSolver(std::unique_ptr<LinearSolver> inner, int copies, std::vector<int> widths = {});
  std::string name() const override { return inner_->name(); }
  bool needs_spd() const override { return inner_->needs_spd(); }
  void analyze(const SparseMatrix& A) override;
  void factorize(const SparseMatrix& A) override;
  void solve(const Vector& b, Vector& x) override;
  std::unique_ptr<LinearSolver> clone() const override {
    return std::make_unique<ReplicatedSolver>(inner_->clone(), copies_, widths_);
  }

 private:
  std::unique_ptr<LinearSolver> inner_;
  int copies_;
  std::vector<int> widths_, start_;  // as the system's; empty widths: all copies, start_ from analyze()
  SparseMatrix base_;
  std::vector<int> base_values_;  // per value of base_: its index in the replicated matrix's values
};

}  // namespace flexlink
