#include "core/LinearSolver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/DiagonalBlocks.hpp"
#include "core/Error.hpp"

#include <fmt/format.h>

extern "C" {
// LAPACK banded Cholesky and LU (reference LAPACK, Debian liblapack-dev).
void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab, int* info);
void dpbtrs_(const char* uplo, const int* n, const int* kd, const int* nrhs, const double* ab, const int* ldab,
             double* b, const int* ldb, int* info);
void dgbtrf_(const int* m, const int* n, const int* kl, const int* ku, double* ab, const int* ldab, int* ipiv,
             int* info);
void dgbtrs_(const char* trans, const int* n, const int* kl, const int* ku, const int* nrhs, const double* ab,
             const int* ldab, const int* ipiv, double* b, const int* ldb, int* info);
}

namespace flexlink {

namespace {

// Banded Cholesky for lower bandwidth 2 in LAPACK's lower band storage (ld = 3), the load form's
// pentadiagonal links. Same arithmetic as dpbtrf, without its per-column BLAS calls, which cost
// ~230 instructions per row at this bandwidth (docs/performance.md). The reciprocal diagonal is kept
// for the solve. Returns false when a pivot is not positive.
// n >= 3. Band entries beyond the matrix (the last columns' sub-diagonals) are read as written by
// the caller (zero) and never used.
bool pentadiagonal_cholesky(int n, double* ab, double* inv_diag) {
  double l1 = 0, l2 = 0, l21 = 0;  // L(j, j-1), L(j, j-2), L(j+1, j-1) for the current j
  for (int j = 0; j < n; ++j) {
    double* c = ab + 3 * j;
    const double d = c[0] - l1 * l1 - l2 * l2;
    if (!(d > 0)) return false;
    const double ljj = std::sqrt(d), inv = 1.0 / ljj;
    c[0] = ljj;
    inv_diag[j] = inv;
    c[1] = (c[1] - l21 * l1) * inv;  // L(j+1, j)
    c[2] *= inv;                     // L(j+2, j)
    l2 = l21, l1 = c[1], l21 = c[2];
  }
  return true;
}

void pentadiagonal_solve(int n, const double* ab, const double* inv_diag, double* x) {
  x[0] *= inv_diag[0];  // L y = b
  x[1] = (x[1] - ab[1] * x[0]) * inv_diag[1];
  for (int j = 2; j < n; ++j) x[j] = (x[j] - ab[3 * j - 2] * x[j - 1] - ab[3 * j - 4] * x[j - 2]) * inv_diag[j];
  x[n - 1] *= inv_diag[n - 1];  // L^T x = y
  x[n - 2] = (x[n - 2] - ab[3 * (n - 2) + 1] * x[n - 1]) * inv_diag[n - 2];
  for (int j = n - 3; j >= 0; --j) x[j] = (x[j] - ab[3 * j + 1] * x[j + 1] - ab[3 * j + 2] * x[j + 2]) * inv_diag[j];
}

// pentadiagonal_solve for m right-hand sides stored row by row (b[j m + c], x likewise; x may be
// b): the same operations in the same order for every column, with the columns of one row in the
// innermost loop (independent, contiguous) instead of one column's chain of dependent rows. The
// forward sweep reads b, so x needs no copy of it first.
void pentadiagonal_solve_many(int n, const double* ab, const double* inv_diag, const double* b, double* x, int m) {
  auto row = [x, m](int j) { return x + static_cast<std::ptrdiff_t>(j) * m; };
  auto rhs = [b, m](int j) { return b + static_cast<std::ptrdiff_t>(j) * m; };
  {
    double* x0 = row(0);
    double* x1 = row(1);
    const double* b0 = rhs(0);
    const double* b1 = rhs(1);
    const double i0 = inv_diag[0], i1 = inv_diag[1], l = ab[1];
    for (int c = 0; c < m; ++c) x0[c] = b0[c] * i0;
    for (int c = 0; c < m; ++c) x1[c] = (b1[c] - l * x0[c]) * i1;
  }
  for (int j = 2; j < n; ++j) {
    double* xj = row(j);
    const double* bj = rhs(j);
    const double* x1 = row(j - 1);
    const double* x2 = row(j - 2);
    const double l1 = ab[3 * j - 2], l2 = ab[3 * j - 4], inv = inv_diag[j];
    for (int c = 0; c < m; ++c) xj[c] = (bj[c] - l1 * x1[c] - l2 * x2[c]) * inv;
  }
  {
    double* xl = row(n - 1);
    double* xp = row(n - 2);
    const double il = inv_diag[n - 1], ip = inv_diag[n - 2], l = ab[3 * (n - 2) + 1];
    for (int c = 0; c < m; ++c) xl[c] *= il;
    for (int c = 0; c < m; ++c) xp[c] = (xp[c] - l * xl[c]) * ip;
  }
  for (int j = n - 3; j >= 0; --j) {
    double* __restrict xj = row(j);
    const double* __restrict x1 = row(j + 1);
    const double* __restrict x2 = row(j + 2);
    const double l1 = ab[3 * j + 1], l2 = ab[3 * j + 2], inv = inv_diag[j];
    for (int c = 0; c < m; ++c) xj[c] = (xj[c] - l1 * x1[c] - l2 * x2[c]) * inv;
  }
}

// Banded factorization of each diagonal block; see the header.
class BandedSolver final : public LinearSolver {
 public:
  explicit BandedSolver(bool symmetric) : symmetric_(symmetric) {}
  // "banded", or "banded (LU in k of m blocks)" once a block was found not positive definite.
  std::string name() const override {
    const auto lu = std::count_if(blocks_.begin(), blocks_.end(), [](const Block& k) { return !k.cholesky; });
    if (!symmetric_ || lu == 0) return "banded";
    return fmt::format("banded (LU in {} of {} blocks)", lu, blocks_.size());
  }
  bool needs_spd() const override { return false; }
  std::unique_ptr<LinearSolver> clone() const override { return std::make_unique<BandedSolver>(symmetric_); }

