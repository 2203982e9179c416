#include "analyses/LowestModes.hpp"

#include <fmt/format.h>

#include <Spectra/SymGEigsShiftSolver.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/Error.hpp"
#include "core/LinearSolver.hpp"

namespace flexlink {

namespace {

// K - sigma M on one block, factored for a given sigma, solved any number of times. Either a
// banded LDL^T of its own (narrow bands) or the project's CHOLMOD solver (anything else).
class ShiftedFactor {
 public:
  ShiftedFactor(const SparseMatrix& K, const SparseMatrix& M, const DiagonalBlock& b) : n_(b.size) {
    kd_ = std::max(b.lower, b.upper);
    banded_ = 8 * kd_ < n_;
    if (banded_) {
      const std::size_t ld = static_cast<std::size_t>(kd_) + 1;
      k_band_.assign(ld * n_, 0.0);
      m_band_.assign(ld * n_, 0.0);
      auto fill = [&](const SparseMatrix& A, std::vector<double>& band) {
        for (int j = b.offset; j < b.offset + n_; ++j)
          for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
            const int i = static_cast<int>(it.row()) - b.offset, c = j - b.offset;
            if (i >= c && i - c <= kd_) band[static_cast<std::size_t>(i - c) + static_cast<std::size_t>(c) * ld] = it.value();
          }
      };
      fill(K, k_band_);
      fill(M, m_band_);
    } else {
      Kb_ = K.block(b.offset, b.offset, n_, n_);
      Mb_ = M.block(b.offset, b.offset, n_, n_);
      Kb_.makeCompressed();
      Mb_.makeCompressed();
      H_ = Kb_;
      solver_ = make_linear_solver("cholmod", true);
      solver_->analyze(H_);
    }
  }

  int size() const { return n_; }
  int factorizations() const { return factorizations_; }

  // max_i |K_ii| / M_ii: the size of the pencil's eigenvalues (a Rayleigh quotient, so at most
  // lambda_max), the scale of the shifts tried.
  double scale() const {
    double s = 0;
    for (int i = 0; i < n_; ++i) {
      const double k = banded_ ? k_band_[static_cast<std::size_t>(i) * (kd_ + 1)] : Kb_.coeff(i, i);
      const double m = banded_ ? m_band_[static_cast<std::size_t>(i) * (kd_ + 1)] : Mb_.coeff(i, i);
      if (m > 0) s = std::max(s, std::abs(k) / m);
    }
    return s;
  }

  // Factors K - sigma M; false when it is not positive definite (sigma is not below every
  // eigenvalue). The factorization of the last successful call is kept for solve().
  bool factor(double sigma) {
    if (valid_ && sigma == sigma_) return true;
    ++factorizations_;
    valid_ = false;
    if (banded_) {
      const int ld = kd_ + 1;
      work_.resize(k_band_.size());
      for (std::size_t i = 0; i < work_.size(); ++i) work_[i] = k_band_[i] - sigma * m_band_[i];
      scaled_.resize(ld);
      for (int j = 0; j < n_; ++j) {
        double* col = work_.data() + static_cast<std::size_t>(j) * ld;
        const double pivot = col[0];
        if (!(pivot > 0) || !std::isfinite(pivot)) return false;
        const double inv = 1.0 / pivot;
        const int kn = std::min(kd_, n_ - 1 - j);
        for (int d = 1; d <= kn; ++d) scaled_[d] = col[d], col[d] *= inv;  // d_j l_(j+d), then l_(j+d)
        for (int a = 1; a <= kn; ++a) {
          double* next = work_.data() + static_cast<std::size_t>(j + a) * ld;
          for (int e = a; e <= kn; ++e) next[e - a] -= col[a] * scaled_[e];
        }
      }
    } else {
      H_ = Kb_ - sigma * Mb_;
      try {
        solver_->factorize(H_);
      } catch (const NumericalError&) {
        return false;
      }
    }
    valid_ = true;
    sigma_ = sigma;
    return true;
  }

  // y = (K - sigma M)^-1 x with the last successful factorization.
  void solve(const double* x, double* y) {
    if (banded_) {
      const int ld = kd_ + 1;
      std::copy(x, x + n_, y);
      for (int j = 0; j < n_; ++j) {  // L z = x
        const double* col = work_.data() + static_cast<std::size_t>(j) * ld;
        const int kn = std::min(kd_, n_ - 1 - j);
        for (int d = 1; d <= kn; ++d) y[j + d] -= col[d] * y[j];
      }
      for (int j = 0; j < n_; ++j) y[j] /= work_[static_cast<std::size_t>(j) * ld];  // D w = z
      for (int j = n_ - 1; j >= 0; --j) {  // L^T y = w
        const double* col = work_.data() + static_cast<std::size_t>(j) * ld;
        const int kn = std::min(kd_, n_ - 1 - j);
        double s = y[j];
        for (int d = 1; d <= kn; ++d) s -= col[d] * y[j + d];
        y[j] = s;
      }
    } else {
      rhs_ = Eigen::Map<const Eigen::VectorXd>(x, n_);
      solver_->solve(rhs_, sol_);
      std::copy(sol_.data(), sol_.data() + n_, y);
    }
  }

