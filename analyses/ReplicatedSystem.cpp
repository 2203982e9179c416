#include "analyses/ReplicatedSystem.hpp"

#include <algorithm>
#include <stdexcept>

namespace flexlink {

ReplicatedSystem::ReplicatedSystem(SecondOrderSystem& base, int copies, bool forced)
    : base_(base), copies_(copies), forced_(forced), n_(base.size()) {
  if (copies < 1) throw std::invalid_argument("ReplicatedSystem: copies must be at least 1");
  const SparseMatrix& P = base.pattern();
  const Eigen::Index nnz = P.nonZeros();
  const int* base_outer = P.outerIndexPtr();
  const int* base_inner = P.innerIndexPtr();
  pattern_.resize(n_ * copies, n_ * copies);
  pattern_.resizeNonZeros(nnz * copies);
  int* outer = pattern_.outerIndexPtr();
  int* inner = pattern_.innerIndexPtr();
  for (Eigen::Index j = 0; j < n_; ++j) {
    const int length = base_outer[j + 1] - base_outer[j];
    for (int c = 0; c < copies; ++c) {
      const int at = copies * base_outer[j] + c * length;
      outer[j * copies + c] = at;
      for (int q = 0; q < length; ++q) inner[at + q] = base_inner[base_outer[j] + q] * copies + c;
    }
  }
  outer[n_ * copies] = static_cast<int>(nnz * copies);
  std::fill(pattern_.valuePtr(), pattern_.valuePtr() + nnz * copies, 0.0);
  scratch_ = P;
  nz_start_.resize(n_ + 1);
  nz_row_.resize(nnz);
  nz_value_.resize(nnz);
}

void ReplicatedSystem::base_matrix(double cM, double cC, double cK) const {
  if (cached_ && cM == cM_ && cC == cC_ && cK == cK_ && base_.matrix_revision() == revision_) return;
  base_.assemble(cM, cC, cK, scratch_);
  cM_ = cM, cC_ = cC, cK_ = cK;
  revision_ = base_.matrix_revision();
  cached_ = true;
  // A zero entry adds nothing to a finite product: a diagonal mass in a banded pattern costs its
  // diagonal only.
  const int* outer = scratch_.outerIndexPtr();
  const int* inner = scratch_.innerIndexPtr();
  const double* value = scratch_.valuePtr();
  int count = 0;
  for (Eigen::Index j = 0; j < n_; ++j) {
    nz_start_[j] = count;
    for (int q = outer[j]; q < outer[j + 1]; ++q)
      if (value[q] != 0.0) {
        nz_row_[count] = inner[q] * copies_;
        nz_value_[count] = value[q];
        ++count;
      }
  }
  nz_start_[n_] = count;
}

void ReplicatedSystem::assemble(double cM, double cC, double cK, SparseMatrix& H) const {
  base_matrix(cM, cC, cK);
  // Base column j's values, once per copy: the run of H's values of columns j m .. j m + m - 1.
  const int* outer = scratch_.outerIndexPtr();
  const double* value = scratch_.valuePtr();
  double* out = H.valuePtr();
  // A plain loop: the runs are a few entries long, too short for a library copy per run.
  for (Eigen::Index j = 0; j < n_; ++j) {
    const int length = outer[j + 1] - outer[j];
    const double* __restrict column = value + outer[j];
    double* __restrict at = out + static_cast<std::ptrdiff_t>(copies_) * outer[j];
    for (int c = 0; c < copies_; ++c, at += length)
      for (int q = 0; q < length; ++q) at[q] = column[q];
  }
}

void ReplicatedSystem::apply(double cM, double cC, double cK, const Vector& x, Vector& y) const {
  base_matrix(cM, cC, cK);
  // Compressed-column product, every entry applied to all copies at once (contiguous rows of the
  // n x m matrix of copies). Per copy the sums are formed in the same order as copy by copy.
  const int m = copies_;
  y.setZero(size());
  const double* xd = x.data();
  double* yd = y.data();
  for (Eigen::Index j = 0; j < n_; ++j) {
    const double* __restrict xj = xd + j * m;
    for (int q = nz_start_[j]; q < nz_start_[j + 1]; ++q) {
      double* __restrict yi = yd + nz_row_[q];
      const double v = nz_value_[q];
      for (int c = 0; c < m; ++c) yi[c] += v * xj[c];
    }
  }
}

void ReplicatedSystem::load(Vector& F) const {
  F.setZero(size());
  if (!forced_) return;
  base_.load(base_vector_);
  for (Eigen::Index i = 0; i < n_; ++i) F[i * copies_] = base_vector_[i];
}

void ReplicatedSystem::mass_diagonal(Vector& d) const {
  base_.mass_diagonal(base_vector_);
  d.resize(size());
  for (Eigen::Index i = 0; i < n_; ++i) d.segment(i * copies_, copies_).setConstant(base_vector_[i]);
}

ReplicatedSolver::ReplicatedSolver(std::unique_ptr<LinearSolver> inner, int copies)
    : inner_(std::move(inner)), copies_(copies) {}

void ReplicatedSolver::analyze(const SparseMatrix& A) {
  // Copy 0's block: columns j m of A, rows i m.
  const Eigen::Index n = A.cols() / copies_;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  std::vector<int> base_outer(n + 1, 0);
  base_values_.clear();
  for (Eigen::Index j = 0; j < n; ++j) {
    const int first = outer[j * copies_], last = outer[j * copies_ + 1];
    for (int q = first; q < last; ++q) base_values_.push_back(q);
    base_outer[j + 1] = base_outer[j] + (last - first);
  }
  base_.resize(n, n);
  base_.resizeNonZeros(static_cast<Eigen::Index>(base_values_.size()));
  std::copy(base_outer.begin(), base_outer.end(), base_.outerIndexPtr());
  for (std::size_t q = 0; q < base_values_.size(); ++q) {
    base_.innerIndexPtr()[q] = inner[base_values_[q]] / copies_;
    base_.valuePtr()[q] = A.valuePtr()[base_values_[q]];
  }
  inner_->analyze(base_);
}

void ReplicatedSolver::factorize(const SparseMatrix& A) {
  for (std::size_t q = 0; q < base_values_.size(); ++q) base_.valuePtr()[q] = A.valuePtr()[base_values_[q]];
  const long before = inner_->factorizations();
  inner_->factorize(base_);
  if (inner_->factorizations() != before) ++factorizations_;
}

void ReplicatedSolver::solve(const Vector& b, Vector& x) {
  const Eigen::Index n = base_.cols();
  x.resize(b.size());
  const Eigen::Map<const RowMajorMatrix> B(b.data(), n, copies_);
  Eigen::Map<RowMajorMatrix> X(x.data(), n, copies_);
  inner_->solve_many(B, X);
}

}  // namespace flexlink