  void analyze(const SparseMatrix& A) override {
    blocks_.clear();
    for (const DiagonalBlock& b : diagonal_blocks(A)) {
      Block k;
      k.b = b;
      k.cholesky = symmetric_;
      k.first_value = A.outerIndexPtr()[b.offset];
      k.last_value = A.outerIndexPtr()[b.offset + b.size];
      blocks_.push_back(std::move(k));
    }
    for (Block& k : blocks_) layout(k, A);
  }

  void factorize(const SparseMatrix& A) override {
    bool any = false;
    for (Block& k : blocks_) {
      const double* v = A.valuePtr() + k.first_value;
      const std::size_t count = static_cast<std::size_t>(k.last_value - k.first_value);
      // Changing values usually differ at the first entry: the comparison exits early.
      if (k.factored && std::equal(v, v + count, k.values.data())) continue;
      any = true;
      if (k.cholesky && !factor_cholesky(k, v)) {
        k.cholesky = false;  // not positive definite: banded LU for this block from now on
        layout(k, A);
      }
      if (!k.cholesky) factor_lu(k, v);
      k.factored = true;
    }
    if (any) ++factorizations_;
  }

  void solve(const Vector& b, Vector& x) override {
    x = b;
    const int one = 1;
    for (const Block& k : blocks_) {
      int info = 0;
      double* xb = x.data() + k.b.offset;
      if (k.cholesky && k.kernel)
        pentadiagonal_solve(k.b.size, k.band.data(), k.inv_diag.data(), xb);
      else if (k.cholesky)
        dpbtrs_("L", &k.b.size, &k.b.lower, &one, k.band.data(), &k.ld, xb, &k.b.size, &info);
      else
        dgbtrs_("N", &k.b.size, &k.b.lower, &k.b.upper, &one, k.band.data(), &k.ld, k.pivots.data(), xb,
                &k.b.size, &info);
    }
  }

  // Every row of a block has the same width (the contract), so a block is a size x m row-major
  // matrix at start[offset].
  void solve_rows(const double* b, double* x, const std::vector<int>& start) override {
    using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    for (const Block& k : blocks_) {
      const int at = start[k.b.offset], m = start[k.b.offset + 1] - at;
      double* xb = x + at;
      if (k.cholesky && k.kernel) {
        pentadiagonal_solve_many(k.b.size, k.band.data(), k.inv_diag.data(), b + at, xb, m);
        continue;
      }
      // LAPACK wants the right-hand sides column by column: through a transposed copy.
      Eigen::Map<RowMajorMatrix> rows(xb, k.b.size, m);
      columns_ = Eigen::Map<const RowMajorMatrix>(b + at, k.b.size, m);
      int info = 0;
      if (k.cholesky)
        dpbtrs_("L", &k.b.size, &k.b.lower, &m, k.band.data(), &k.ld, columns_.data(), &k.b.size, &info);
      else
        dgbtrs_("N", &k.b.size, &k.b.lower, &k.b.upper, &m, k.band.data(), &k.ld, k.pivots.data(),
                columns_.data(), &k.b.size, &info);
      rows = columns_;
    }
  }

