#include "analyses/ReplicatedSystem.hpp"

#include <algorithm>
#include <stdexcept>

namespace flexlink {

namespace {

// y_i = sum over the row's entries of v x_j for W consecutive copies, the sums kept in registers.
template <int W>
void row_product(const int* column, const double* value, int entries, const double* x, double* y) {
  double sum[W] = {};
  for (int p = 0; p < entries; ++p) {
    const double v = value[p];
    const double* xj = x + column[p];
    for (int c = 0; c < W; ++c) sum[c] += v * xj[c];
  }
  for (int c = 0; c < W; ++c) y[c] = sum[c];
}

// `copies` copies of the L values at `run`, back to back from `out`.
template <int L>
void repeat_run(const double* run, int copies, double* out) {
  double v[L];
  for (int q = 0; q < L; ++q) v[q] = run[q];
  for (int c = 0; c < copies; ++c, out += L)
    for (int q = 0; q < L; ++q) out[q] = v[q];
}

}  // namespace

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
  // The base pattern by rows: for row i, its entries' columns (scaled by the copies) and their
  // indices in the value array, in increasing column order.
  row_start_.assign(n_ + 1, 0);
  for (Eigen::Index q = 0; q < nnz; ++q) ++row_start_[base_inner[q] + 1];
  for (Eigen::Index i = 0; i < n_; ++i) row_start_[i + 1] += row_start_[i];
  row_column_.resize(nnz);
  row_value_.resize(nnz);
  std::vector<int> next(row_start_.begin(), row_start_.end() - 1);
  for (Eigen::Index j = 0; j < n_; ++j)
    for (int q = base_outer[j]; q < base_outer[j + 1]; ++q) {
      const int p = next[base_inner[q]]++;
      row_column_[p] = static_cast<int>(j * copies);
      row_value_[p] = q;
    }
  nz_start_.resize(n_ + 1);
  nz_column_.resize(nnz);
  nz_value_.resize(nnz);
}

void ReplicatedSystem::base_matrix(double cM, double cC, double cK) const {
  if (cached_ && cM == cM_ && cC == cC_ && cK == cK_ && base_.matrix_revision() == revision_) return;
  base_.assemble(cM, cC, cK, scratch_);
  cM_ = cM, cC_ = cC, cK_ = cK;
  revision_ = base_.matrix_revision();
  cached_ = true;
  compact_ = false;
}

void ReplicatedSystem::compact_rows() const {
  if (compact_) return;
  compact_ = true;
  // Row by row, without the zeros: a zero entry adds nothing to a finite product (a diagonal mass
  // in a banded pattern costs its diagonal only).
  const double* value = scratch_.valuePtr();
  int count = 0;
  for (Eigen::Index i = 0; i < n_; ++i) {
    nz_start_[i] = count;
    for (int p = row_start_[i]; p < row_start_[i + 1]; ++p)
      if (const double v = value[row_value_[p]]; v != 0.0) {
        nz_column_[count] = row_column_[p];
        nz_value_[count] = v;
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
  // The runs are a few entries long, too short for a library copy per run: the usual lengths of a
  // banded pattern's columns are copied with their length known at compile time.
  for (Eigen::Index j = 0; j < n_; ++j) {
    const int length = outer[j + 1] - outer[j];
    const double* column = value + outer[j];
    double* at = out + static_cast<std::ptrdiff_t>(copies_) * outer[j];
    switch (length) {
      case 3: repeat_run<3>(column, copies_, at); break;
      case 4: repeat_run<4>(column, copies_, at); break;
      case 5: repeat_run<5>(column, copies_, at); break;
      case 6: repeat_run<6>(column, copies_, at); break;
      case 7: repeat_run<7>(column, copies_, at); break;
      default:
        for (int c = 0; c < copies_; ++c, at += length)
          for (int q = 0; q < length; ++q) at[q] = column[q];
    }
  }
}

void ReplicatedSystem::apply(double cM, double cC, double cK, const Vector& x, Vector& y) const {
  base_matrix(cM, cC, cK);
  compact_rows();
  // Row by row over all copies at once (the rows of the n x m matrix of copies are contiguous).
  // Every y entry is 0 + its row's products in increasing column order: the sums of the
  // compressed-column product copy by copy, bit for bit.
  const int m = copies_;
  y.resize(size());
  const double* xd = x.data();
  double* yd = y.data();
  for (Eigen::Index i = 0; i < n_; ++i) {
    const int first = nz_start_[i], entries = nz_start_[i + 1] - first;
    const int* column = nz_column_.data() + first;
    const double* value = nz_value_.data() + first;
    double* yi = yd + i * m;
    int c = 0;
    for (; c + 8 <= m; c += 8) row_product<8>(column, value, entries, xd + c, yi + c);
    for (; c + 2 <= m; c += 2) row_product<2>(column, value, entries, xd + c, yi + c);
    for (; c < m; ++c) row_product<1>(column, value, entries, xd + c, yi + c);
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
