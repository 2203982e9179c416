#include "analyses/ReplicatedSystem.hpp"

#include <algorithm>
#include <stdexcept>

namespace flexlink {

ReplicatedSystem::ReplicatedSystem(SecondOrderSystem& base, int copies, bool forced)
    : base_(base), copies_(copies), forced_(forced), n_(base.size()) {
  if (copies < 1) throw std::invalid_argument("ReplicatedSystem: copies must be at least 1");
  const SparseMatrix& P = base.pattern();
  const Eigen::Index nnz = P.nonZeros();
  pattern_.resize(n_ * copies, n_ * copies);
  pattern_.resizeNonZeros(nnz * copies);
  int* outer = pattern_.outerIndexPtr();
  int* inner = pattern_.innerIndexPtr();
  for (int c = 0; c < copies; ++c) {
    for (Eigen::Index j = 0; j < n_; ++j) outer[c * n_ + j] = static_cast<int>(c * nnz + P.outerIndexPtr()[j]);
    for (Eigen::Index q = 0; q < nnz; ++q) inner[c * nnz + q] = static_cast<int>(P.innerIndexPtr()[q] + c * n_);
  }
  outer[copies * n_] = static_cast<int>(copies * nnz);
  std::fill(pattern_.valuePtr(), pattern_.valuePtr() + nnz * copies, 0.0);
  scratch_ = P;
}

void ReplicatedSystem::base_matrix(double cM, double cC, double cK) const {
  if (cached_ && cM == cM_ && cC == cC_ && cK == cK_ && base_.matrix_revision() == revision_) return;
  base_.assemble(cM, cC, cK, scratch_);
  cM_ = cM, cC_ = cC, cK_ = cK;
  revision_ = base_.matrix_revision();
  cached_ = true;
}

void ReplicatedSystem::assemble(double cM, double cC, double cK, SparseMatrix& H) const {
  base_matrix(cM, cC, cK);
  const Eigen::Index nnz = scratch_.nonZeros();
  for (int c = 0; c < copies_; ++c) std::copy(scratch_.valuePtr(), scratch_.valuePtr() + nnz, H.valuePtr() + c * nnz);
}

void ReplicatedSystem::apply(double cM, double cC, double cK, const Vector& x, Vector& y) const {
  base_matrix(cM, cC, cK);
  // Compressed-column product copy by copy: each copy's slice stays in cache (measured 2x faster
  // than Eigen's generic sparse-times-dense product at the seed's sizes, bench/bench_steady).
  y.resize(size());
  const int* outer = scratch_.outerIndexPtr();
  const int* inner = scratch_.innerIndexPtr();
  const double* value = scratch_.valuePtr();
  for (int c = 0; c < copies_; ++c) {
    const double* xc = x.data() + c * n_;
    double* yc = y.data() + c * n_;
    std::fill(yc, yc + n_, 0.0);
    for (Eigen::Index j = 0; j < n_; ++j) {
      const double xj = xc[j];
      for (int q = outer[j]; q < outer[j + 1]; ++q) yc[inner[q]] += value[q] * xj;
    }
  }
}

void ReplicatedSystem::load(Vector& F) const {
  F.setZero(size());
  if (!forced_) return;
  base_.load(base_vector_);
  F.head(n_) = base_vector_;
}

void ReplicatedSystem::mass_diagonal(Vector& d) const {
  base_.mass_diagonal(base_vector_);
  d.resize(size());
  for (int c = 0; c < copies_; ++c) d.segment(c * n_, n_) = base_vector_;
}

ReplicatedSolver::ReplicatedSolver(std::unique_ptr<LinearSolver> inner, int copies)
    : inner_(std::move(inner)), copies_(copies) {}

void ReplicatedSolver::analyze(const SparseMatrix& A) {
  const Eigen::Index n = A.cols() / copies_;
  const int nnz = A.outerIndexPtr()[n];
  base_.resize(n, n);
  base_.resizeNonZeros(nnz);
  std::copy(A.outerIndexPtr(), A.outerIndexPtr() + n + 1, base_.outerIndexPtr());
  std::copy(A.innerIndexPtr(), A.innerIndexPtr() + nnz, base_.innerIndexPtr());
  std::copy(A.valuePtr(), A.valuePtr() + nnz, base_.valuePtr());
  inner_->analyze(base_);
}

void ReplicatedSolver::factorize(const SparseMatrix& A) {
  std::copy(A.valuePtr(), A.valuePtr() + base_.nonZeros(), base_.valuePtr());
  const long before = inner_->factorizations();
  inner_->factorize(base_);
  if (inner_->factorizations() != before) ++factorizations_;
}

void ReplicatedSolver::solve(const Vector& b, Vector& x) {
  const Eigen::Index n = base_.cols();
  x.resize(b.size());
  for (int c = 0; c < copies_; ++c) {
    b_ = b.segment(c * n, n);
    inner_->solve(b_, x_);
    x.segment(c * n, n) = x_;
  }
}

}  // namespace flexlink