 private:
  struct Block {
    DiagonalBlock b;
    bool cholesky = true, factored = false, full = false;
    bool kernel = false;  // Cholesky by pentadiagonal_cholesky (bandwidth 2, size >= 3)
    int first_value = 0, last_value = 0;  // range of the block's entries in A's value array
    int ld = 0;
    std::vector<int> slot;       // per entry of the block: index into band, -1 = unused (upper part)
    std::vector<double> band, values, inv_diag;
    std::vector<int> pivots;
  };

  // Where each entry of the block goes in LAPACK's band storage (column-major).
  void layout(Block& k, const SparseMatrix& A) {
    const DiagonalBlock& b = k.b;
    k.ld = k.cholesky ? b.lower + 1 : 2 * b.lower + b.upper + 1;
    k.band.assign(static_cast<std::size_t>(k.ld) * b.size, 0.0);
    k.slot.clear();
    for (int j = b.offset; j < b.offset + b.size; ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
        const int i = static_cast<int>(it.row()) - b.offset, c = j - b.offset;
        if (k.cholesky)
          k.slot.push_back(i >= c ? (i - c) + c * k.ld : -1);
        else
          k.slot.push_back(b.lower + b.upper + i - c + c * k.ld);
      }
    if (!k.cholesky) k.pivots.resize(b.size);
    std::size_t in_band = 0;  // entries of the band inside the matrix
    for (int c = 0; c < b.size; ++c) in_band += std::min(b.lower, b.size - 1 - c) + 1;
    k.full = k.cholesky && std::count_if(k.slot.begin(), k.slot.end(), [](int s) { return s >= 0; }) ==
                               static_cast<std::ptrdiff_t>(in_band);
    k.kernel = k.cholesky && b.lower == 2 && b.size >= 3;
    k.factored = false;
  }

  // Copies the block's values (kept to detect changes) and scatters them into band storage. The
  // factorization overwrites the band: positions the pattern does not fill are reset first; a full
  // band (the pentadiagonal links) has none in Cholesky storage.
  void scatter(Block& k, const double* v) {
    if (!k.full) std::fill(k.band.begin(), k.band.end(), 0.0);
    k.values.resize(k.slot.size());
    for (std::size_t q = 0; q < k.slot.size(); ++q) {
      k.values[q] = v[q];
      if (k.slot[q] >= 0) k.band[k.slot[q]] = v[q];
    }
  }

  bool factor_cholesky(Block& k, const double* v) {
    scatter(k, v);
    if (k.kernel) {
      k.inv_diag.resize(k.b.size);
      return pentadiagonal_cholesky(k.b.size, k.band.data(), k.inv_diag.data());
    }
    int info = 0;
    dpbtrf_("L", &k.b.size, &k.b.lower, k.band.data(), &k.ld, &info);
    return info == 0;
  }

  void factor_lu(Block& k, const double* v) {
    scatter(k, v);
    int info = 0;
    dgbtrf_(&k.b.size, &k.b.size, &k.b.lower, &k.b.upper, k.band.data(), &k.ld, k.pivots.data(), &info);
    if (info != 0) throw NumericalError("banded: the matrix is singular");
  }

  bool symmetric_;
  std::vector<Block> blocks_;
  Eigen::MatrixXd columns_;  // solve_rows' column-major scratch for LAPACK
};

// Adapts one of Eigen's sparse factorizations (analyzePattern / factorize / solve / info).
template <class Factorization>
class EigenSparseSolver final : public LinearSolver {
 public:
  EigenSparseSolver(std::string name, bool spd) : name_(std::move(name)), spd_(spd) {}
  std::string name() const override { return name_; }
  bool needs_spd() const override { return spd_; }
  std::unique_ptr<LinearSolver> clone() const override { return std::make_unique<EigenSparseSolver>(name_, spd_); }
  void analyze(const SparseMatrix& A) override { f_.analyzePattern(A); }
  void factorize(const SparseMatrix& A) override {
    f_.factorize(A);
    ++factorizations_;
    if (f_.info() != Eigen::Success)
      throw NumericalError(name_ + (spd_ ? ": the matrix is not positive definite"
                                          : ": the matrix is singular"));
  }
  void solve(const Vector& b, Vector& x) override { x = f_.solve(b); }