  // y = M x
  void mass_times(const double* x, double* y) const {
    if (banded_) {
      const int ld = kd_ + 1;
      std::fill(y, y + n_, 0.0);
      for (int c = 0; c < n_; ++c) {
        const double* col = m_band_.data() + static_cast<std::size_t>(c) * ld;
        y[c] += col[0] * x[c];
        for (int d = 1; d <= kd_ && c + d < n_; ++d) {
          y[c + d] += col[d] * x[c];
          y[c] += col[d] * x[c + d];
        }
      }
    } else {
      Eigen::Map<Eigen::VectorXd>(y, n_) = Mb_ * Eigen::Map<const Eigen::VectorXd>(x, n_);
    }
  }

 private:
  int n_ = 0, kd_ = 0;
  bool banded_ = false;
  std::vector<double> k_band_, m_band_, work_, scaled_;  // lower bands, column-major, ld = kd + 1
  SparseMatrix Kb_, Mb_, H_;
  std::unique_ptr<LinearSolver> solver_;
  Eigen::VectorXd rhs_, sol_;
  bool valid_ = false;
  double sigma_ = 0;
  int factorizations_ = 0;
};

// Spectra's shift-invert operator: y = (K - sigma M)^-1 x.
class ShiftInvertOp {
 public:
  using Scalar = double;
  ShiftInvertOp(ShiftedFactor& f, const std::function<void()>& interrupt) : f_(f), interrupt_(interrupt) {}
  Eigen::Index rows() const { return f_.size(); }
  Eigen::Index cols() const { return f_.size(); }
  void set_shift(double sigma) {
    if (!f_.factor(sigma))
      throw NumericalError(fmt::format("modes: K - sigma M is not positive definite at the shift {:.6g}", sigma));
  }
  void perform_op(const double* x, double* y) const {
    if (interrupt_) interrupt_();
    ++solves_;
    f_.solve(x, y);
  }
  long solves() const { return solves_; }

 private:
  ShiftedFactor& f_;
  const std::function<void()>& interrupt_;
  mutable long solves_ = 0;
};

class MassOp {
 public:
  using Scalar = double;
  explicit MassOp(const ShiftedFactor& f) : f_(f) {}
  Eigen::Index rows() const { return f_.size(); }
  Eigen::Index cols() const { return f_.size(); }
  void perform_op(const double* x, double* y) const { f_.mass_times(x, y); }

 private:
  const ShiftedFactor& f_;
};

}  // namespace

LowestModes lowest_modes(const SparseMatrix& K, const SparseMatrix& M, const DiagonalBlock& b, int k, bool shapes,
                         const std::function<void()>& interrupt) {
  const int n = b.size;
  if (k < 1 || k >= n) throw std::invalid_argument("lowest_modes: need 1 <= k < block size");
  ShiftedFactor f(K, M, b);
  // The shift: 0 when K is positive definite, else below the lowest eigenvalue (see the header).
  double sigma = 0;
  if (interrupt) interrupt();
  if (!f.factor(0.0)) {
    const double scale = f.scale();
    if (!(scale > 0) || !std::isfinite(scale))
      throw NumericalError(fmt::format("modes: the stiffness of a block of {} DOFs is zero or not finite", n));
    double hi = 0, step = 1e-10 * scale, lo = -step;
    int tries = 0;
    while (!f.factor(lo)) {
      if (interrupt) interrupt();
      if (++tries > 40 || !std::isfinite(lo))
        throw NumericalError(
            fmt::format("modes: no shift makes K - sigma M positive definite on a block of {} DOFs (is M?)", n));
      hi = lo;
      step *= 8;
      lo = -step;
    }
    for (int i = 0; i < 3; ++i) {  // lambda_1 is in (lo, hi]: move lo towards it
      const double mid = 0.5 * (lo + hi);
      (f.factor(mid) ? lo : hi) = mid;
    }
    sigma = lo;
  }
  ShiftInvertOp op(f, interrupt);
  MassOp mass(f);
  const int ncv = std::min(n, std::max(2 * k + 1, k + 20));
  Spectra::SymGEigsShiftSolver<ShiftInvertOp, MassOp, Spectra::GEigsMode::ShiftInvert> eigs(op, mass, k, ncv, sigma);
  eigs.init();
  const int found = static_cast<int>(eigs.compute(Spectra::SortRule::LargestAlge, 1000, 1e-13, Spectra::SortRule::SmallestAlge));
  if (eigs.info() != Spectra::CompInfo::Successful || found < k)
    throw NumericalError(fmt::format("modes: the Lanczos eigensolver did not converge on a block of {} DOFs ({} of {} "
                                     "modes after {} solves)",
                                     n, found, k, op.solves()));
  LowestModes out;
  out.lambda = eigs.eigenvalues();
  out.shift = sigma;
  if (shapes) {
    out.shapes = eigs.eigenvectors(k);
    // A fixed sign: the largest entry of each shape positive.
    for (int c = 0; c < k; ++c) {
      Eigen::Index at = 0;
      out.shapes.col(c).cwiseAbs().maxCoeff(&at);
      if (out.shapes(at, c) < 0) out.shapes.col(c) *= -1.0;
    }
  }
  out.factorizations = f.factorizations();
  out.solves = op.solves();
  return out;
}

}  // namespace flexlink
