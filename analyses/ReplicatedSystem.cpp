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

ReplicatedSystem::ReplicatedSystem(SecondOrderSystem& base, int copies, bool forced, std::vector<int> widths)
    : base_(base), copies_(copies), forced_(forced), n_(base.size()), widths_(std::move(widths)) {
  if (copies < 1) throw std::invalid_argument("ReplicatedSystem: copies must be at least 1");
  if (widths_.empty()) widths_.assign(n_, copies);
  if (static_cast<Eigen::Index>(widths_.size()) != n_)
    throw std::invalid_argument("ReplicatedSystem: one width per row of the base");
  for (int w : widths_)
    if (w < 1 || w > copies) throw std::invalid_argument("ReplicatedSystem: a width outside 1 .. copies");
  const SparseMatrix& P = base.pattern();
  const Eigen::Index nnz = P.nonZeros();
  const int* base_outer = P.outerIndexPtr();
  const int* base_inner = P.innerIndexPtr();
  for (Eigen::Index j = 0; j < n_; ++j)
    for (int q = base_outer[j]; q < base_outer[j + 1]; ++q)
      if (widths_[base_inner[q]] != widths_[j])
        throw std::invalid_argument("ReplicatedSystem: coupled rows with different widths");
  start_.assign(n_ + 1, 0);
  value_start_.assign(n_ + 1, 0);
  for (Eigen::Index j = 0; j < n_; ++j) {
    start_[j + 1] = start_[j] + widths_[j];
    value_start_[j + 1] = value_start_[j] + widths_[j] * (base_outer[j + 1] - base_outer[j]);
  }
  const Eigen::Index size = start_[n_];
  pattern_.resize(size, size);
  pattern_.resizeNonZeros(value_start_[n_]);
  int* outer = pattern_.outerIndexPtr();
  int* inner = pattern_.innerIndexPtr();
  for (Eigen::Index j = 0; j < n_; ++j) {
    const int length = base_outer[j + 1] - base_outer[j];
    for (int c = 0; c < widths_[j]; ++c) {
      const int at = value_start_[j] + c * length;
      outer[start_[j] + c] = at;
      for (int q = 0; q < length; ++q) inner[at + q] = start_[base_inner[base_outer[j] + q]] + c;
    }
  }
  outer[size] = value_start_[n_];
  std::fill(pattern_.valuePtr(), pattern_.valuePtr() + value_start_[n_], 0.0);
  scratch_ = P;
  // The base pattern by rows: for row i, its entries' columns (as start_j) and their indices in the
  // value array, in increasing column order.
  row_start_.assign(n_ + 1, 0);
  for (Eigen::Index q = 0; q < nnz; ++q) ++row_start_[base_inner[q] + 1];
  for (Eigen::Index i = 0; i < n_; ++i) row_start_[i + 1] += row_start_[i];
  row_column_.resize(nnz);
  row_value_.resize(nnz);
  std::vector<int> next(row_start_.begin(), row_start_.end() - 1);
  for (Eigen::Index j = 0; j < n_; ++j)
    for (int q = base_outer[j]; q < base_outer[j + 1]; ++q) {
      const int p = next[base_inner[q]]++;
      row_column_[p] = start_[j];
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
  // Base column j's values, once per copy: the run of H's values of columns index(j, 0 .. w_j - 1).
  const int* outer = scratch_.outerIndexPtr();
  const double* value = scratch_.valuePtr();
  double* out = H.valuePtr();
  // The runs are a few entries long, too short for a library copy per run: the usual lengths of a
  // banded pattern's columns are copied with their length known at compile time.
  for (Eigen::Index j = 0; j < n_; ++j) {
    const int length = outer[j + 1] - outer[j], w = widths_[j];
    const double* column = value + outer[j];
    double* at = out + value_start_[j];
    switch (length) {
      case 3: repeat_run<3>(column, w, at); break;
      case 4: repeat_run<4>(column, w, at); break;
      case 5: repeat_run<5>(column, w, at); break;
      case 6: repeat_run<6>(column, w, at); break;
      case 7: repeat_run<7>(column, w, at); break;
      default:
        for (int c = 0; c < w; ++c, at += length)
          for (int q = 0; q < length; ++q) at[q] = column[q];
    }
  }
}

void ReplicatedSystem::apply(double cM, double cC, double cK, const Vector& x, Vector& y) const {
  y.resize(size());
  if (cC == 0.0 && cK == 0.0 && base_.mass_is_diagonal()) {
    // The mass alone, diagonal (Newmark's M product every step): y = (cM d_i) x row by row, without
    // assembling and compacting the base matrix. The product the general path forms is the same
    // number: the row's one non-zero entry, cM d_i, times x.
    base_.mass_diagonal(base_vector_);
    for (Eigen::Index i = 0; i < n_; ++i) {
      const double v = cM * base_vector_[i];
      const double* xi = x.data() + start_[i];
      double* yi = y.data() + start_[i];
      for (int c = 0; c < widths_[i]; ++c) yi[c] = v * xi[c];
    }
    return;
  }
  base_matrix(cM, cC, cK);
  compact_rows();
  // Row by row over all copies of the row at once (contiguous; the row's entries are in columns of
  // the same width). Every y entry is 0 + its row's products in increasing column order: the sums
  // of the compressed-column product copy by copy, bit for bit.
  const double* xd = x.data();
  double* yd = y.data();
  for (Eigen::Index i = 0; i < n_; ++i) {
    const int first = nz_start_[i], entries = nz_start_[i + 1] - first, m = widths_[i];
    const int* column = nz_column_.data() + first;
    const double* value = nz_value_.data() + first;
    double* yi = yd + start_[i];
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
  for (Eigen::Index i = 0; i < n_; ++i) F[start_[i]] = base_vector_[i];
}

void ReplicatedSystem::mass_diagonal(Vector& d) const {
  base_.mass_diagonal(base_vector_);
  d.resize(size());
  for (Eigen::Index i = 0; i < n_; ++i) d.segment(start_[i], widths_[i]).setConstant(base_vector_[i]);
}

ReplicatedSolver::ReplicatedSolver(std::unique_ptr<LinearSolver> inner, int copies, std::vector<int> widths)
    : inner_(std::move(inner)), copies_(copies), widths_(std::move(widths)) {}

void ReplicatedSolver::analyze(const SparseMatrix& A) {
  // Copy 0's block: columns index(j, 0) of A, rows index(i, 0).
  const Eigen::Index n = widths_.empty() ? A.cols() / copies_ : static_cast<Eigen::Index>(widths_.size());
  start_.assign(n + 1, 0);
  for (Eigen::Index i = 0; i < n; ++i) start_[i + 1] = start_[i] + (widths_.empty() ? copies_ : widths_[i]);
  std::vector<int> row(A.rows(), -1);  // base row of each copy-0 index
  for (Eigen::Index i = 0; i < n; ++i) row[start_[i]] = static_cast<int>(i);
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  std::vector<int> base_outer(n + 1, 0);
  base_values_.clear();
  for (Eigen::Index j = 0; j < n; ++j) {
    const int first = outer[start_[j]], last = outer[start_[j] + 1];
    for (int q = first; q < last; ++q) base_values_.push_back(q);
    base_outer[j + 1] = base_outer[j] + (last - first);
  }
  base_.resize(n, n);
  base_.resizeNonZeros(static_cast<Eigen::Index>(base_values_.size()));
  std::copy(base_outer.begin(), base_outer.end(), base_.outerIndexPtr());
  for (std::size_t q = 0; q < base_values_.size(); ++q) {
    base_.innerIndexPtr()[q] = row[inner[base_values_[q]]];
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
  x.resize(b.size());
  inner_->solve_rows(b.data(), x.data(), start_);
}

}  // namespace flexlink