 private:
  std::string name_;
  bool spd_;
  Factorization f_;
};

class DenseSolver final : public LinearSolver {
 public:
  std::string name() const override { return "dense"; }
  bool needs_spd() const override { return false; }
  std::unique_ptr<LinearSolver> clone() const override { return std::make_unique<DenseSolver>(); }
  void analyze(const SparseMatrix&) override {}
  void factorize(const SparseMatrix& A) override {
    dense_ = A;
    lu_.compute(dense_);
    ++factorizations_;
    if (!(std::abs(lu_.determinant()) > 0)) throw NumericalError("dense: the matrix is singular");
  }
  void solve(const Vector& b, Vector& x) override { x = lu_.solve(b); }

 private:
  Eigen::MatrixXd dense_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

using Cholmod = EigenSparseSolver<Eigen::CholmodSimplicialLLT<SparseMatrix, Eigen::Lower>>;
using Umfpack = EigenSparseSolver<Eigen::UmfPackLU<SparseMatrix>>;
using SparseLu = EigenSparseSolver<Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>>>;

// Picks in analyze(), from the pattern: banded when every diagonal block is narrow-banded, so
// that band storage stays within 4x the entries (measured fastest at every size, bench/); else
// CHOLMOD for symmetric systems (UMFPACK for good if CHOLMOD finds H not positive definite) and
// UMFPACK otherwise.
class AutoSolver final : public LinearSolver {
 public:
  explicit AutoSolver(bool symmetric) : symmetric_(symmetric) {}
  std::string name() const override { return active_ ? active_->name() + note_ + " (auto)" : "none needed (auto)"; }
  bool needs_spd() const override { return false; }
  std::unique_ptr<LinearSolver> clone() const override { return std::make_unique<AutoSolver>(symmetric_); }
  void analyze(const SparseMatrix& A) override {
    pattern_ = A;
    std::size_t band = 0;
    for (const DiagonalBlock& b : diagonal_blocks(A))
      band += static_cast<std::size_t>(b.size) * (2 * b.lower + b.upper + 1);
    if (band <= 4 * static_cast<std::size_t>(A.nonZeros()))
      active_ = std::make_unique<BandedSolver>(symmetric_);
    else if (symmetric_)
      active_ = std::make_unique<Cholmod>("cholmod", true);
    else
      active_ = std::make_unique<Umfpack>("umfpack", false);
    active_->analyze(A);
  }
  void factorize(const SparseMatrix& A) override {
    const long before = active_->factorizations();
    try {
      active_->factorize(A);
    } catch (const NumericalError&) {
      if (!active_->needs_spd()) throw;
      active_ = std::make_unique<Umfpack>("umfpack", false);
      note_ = ", after cholmod found H not positive definite";
      active_->analyze(pattern_);
      active_->factorize(A);
    }
    if (active_->factorizations() != before) ++factorizations_;
  }
  void solve(const Vector& b, Vector& x) override { active_->solve(b, x); }
  void solve_rows(const double* b, double* x, const std::vector<int>& start) override {
    active_->solve_rows(b, x, start);
  }

 private:
  bool symmetric_;
  std::unique_ptr<LinearSolver> active_;
  std::string note_;
  SparseMatrix pattern_;
};

}  // namespace

void LinearSolver::solve_rows(const double* b, double* x, const std::vector<int>& start) {
  const Eigen::Index n = static_cast<Eigen::Index>(start.size()) - 1;
  int copies = 0;
  for (Eigen::Index i = 0; i < n; ++i) copies = std::max(copies, start[i + 1] - start[i]);
  rows_b_.resize(n);
  for (int c = 0; c < copies; ++c) {
    for (Eigen::Index i = 0; i < n; ++i) rows_b_[i] = c < start[i + 1] - start[i] ? b[start[i] + c] : 0.0;
    solve(rows_b_, rows_x_);
    for (Eigen::Index i = 0; i < n; ++i)
      if (c < start[i + 1] - start[i]) x[start[i] + c] = rows_x_[i];
  }
}

std::unique_ptr<LinearSolver> make_linear_solver(const std::string& type, bool symmetric) {
  if (type == "auto") return std::make_unique<AutoSolver>(symmetric);
  if (type == "cholmod") {
    if (!symmetric)
      throw InputError("solver.type", "cholmod needs a symmetric system; the moment form is not (use umfpack)");
    return std::make_unique<Cholmod>("cholmod", true);
  }
  if (type == "umfpack") return std::make_unique<Umfpack>("umfpack", false);
  if (type == "sparse_lu") return std::make_unique<SparseLu>("sparse_lu", false);
  if (type == "dense") return std::make_unique<DenseSolver>();
  if (type == "banded") return std::make_unique<BandedSolver>(symmetric);
  throw InputError("solver.type", "unknown solver '" + type + "'");
}

}  // namespace flexlink
