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

// Banded Cholesky for lower bandwidth 2 in LAPACK's lower band storage (ld = 3), the load form's
// pentadiagonal links. Same arithmetic as dpbtrf, without its per-column BLAS calls, which cost
// ~230 instructions per row at this bandwidth (docs/performance.md). The reciprocal diagonal is kept
// for the solve. Returns false when a pivot is not positive; else sets dmin, dmax to the smallest
// and largest pivot L(j, j)^2.
// n >= 3. Band entries beyond the matrix (the last columns' sub-diagonals) are read as written by
// the caller (zero) and never used.
bool pentadiagonal_cholesky(int n, double* ab, double* inv_diag, double& dmin, double& dmax) {
  double l1 = 0, l2 = 0, l21 = 0;  // L(j, j-1), L(j, j-2), L(j+1, j-1) for the current j
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (int j = 0; j < n; ++j) {
    double* c = ab + 3 * j;
    const double d = c[0] - l1 * l1 - l2 * l2;
    if (!(d > 0)) return false;
    lo = std::min(lo, d), hi = std::max(hi, d);
    const double ljj = std::sqrt(d), inv = 1.0 / ljj;
    c[0] = ljj;
    inv_diag[j] = inv;
    c[1] = (c[1] - l21 * l1) * inv;  // L(j+1, j)
    c[2] *= inv;                     // L(j+2, j)
    l2 = l21, l1 = c[1], l21 = c[2];
  }
  dmin = lo, dmax = hi;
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
      k.factored = false;  // until it succeeds: a refused block is factored again the next time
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

  // "the block of DOFs a..b: " (1-based), for the messages.
  static std::string where(const Block& k) {
    return fmt::format("the block of DOFs {}..{}: ", k.b.offset + 1, k.b.offset + k.b.size);
  }

  // False when a pivot is not positive (LAPACK's info > 0, or the kernel's); a positive definite
  // block whose pivots L(j, j)^2 span more than 1 / kSingularRcond is refused as singular.
  bool factor_cholesky(Block& k, const double* v) {
    scatter(k, v);
    double dmin = 0, dmax = 0;
    if (k.kernel) {
      k.inv_diag.resize(k.b.size);
      if (!pentadiagonal_cholesky(k.b.size, k.band.data(), k.inv_diag.data(), dmin, dmax)) return false;
    } else {
      int info = 0;
      dpbtrf_("L", &k.b.size, &k.b.lower, k.band.data(), &k.ld, &info);
      if (info != 0) return false;
      dmin = std::numeric_limits<double>::infinity();
      for (int j = 0; j < k.b.size; ++j) {
        const double l = k.band[static_cast<std::size_t>(j) * k.ld];
        dmin = std::min(dmin, l * l), dmax = std::max(dmax, l * l);
      }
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
