#include "analyses/HighestFrequency.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace flexlink {

namespace {

constexpr int kPowerSteps = 2;  // power steps per call: they only raise the lower end of the bracket

}  // namespace

double highest_frequency(const SecondOrderSystem& sys) {
  HighestFrequency estimate;
  return estimate(sys);
}

double eigenvalue_bound(const SecondOrderSystem& sys, const DiagonalBlock& b) {
  if (!sys.mass_is_diagonal()) return std::numeric_limits<double>::infinity();
  SparseMatrix K = sys.pattern();
  sys.assemble(0.0, 0.0, 1.0, K);
  Eigen::VectorXd m, rows = Eigen::VectorXd::Zero(b.size);
  sys.mass_diagonal(m);
  for (int j = b.offset; j < b.offset + b.size; ++j)
    for (SparseMatrix::InnerIterator it(K, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (i >= b.offset && i < b.offset + b.size) rows[i - b.offset] += std::abs(it.value());
    }
  double bound = 0;
  for (int i = 0; i < b.size; ++i) {
    if (!(m[b.offset + i] > 0)) return std::numeric_limits<double>::infinity();
    bound = std::max(bound, rows[i] / m[b.offset + i]);
  }
  return bound;
}

double eigenvalue_resolution(const SecondOrderSystem& sys, const DiagonalBlock& b) {
  const double bound = eigenvalue_bound(sys, b);
  return std::isfinite(bound) ? 100 * std::numeric_limits<double>::epsilon() * bound : 0.0;
}

double HighestFrequency::operator()(const SecondOrderSystem& sys) {
  SparseMatrix K = sys.pattern();
  sys.assemble(0.0, 0.0, 1.0, K);
  const bool diagonal_mass = sys.symmetric() && sys.mass_is_diagonal();
  Eigen::VectorXd mass;
  if (diagonal_mass) sys.mass_diagonal(mass);
  SparseMatrix M;  // assembled only when a block needs the dense solver
  // The pattern is fixed for a system: its blocks are found once (the first call, or a new system).
  if (&sys.pattern() != pattern_ || sys.pattern().nonZeros() != pattern_nonzeros_) {
    pattern_ = &sys.pattern();
    pattern_nonzeros_ = sys.pattern().nonZeros();
    blocks_ = diagonal_blocks(sys.pattern());
    start_.clear(), last_.clear();
  }
  const std::vector<DiagonalBlock>& blocks = blocks_;
  start_.resize(blocks.size());
  last_.resize(blocks.size(), 0.0);
  banded_blocks_ = 0;
  double lambda_max = 0;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const DiagonalBlock& b = blocks[k];
    const int kd = std::max(b.lower, b.upper);
    bool banded = diagonal_mass && b.size > kDenseLimit && 8 * kd < b.size;
    if (banded) banded = (mass.segment(b.offset, b.size).array() > 0).all();
    if (banded) {
      ++banded_blocks_;
      lambda_max = std::max(lambda_max, banded_lambda_max(K, mass.segment(b.offset, b.size), b, kd, start_[k], last_[k]));
      continue;
    }
    if (M.size() == 0) {
      M = sys.pattern();
      sys.assemble(1.0, 0.0, 0.0, M);
    }
    const Eigen::MatrixXd Mb = dense_block(M, b), Kb = dense_block(K, b);
    if (sys.symmetric()) {
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kb, Mb, Eigen::EigenvaluesOnly);
      if (es.info() == Eigen::Success) {
        lambda_max = std::max(lambda_max, es.eigenvalues().maxCoeff());
        continue;
      }
    }
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(Mb.lu().solve(Kb), false).eigenvalues();
    for (const auto& l : ev) lambda_max = std::max(lambda_max, std::abs(l));
  }
  return std::sqrt(lambda_max);
}

