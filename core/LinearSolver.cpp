#include "core/LinearSolver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>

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
void dgbcon_(const char* norm, const int* n, const int* kl, const int* ku, const double* ab, const int* ldab,
             const int* ipiv, const double* anorm, double* rcond, double* work, int* iwork, int* info);
}

namespace flexlink {

namespace {

// Singularity: factorize() refuses a matrix with an exact zero pivot or a reciprocal condition
// estimate rcond below kSingularRcond, whatever the matrix's scale or size, and names the
// estimate in its message: dense, PartialPivLU::rcond() (Hager-Higham 1-norm estimate); banded,
// per diagonal block, LAPACK's info and the pivot ratio (min/max L(j,j))^2 of the Cholesky, or
// LAPACK dgbcon's 1-norm estimate for the LU; cholmod, CHOLMOD's status and cholmod_rcond
// (min/max L(j,j))^2; umfpack, its status and Info[UMFPACK_RCOND] (min/max |U(j,j)|); sparse_lu,
// Eigen's zero-pivot failure and the Hager-Higham 1-norm estimate from its solves. A Cholesky
// pivot ratio is never below 1/cond_2(A) (lambda_min <= L(j,j)^2 <= a_jj <= lambda_max), so it
// never calls a well-conditioned matrix singular, but it may miss an ill-conditioned one; an LU's
// pivot ratio may miss even a singular one (the rounding of an exactly singular banded matrix gave
// pivots within 1:14 at n = 2000), hence the 1-norm estimates for the LUs.
// The threshold: a singular matrix's zero pivot comes out of the elimination as rounding, measured
// at 1e-16 to 9e-16 of the largest on the tests' singular matrices, just around machine epsilon
// (LAPACK dgesvx's limit); 1e-14 (45 epsilon) refuses those with margin and only matrices whose
// condition number exceeds 1e14, to which double precision leaves at most two digits.
constexpr double kSingularRcond = 1e-14;

// A factorization that found an exact zero pivot, or whose reciprocal condition estimate is below
// kSingularRcond, is refused: "<solver>: the matrix is singular (<what>)".
[[noreturn]] void singular(const std::string& solver, const std::string& what) {
  throw NumericalError(fmt::format("{}: the matrix is singular ({})", solver, what));
}

// Refuses rcond < kSingularRcond (and NaN): `estimate` names how rcond was obtained.
void check_rcond(const std::string& solver, const std::string& estimate, double rcond, const std::string& where = "") {
  if (!(rcond >= kSingularRcond))
    singular(solver, fmt::format("{}{} = {:.3g}, below {:.3g}", where, estimate, rcond, kSingularRcond));
}

// Banded Cholesky for lower bandwidth 2, the load form's pentadiagonal links. Same arithmetic as
// dpbtrf, without its per-column BLAS calls, which cost ~230 instructions per row at this bandwidth
// (docs/performance.md). The factor is kept in LAPACK's lower band storage (ld = 3) with the
// reciprocal of the diagonal in place of the diagonal: column j holds 1 / L(j,j), L(j+1,j),
// L(j+2,j), which is all the solves read.
//
// One row's factorization is a chain of dependent operations (a square root, a division and three
// multiply-subtracts, ~45 cycles), so one block runs at the latency of that chain, not at the
// memory's speed. The links' blocks are independent: PentaChain is one block's state, and up to
// four blocks advance together, row by row (run_interleaved), each with exactly its own arithmetic.
struct PentaChain {
  const double* col = nullptr;  // H's column j in the block's compressed-column values, or band column j
  double* c = nullptr;          // band column j (output)
  double l1 = 0, l2 = 0, l21 = 0;  // L(j, j-1), L(j, j-2), L(j+1, j-1) for the current j
  double lo = std::numeric_limits<double>::infinity(), hi = 0;  // smallest and largest pivot L(j,j)^2
  bool bad = false;  // a pivot was not positive (or NaN): the block is not positive definite
  int j = 0, n = 0;
  int stride = 0;  // 0: col walks H's compressed columns (full pentadiagonal pattern); 3: band storage in place
};

// One row j of the chain. In H's columns, column j has Above entries above the diagonal and Below
// below it (the pattern's rows j - Above .. j + Below); in band storage Above = 0 and the entries
// below the matrix are zero (Below = 2 always).
template <int Above, int Below>
inline void penta_row(PentaChain& ch) {
  const double* dj = ch.col + Above;
  const double h0 = dj[0];
  const double h1 = Below >= 1 ? dj[1] : 0.0, h2 = Below >= 2 ? dj[2] : 0.0;
  const double d = h0 - ch.l1 * ch.l1 - ch.l2 * ch.l2;
  ch.bad |= !(d > 0);
  ch.lo = std::min(ch.lo, d), ch.hi = std::max(ch.hi, d);
  const double ljj = std::sqrt(d), inv = 1.0 / ljj;
  double* c = ch.c;
  const double c1 = (h1 - ch.l21 * ch.l1) * inv;  // L(j+1, j)
  const double c2 = h2 * inv;                     // L(j+2, j)
  c[0] = inv;
  c[1] = c1;
  c[2] = c2;
  ch.l2 = ch.l21, ch.l1 = c1, ch.l21 = c2;
  ch.col += ch.stride ? ch.stride : Above + 1 + Below;
  ch.c += 3;
  ++ch.j;
}

// Row ch.j of either storage, the column's shape found at run time (the first and last two rows).
inline void penta_edge_row(PentaChain& ch) {
  if (ch.stride) return penta_row<0, 2>(ch);
  const int above = std::min(ch.j, 2), below = std::min(ch.n - 1 - ch.j, 2);
  switch (above * 3 + below) {
    case 0: return penta_row<0, 0>(ch);
    case 1: return penta_row<0, 1>(ch);
    case 2: return penta_row<0, 2>(ch);
    case 3: return penta_row<1, 0>(ch);
    case 4: return penta_row<1, 1>(ch);
    case 5: return penta_row<1, 2>(ch);
    case 6: return penta_row<2, 0>(ch);
    case 7: return penta_row<2, 1>(ch);
    default: return penta_row<2, 2>(ch);
  }
}

// The chains' states are copied into locals for the run, so that they live in registers (a state
// reached through a pointer would put a store and a load into every row's dependent chain).
template <int K, class Chain, class Row>
void run_chains(Chain* const* ch, int rows, Row row) {
  Chain c[K];
  for (int k = 0; k < K; ++k) c[k] = *ch[k];
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < K; ++k) row(c[k]);
  for (int k = 0; k < K; ++k) *ch[k] = c[k];
}

// Advances chain i of active[0 .. count) by left[i] rows (left counts down to zero), up to four
// chains at a time, `row` taking one row of one chain.
template <class Chain, class Row>
void run_interleaved(Chain* const* active, int* left, std::size_t count, Row row) {
  for (;;) {
    Chain* now[4];
    std::size_t index[4], k = 0;
    for (std::size_t i = 0; i < count && k < 4; ++i)
      if (left[i] > 0) now[k] = active[i], index[k++] = i;
    if (k == 0) return;
    int rows = left[index[0]];
    for (std::size_t q = 1; q < k; ++q) rows = std::min(rows, left[index[q]]);
    switch (k) {
      case 1: run_chains<1>(now, rows, row); break;
      case 2: run_chains<2>(now, rows, row); break;
      case 3: run_chains<3>(now, rows, row); break;
      default: run_chains<4>(now, rows, row); break;
    }
    for (std::size_t q = 0; q < k; ++q) left[index[q]] -= rows;
  }
}

// The forward (L y = b) and backward (L^T x = y) sweeps of one block with the factor above: a
// chain of dependent rows each, interleaved over the blocks like the factorization. The forward
// sweep reads b and writes x (x may be b), so x needs no copy of b.
struct PentaSweep {
  const double* ab = nullptr;  // the block's band (1 / L(j,j), L(j+1,j), L(j+2,j) per column)
  const double* b = nullptr;
  double* x = nullptr;
  double x1 = 0, x2 = 0;  // the two previous rows' x (j-1, j-2 forward; j+1, j+2 backward)
  int j = 0, n = 0;
};

inline void forward_row(PentaSweep& s) {  // j >= 2
  const int j = s.j++;
  const double* ab = s.ab;
  const double x = (s.b[j] - ab[3 * j - 2] * s.x1 - ab[3 * j - 4] * s.x2) * ab[3 * j];
  s.x[j] = x;
  s.x2 = s.x1, s.x1 = x;
}
inline void forward_start(PentaSweep& s) {  // rows 0 and 1
  const double* ab = s.ab;
  s.x[0] = s.b[0] * ab[0];
  s.x[1] = (s.b[1] - ab[1] * s.x[0]) * ab[3];
  s.x1 = s.x[1], s.x2 = s.x[0];
  s.j = 2;
}
inline void backward_row(PentaSweep& s) {  // j <= n - 3, descending
  const int j = s.j--;
  const double* ab = s.ab;
  const double x = (s.x[j] - ab[3 * j + 1] * s.x1 - ab[3 * j + 2] * s.x2) * ab[3 * j];
  s.x[j] = x;
  s.x2 = s.x1, s.x1 = x;
}
inline void backward_start(PentaSweep& s) {  // rows n - 1 and n - 2
  const int n = s.n;
  const double* ab = s.ab;
  s.x[n - 1] *= ab[3 * (n - 1)];
  s.x[n - 2] = (s.x[n - 2] - ab[3 * (n - 2) + 1] * s.x[n - 1]) * ab[3 * (n - 2)];
  s.x1 = s.x[n - 2], s.x2 = s.x[n - 1];
  s.j = n - 3;
}

// pentadiagonal_solve for m right-hand sides stored row by row (b[j m + c], x likewise; x may be
// b): the same operations in the same order for every column, with the columns of one row in the
// innermost loop (independent, contiguous) instead of one column's chain of dependent rows. The
// forward sweep reads b, so x needs no copy of it first.
void pentadiagonal_solve_many(int n, const double* ab, const double* b, double* x, int m) {
  auto row = [x, m](int j) { return x + static_cast<std::ptrdiff_t>(j) * m; };
  auto rhs = [b, m](int j) { return b + static_cast<std::ptrdiff_t>(j) * m; };
  auto inv_diag = [ab](int j) { return ab[3 * j]; };
  {
    double* x0 = row(0);
    double* x1 = row(1);
    const double* b0 = rhs(0);
    const double* b1 = rhs(1);
    const double i0 = inv_diag(0), i1 = inv_diag(1), l = ab[1];
    for (int c = 0; c < m; ++c) x0[c] = b0[c] * i0;
    for (int c = 0; c < m; ++c) x1[c] = (b1[c] - l * x0[c]) * i1;
  }
  for (int j = 2; j < n; ++j) {
    double* xj = row(j);
    const double* bj = rhs(j);
    const double* x1 = row(j - 1);
    const double* x2 = row(j - 2);
    const double l1 = ab[3 * j - 2], l2 = ab[3 * j - 4], inv = inv_diag(j);
    for (int c = 0; c < m; ++c) xj[c] = (bj[c] - l1 * x1[c] - l2 * x2[c]) * inv;
  }
  {
    double* xl = row(n - 1);
    double* xp = row(n - 2);
    const double il = inv_diag(n - 1), ip = inv_diag(n - 2), l = ab[3 * (n - 2) + 1];
    for (int c = 0; c < m; ++c) xl[c] *= il;
    for (int c = 0; c < m; ++c) xp[c] = (xp[c] - l * xl[c]) * ip;
  }
  for (int j = n - 3; j >= 0; --j) {
    double* __restrict xj = row(j);
    const double* __restrict x1 = row(j + 1);
    const double* __restrict x2 = row(j + 2);
    const double l1 = ab[3 * j + 1], l2 = ab[3 * j + 2], inv = inv_diag(j);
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

  // A block whose values equal those of its last factorization is not factored again. The values
  // are compared, and kept for the next comparison, in two parts: the first kPrefix entries always,
  // the rest only when the first part was equal. A block that changes at every step (its first
  // entries do) thus costs no copy of its values; one that stops changing is factored once more
  // (with its full copy kept) and then skipped.
  void factorize(const SparseMatrix& A) override {
    bool any = false;
    chains_.clear();
    chain_block_.clear();
    for (Block& k : blocks_) {
      const double* v = A.valuePtr() + k.first_value;
      const std::size_t count = static_cast<std::size_t>(k.last_value - k.first_value);
      const std::size_t prefix = std::min(count, kPrefix);
      bool keep_all = true;
      if (k.factored) {
        if (std::equal(v, v + prefix, k.values.data())) {
          if (k.values_complete && std::equal(v + prefix, v + count, k.values.data() + prefix)) continue;
        } else {
          keep_all = false;
        }
      }
      std::copy(v, v + (keep_all ? count : prefix), k.values.data());
      k.values_complete = keep_all;
      any = true;
      k.factored = false;  // until it succeeds: a refused block is factored again the next time
      if (k.cholesky && k.kernel) {  // together with the other pentadiagonal blocks, below
        PentaChain ch;
        ch.n = k.b.size;
        ch.c = k.band.data();
        if (k.direct) {
          ch.col = v;
        } else {
          scatter(k, v);
          ch.col = k.band.data();
          ch.stride = 3;
        }
        chains_.push_back(ch);
        chain_block_.push_back(&k - blocks_.data());
        continue;
      }
      factor_general(k, v, A);
    }
    factor_chains(A);
    if (any) ++factorizations_;
  }

  void solve(const Vector& b, Vector& x) override {
    x.resize(b.size());
    const int one = 1;
    sweeps_.clear();
    for (const Block& k : blocks_) {
      if (k.cholesky && k.kernel) {
        PentaSweep s;
        s.ab = k.band.data();
        s.b = b.data() + k.b.offset;
        s.x = x.data() + k.b.offset;
        s.n = k.b.size;
        sweeps_.push_back(s);
        continue;
      }
      int info = 0;
      double* xb = x.data() + k.b.offset;
      if (xb != b.data() + k.b.offset) std::copy(b.data() + k.b.offset, b.data() + k.b.offset + k.b.size, xb);
      if (k.cholesky)
        dpbtrs_("L", &k.b.size, &k.b.lower, &one, k.band.data(), &k.ld, xb, &k.b.size, &info);
      else
        dgbtrs_("N", &k.b.size, &k.b.lower, &k.b.upper, &one, k.band.data(), &k.ld, k.pivots.data(), xb,
                &k.b.size, &info);
    }
    if (sweeps_.empty()) return;
    sweep_ptrs_.clear();
    rows_.clear();
    for (PentaSweep& s : sweeps_) {
      forward_start(s);
      sweep_ptrs_.push_back(&s);
      rows_.push_back(s.n - 2);
    }
    run_interleaved(sweep_ptrs_.data(), rows_.data(), rows_.size(), [](PentaSweep& s) { forward_row(s); });
    for (PentaSweep& s : sweeps_) backward_start(s);
    for (std::size_t i = 0; i < sweeps_.size(); ++i) rows_[i] = sweeps_[i].n - 2;
    run_interleaved(sweep_ptrs_.data(), rows_.data(), rows_.size(), [](PentaSweep& s) { backward_row(s); });
  }

  // Every row of a block has the same width (the contract), so a block is a size x m row-major
  // matrix at start[offset].
  void solve_rows(const double* b, double* x, const std::vector<int>& start) override {
    using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    for (const Block& k : blocks_) {
      const int at = start[k.b.offset], m = start[k.b.offset + 1] - at;
      double* xb = x + at;
      if (k.cholesky && k.kernel) {
        pentadiagonal_solve_many(k.b.size, k.band.data(), b + at, xb, m);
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
  static constexpr std::size_t kPrefix = 16;

  struct Block {
    DiagonalBlock b;
    bool cholesky = true, factored = false, full = false;
    bool kernel = false;  // Cholesky by the pentadiagonal chains (bandwidth 2, size >= 3)
    bool direct = false;  // kernel, and the block's pattern is the whole pentadiagonal band: the
                          // chains read H's values where they are, without a scatter into the band
    bool values_complete = false;  // values holds all of the last factorization's values, not only
                                   // the first kPrefix
    int first_value = 0, last_value = 0;  // range of the block's entries in A's value array
    int ld = 0;
    std::vector<int> slot;       // per entry of the block: index into band, -1 = unused (upper part)
    std::vector<double> band, values;
    std::vector<int> pivots;
  };

  // Where each entry of the block goes in LAPACK's band storage (column-major).
  void layout(Block& k, const SparseMatrix& A) {
    const DiagonalBlock& b = k.b;
    k.ld = k.cholesky ? b.lower + 1 : 2 * b.lower + b.upper + 1;
    k.band.assign(static_cast<std::size_t>(k.ld) * b.size, 0.0);
    k.slot.clear();
    bool whole_band = true;  // every column j holds exactly the rows j-2 .. j+2 inside the block
    for (int j = b.offset; j < b.offset + b.size; ++j) {
      const int c = j - b.offset;
      int expect = std::max(0, c - 2);
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
        const int i = static_cast<int>(it.row()) - b.offset;
        if (k.cholesky)
          k.slot.push_back(i >= c ? (i - c) + c * k.ld : -1);
        else
          k.slot.push_back(b.lower + b.upper + i - c + c * k.ld);
        whole_band = whole_band && i == expect++;
      }
      whole_band = whole_band && expect == std::min(b.size - 1, c + 2) + 1;
    }
    if (!k.cholesky) k.pivots.resize(b.size);
    std::size_t in_band = 0;  // entries of the band inside the matrix
    for (int c = 0; c < b.size; ++c) in_band += std::min(b.lower, b.size - 1 - c) + 1;
    k.full = k.cholesky && std::count_if(k.slot.begin(), k.slot.end(), [](int s) { return s >= 0; }) ==
                               static_cast<std::ptrdiff_t>(in_band);
    k.kernel = k.cholesky && b.lower == 2 && b.size >= 3;
    k.direct = k.kernel && whole_band;
    k.values.resize(k.slot.size());
    k.values_complete = false;
    k.factored = false;
  }

  // Scatters the block's values into band storage. The factorization overwrites the band:
  // positions the pattern does not fill are reset first; a full band (the pentadiagonal links) has
  // none in Cholesky storage.
  void scatter(Block& k, const double* v) {
    if (!k.full) std::fill(k.band.begin(), k.band.end(), 0.0);
    for (std::size_t q = 0; q < k.slot.size(); ++q)
      if (k.slot[q] >= 0) k.band[k.slot[q]] = v[q];
  }

  // "the block of DOFs a..b: " (1-based), for the messages.
  static std::string where(const Block& k) {
    return fmt::format("the block of DOFs {}..{}: ", k.b.offset + 1, k.b.offset + k.b.size);
  }

  // A block outside the pentadiagonal chains: LAPACK's Cholesky, banded LU when that finds a
  // pivot that is not positive (or the system is not symmetric).
  void factor_general(Block& k, const double* v, const SparseMatrix& A) {
    if (k.cholesky && !factor_cholesky(k, v)) {
      k.cholesky = false;  // not positive definite: banded LU for this block from now on
      const bool complete = k.values_complete;
      layout(k, A);
      k.values_complete = complete;
    }
    if (!k.cholesky) factor_lu(k, v);
    k.factored = true;
  }

  // The pentadiagonal blocks collected by factorize(), their rows interleaved; then each block's
  // pivot test: a pivot that is not positive sends the block to banded LU for good, a pivot ratio
  // below kSingularRcond is refused.
  void factor_chains(const SparseMatrix& A) {
    if (chains_.empty()) return;
    chain_ptrs_.clear();
    rows_.clear();
    for (PentaChain& ch : chains_) {
      while (ch.j < std::min(2, ch.n)) penta_edge_row(ch);
      chain_ptrs_.push_back(&ch);
      rows_.push_back(std::max(0, ch.n - 4));  // the rows 2 .. n-3, each column with 2 entries above and below
    }
    run_interleaved(chain_ptrs_.data(), rows_.data(), rows_.size(), [](PentaChain& ch) {
      if (ch.stride)
        penta_row<0, 2>(ch);
      else
        penta_row<2, 2>(ch);
    });
    for (PentaChain& ch : chains_)
      while (ch.j < ch.n) penta_edge_row(ch);
    for (std::size_t i = 0; i < chains_.size(); ++i) {
      Block& k = blocks_[chain_block_[i]];
      const PentaChain& ch = chains_[i];
      const double* v = A.valuePtr() + k.first_value;
      if (ch.bad) {
        k.cholesky = false;  // not positive definite: banded LU for this block from now on
        const bool complete = k.values_complete;
        layout(k, A);
        k.values_complete = complete;
        factor_lu(k, v);
      } else {
        check_rcond("banded", "rcond estimate min/max of the Cholesky pivots L(j,j)^2", ch.lo / ch.hi, where(k));
      }
      k.factored = true;
    }
  }

  // LAPACK's dpbtrf (bandwidths other than 2). False when a pivot is not positive (info > 0); a
  // positive definite block whose pivots L(j, j)^2 span more than 1 / kSingularRcond is refused.
  bool factor_cholesky(Block& k, const double* v) {
    scatter(k, v);
    int info = 0;
    dpbtrf_("L", &k.b.size, &k.b.lower, k.band.data(), &k.ld, &info);
    if (info != 0) return false;
    double dmin = std::numeric_limits<double>::infinity(), dmax = 0;
    for (int j = 0; j < k.b.size; ++j) {
      const double l = k.band[static_cast<std::size_t>(j) * k.ld];
      dmin = std::min(dmin, l * l), dmax = std::max(dmax, l * l);
    }
    check_rcond("banded", "rcond estimate min/max of the Cholesky pivots L(j,j)^2", dmin / dmax, where(k));
    return true;
  }
  // LAPACK's info > 0 is an exact zero pivot U(info, info); else LAPACK dgbcon's 1-norm estimate
  // is the reciprocal condition estimate.
  void factor_lu(Block& k, const double* v) {
    scatter(k, v);
    double norm = 0;  // ||block||_1, from the band before it is overwritten
    for (int j = 0; j < k.b.size; ++j) {
      double column = 0;
      const double* c = k.band.data() + static_cast<std::size_t>(j) * k.ld + k.b.lower;
      for (int i = 0; i <= k.b.lower + k.b.upper; ++i) column += std::abs(c[i]);
      norm = std::max(norm, column);
    }
    int info = 0;
    dgbtrf_(&k.b.size, &k.b.size, &k.b.lower, &k.b.upper, k.band.data(), &k.ld, k.pivots.data(), &info);
    if (info > 0)
      singular("banded", fmt::format("{}exact zero pivot U({},{}) of the banded LU (LAPACK dgbtrf info = {}), rcond = 0",
                                     where(k), info, info, info));
    if (info < 0) throw NumericalError(fmt::format("banded: LAPACK dgbtrf refused argument {}", -info));
    double rcond = 0;
    lu_work_.resize(3 * static_cast<std::size_t>(k.b.size));
    lu_iwork_.resize(k.b.size);
    dgbcon_("1", &k.b.size, &k.b.lower, &k.b.upper, k.band.data(), &k.ld, k.pivots.data(), &norm, &rcond,
            lu_work_.data(), lu_iwork_.data(), &info);
    check_rcond("banded", "rcond estimate LAPACK dgbcon (1-norm) of the banded LU", rcond, where(k));
  }

  bool symmetric_;
  std::vector<Block> blocks_;
  Eigen::MatrixXd columns_;  // solve_rows' column-major scratch for LAPACK
  std::vector<double> lu_work_;  // dgbcon's
  std::vector<int> lu_iwork_;
  // factorize()'s and solve()'s scratch, kept between calls (the time loop allocates nothing)
  std::vector<PentaChain> chains_;
  std::vector<std::ptrdiff_t> chain_block_;
  std::vector<PentaChain*> chain_ptrs_;
  std::vector<PentaSweep> sweeps_;
  std::vector<PentaSweep*> sweep_ptrs_;
  std::vector<int> rows_;
};

// Eigen's wrappers keep the factor and the solver's status protected: these expose the numbers the
// singularity tests need.
class CholmodFactor final : public Eigen::CholmodSimplicialLLT<SparseMatrix, Eigen::Lower> {
 public:
  // CHOLMOD prints its warnings ("not positive definite") on stderr by default; the error thrown
  // says it in one line.
  CholmodFactor() { cholmod().print = 0; }
  // cholmod_rcond: (min / max of the factor's diagonal L(j,j))^2.
  double rcond() { return cholmod_rcond(m_cholmodFactor, &cholmod()); }
  // The column (0-based) at which the factorization stopped; n when it did not.
  long minor() const { return static_cast<long>(m_cholmodFactor->minor); }
  int status() { return cholmod().status; }
};

class UmfpackFactor final : public Eigen::UmfPackLU<SparseMatrix> {
 public:
  // UMFPACK's Info[UMFPACK_RCOND]: min |U(j,j)| / max |U(j,j)| (of the row-scaled matrix).
  double rcond() const { return m_umfpackInfo[UMFPACK_RCOND]; }
};

// Hager's estimate of ||A^-1||_1 with Higham's refinement (LAPACK's dlacn2, Eigen's
// rcond_invmatrix_L1_norm_estimate, which PartialPivLU::rcond() uses), from solves with A
// (solve(x) overwrites x with A^-1 x) and with A^T (solve_t): at most 10 solves. Infinite when a
// solve gives a value that is not finite (factors of a singular matrix: a pivot that underflowed).
template <class Solve, class SolveT>
double inverse_norm1_estimate(Eigen::Index n, Solve solve_once, SolveT solve_t_once) {
  if (n == 0) return 0;
  bool finite = true;
  auto solve = [&](Vector& x) { solve_once(x), finite = finite && x.allFinite(); };
  auto solve_t = [&](Vector& x) { solve_t_once(x), finite = finite && x.allFinite(); };
  Vector v = Vector::Constant(n, 1.0 / static_cast<double>(n));
  solve(v);
  double lower = v.lpNorm<1>();
  if (n == 1) return finite ? lower : std::numeric_limits<double>::infinity();
  Vector sign(n), old_sign;
  Eigen::Index at = -1, old_at = -1;
  double old_lower = lower;
  for (int k = 0; k < 4; ++k) {
    sign = v.unaryExpr([](double x) { return x >= 0 ? 1.0 : -1.0; });
    if (k > 0 && sign == old_sign) break;
    v = sign;
    solve_t(v);
    v.cwiseAbs().maxCoeff(&at);
    if (at == old_at) break;
    v = Vector::Unit(n, at);
    solve(v);
    lower = v.lpNorm<1>();
    if (lower <= old_lower) break;
    old_sign = sign, old_at = at, old_lower = lower;
  }
  for (Eigen::Index i = 0; i < n; ++i)
    v[i] = (i % 2 ? -1.0 : 1.0) * (1.0 + static_cast<double>(i) / static_cast<double>(n - 1));
  solve(v);
  if (!finite) return std::numeric_limits<double>::infinity();
  return std::max(lower, 2 * v.lpNorm<1>() / (3 * static_cast<double>(n)));
}

class SparseLuFactor final : public Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> {
 public:
  // 1 / (||A||_1 est ||A^-1||_1), the estimate from the factors' solves.
  double rcond(const SparseMatrix& A) {
    double norm = 0;
    for (Eigen::Index j = 0; j < A.outerSize(); ++j) norm = std::max(norm, A.col(j).cwiseAbs().sum());
    if (norm == 0) return 0;
    const double inverse = inverse_norm1_estimate(
        A.rows(), [this](Vector& x) { x = solve(x).eval(); }, [this](Vector& x) { x = transpose().solve(x).eval(); });
    return inverse == 0 ? 0 : (1 / inverse) / norm;
  }
};

// Adapts one of Eigen's sparse factorizations (analyzePattern / factorize / solve / info); check()
// is the kind's own singularity test.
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
    if (A.rows() > 0) check(A);
  }
  void solve(const Vector& b, Vector& x) override { x = f_.solve(b); }

 private:
  void check(const SparseMatrix& A);

  std::string name_;
  bool spd_;
  Factorization f_;
};

// CHOLMOD stops at the first pivot that is not positive (status CHOLMOD_NOT_POSDEF, minor < n).
template <>
void EigenSparseSolver<CholmodFactor>::check(const SparseMatrix&) {
  if (f_.info() != Eigen::Success)
    throw NumericalError(fmt::format(
        "{}: the matrix is not positive definite (CHOLMOD status {}{}: the pivot of column {} of {} is not positive)",
        name_, f_.status(), f_.status() == CHOLMOD_NOT_POSDEF ? " = CHOLMOD_NOT_POSDEF" : "", f_.minor() + 1,
        f_.rows()));
  check_rcond(name_, "rcond estimate cholmod_rcond = (min/max L(j,j))^2", f_.rcond());
}

template <>
void EigenSparseSolver<UmfpackFactor>::check(const SparseMatrix&) {
  const int status = f_.umfpackFactorizeReturncode();
  if (status == UMFPACK_WARNING_singular_matrix)
    singular(name_, fmt::format("exact zero pivot (UMFPACK status {} = UMFPACK_WARNING_singular_matrix), "
                                "rcond estimate Info[UMFPACK_RCOND] = {:.3g}",
                                status, f_.rcond()));
  if (f_.info() != Eigen::Success) throw NumericalError(fmt::format("{}: UMFPACK failed (status {})", name_, status));
  check_rcond(name_, "rcond estimate Info[UMFPACK_RCOND] = min/max |U(j,j)|", f_.rcond());
}

// Eigen's SparseLU fails on a column without a nonzero pivot.
template <>
void EigenSparseSolver<SparseLuFactor>::check(const SparseMatrix& A) {
  if (f_.info() != Eigen::Success) {
    std::string why = f_.lastErrorMessage();
    while (!why.empty() && std::isspace(static_cast<unsigned char>(why.back()))) why.pop_back();
    singular(name_, fmt::format("exact zero pivot, rcond = 0 (Eigen SparseLU: {})", why));
  }
  check_rcond(name_, "rcond estimate (Hager-Higham, 1-norm)", f_.rcond(A));
}

class DenseSolver final : public LinearSolver {
 public:
  std::string name() const override { return "dense"; }
  bool needs_spd() const override { return false; }
  std::unique_ptr<LinearSolver> clone() const override { return std::make_unique<DenseSolver>(); }
  void analyze(const SparseMatrix&) override {}
  // An exact zero pivot of the LU, or PartialPivLU's 1-norm estimate rcond() below kSingularRcond.
  void factorize(const SparseMatrix& A) override {
    dense_ = A;
    lu_.compute(dense_);
    ++factorizations_;
    if (dense_.rows() == 0) return;
    const auto diagonal = lu_.matrixLU().diagonal();
    for (Eigen::Index j = 0; j < diagonal.size(); ++j)
      if (diagonal[j] == 0) singular("dense", fmt::format("exact zero pivot U({},{}) of the LU, rcond = 0", j + 1, j + 1));
    check_rcond("dense", "rcond estimate PartialPivLU::rcond() (1-norm)", lu_.rcond());
  }
  void solve(const Vector& b, Vector& x) override { x = lu_.solve(b); }

 private:
  Eigen::MatrixXd dense_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

using Cholmod = EigenSparseSolver<CholmodFactor>;
using Umfpack = EigenSparseSolver<UmfpackFactor>;
using SparseLu = EigenSparseSolver<SparseLuFactor>;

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