// lambda_max of the block (K_b, diag(m)) as the upper end of a bracket of relative width kRelTol
// (0 when every eigenvalue is <= 0). x: the warm-start vector, replaced by this call's.
double HighestFrequency::banded_lambda_max(const SparseMatrix& K, const Eigen::VectorXd& m, const DiagonalBlock& b,
                                           int kd, Eigen::VectorXd& x, double& last) {
  const int n = b.size, ld = kd + 1;
  band_.assign(static_cast<std::size_t>(ld) * n, 0.0);
  for (int j = b.offset; j < b.offset + n; ++j)
    for (SparseMatrix::InnerIterator it(K, j); it; ++it) {
      const int i = static_cast<int>(it.row()) - b.offset, c = j - b.offset;
      if (i >= c && i - c <= kd) band_[static_cast<std::size_t>(i - c) + static_cast<std::size_t>(c) * ld] = it.value();
    }
  auto K_times = [&](const Eigen::VectorXd& v, Eigen::VectorXd& y) {
    y.setZero(n);
    for (int c = 0; c < n; ++c) {
      const double* col = band_.data() + static_cast<std::size_t>(c) * ld;
      y[c] += col[0] * v[c];
      for (int d = 1; d <= kd && c + d < n; ++d) {
        y[c + d] += col[d] * v[c];
        y[c] += col[d] * v[c + d];
      }
    }
  };
  // Bounds that need no factorization: the Rayleigh quotient of any vector and every K_ii / m_i
  // are below lambda_max; Gershgorin's discs of M^-1 K (whose eigenvalues are the pencil's) give
  // lambda_max <= max_i sum_j |K_ij| / m_i.
  double lo = 0, hi = 0;
  {
    Eigen::VectorXd rows = Eigen::VectorXd::Zero(n);
    for (int c = 0; c < n; ++c) {
      const double* col = band_.data() + static_cast<std::size_t>(c) * ld;
      rows[c] += std::abs(col[0]);
      lo = std::max(lo, col[0] / m[c]);
      for (int d = 1; d <= kd && c + d < n; ++d) rows[c] += std::abs(col[d]), rows[c + d] += std::abs(col[d]);
    }
    hi = (rows.array() / m.array()).maxCoeff();
  }
  if (!(hi > 0)) return 0.0;  // K is zero or negative definite
  // The last call's value, moved by kRelTol either way, brackets lambda_max in two factorizations
  // while the motion changes it by less than that from one instant to the next (one bisection then
  // closes the bracket, and no power step is needed).
  if (last > lo && last < hi) {
    const double up = last * (1 + kRelTol), down = last * (1 - kRelTol);
    if (above_lambda_max(up, m, kd)) {
      hi = up;
      (above_lambda_max(down, m, kd) ? hi : lo) = down;
    } else {
      lo = up;
    }
  }
  if (hi <= lo * (1 + 2 * kRelTol)) {
    while (hi - lo > kRelTol * hi) {
      const double mid = 0.5 * (lo + hi);
      (above_lambda_max(mid, m, kd) ? hi : lo) = mid;
    }
    last = hi;
    return hi;
  }
  if (x.size() != n) {
    x.resize(n);  // the most oscillating vector: the top mode of a beam or chain is close to it
    for (int i = 0; i < n; ++i) x[i] = (i % 2) ? -1.0 : 1.0;
  }
  Eigen::VectorXd y;
  for (int s = 0; s < kPowerSteps; ++s) {
    K_times(x, y);
    x = y.cwiseQuotient(m);
    const double norm = x.norm();
    if (!(norm > 0) || !std::isfinite(norm)) {  // x fell into K's null space: start again
      for (int i = 0; i < n; ++i) x[i] = (i % 2) ? -1.0 : 1.0;
      break;
    }
    x /= norm;
  }
  K_times(x, y);
  const double rayleigh = x.dot(y) / x.cwiseProduct(m).dot(x);
  if (std::isfinite(rayleigh) && rayleigh < hi) lo = std::max(lo, rayleigh);
  lo = std::min(lo, hi);
  // Bracket [lo, hi]: lo is a proven lower bound, hi an upper one.
  if (lo > 0 && hi > lo * (1 + kRelTol)) {
    double widen = kRelTol;
    while (true) {
      const double trial = lo * (1 + widen);
      if (trial >= hi) break;
      if (above_lambda_max(trial, m, kd)) {
        hi = trial;
        break;
      }
      lo = trial;
      widen *= 16;
    }
  }
  while (hi - lo > kRelTol * hi) {
    const double mid = 0.5 * (lo + hi);
    (above_lambda_max(mid, m, kd) ? hi : lo) = mid;
  }
  last = hi;
  return hi;
}

// Whether sigma M - K (K's lower band in band_) is positive definite, i.e. sigma > lambda_max:
// the band's LDL^T factorization (the square-root-free form of LAPACK dpbtf2's lower variant,
// O(n kd^2), one division a row) has only positive pivots exactly then; it stops at the first
// that is not. LAPACK's dpbtrf itself calls BLAS per column, which at kd = 2 costs several times
// the arithmetic (docs/performance.md), and takes a square root a row.
bool HighestFrequency::above_lambda_max(double sigma, const Eigen::VectorXd& m, int kd) {
  ++factorizations_;
  const int n = static_cast<int>(m.size()), ld = kd + 1;
  work_.resize(band_.size());
  for (int c = 0; c < n; ++c) {
    const std::size_t at = static_cast<std::size_t>(c) * ld;
    work_[at] = sigma * m[c] - band_[at];
    for (int d = 1; d <= kd; ++d) work_[at + d] = -band_[at + d];
  }
  scaled_.resize(ld);
  for (int j = 0; j < n; ++j) {
    double* col = work_.data() + static_cast<std::size_t>(j) * ld;
    const double pivot = col[0];
    if (!(pivot > 0)) return false;
    const double inv = 1.0 / pivot;
    const int kn = std::min(kd, n - 1 - j);
    for (int d = 1; d <= kn; ++d) scaled_[d] = col[d], col[d] *= inv;  // d_j l_(j+d), then l_(j+d)
    for (int a = 1; a <= kn; ++a) {
      double* next = work_.data() + static_cast<std::size_t>(j + a) * ld;
      for (int e = a; e <= kn; ++e) next[e - a] -= col[a] * scaled_[e];
    }
  }
  return true;
}

}  // namespace flexlink
