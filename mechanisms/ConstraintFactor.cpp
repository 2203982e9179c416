#include "mechanisms/ConstraintFactor.hpp"

#include <klu.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <new>
#include <stdexcept>
#include <utility>

namespace flexlink {

namespace {

class DenseFactor final : public ConstraintFactor {
 public:
  explicit DenseFactor(const Eigen::MatrixXd& Js) : lu_(Js) {}
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const override { return lu_.solve(b); }
  Eigen::VectorXd solve_transpose(const Eigen::VectorXd& b) const override { return lu_.transpose().solve(b); }
  double rcond() const override {
    // Eigen's estimate runs its solves through a zero pivot (inf - inf) and can return a finite
    // value for an exactly singular Js (a body free to move: a zero column); such a Js is rcond 0.
    const auto d = lu_.matrixLU().diagonal();
    for (Eigen::Index k = 0; k < d.size(); ++k)
      if (!(std::abs(d[k]) > 0) || !std::isfinite(d[k])) return 0.0;
    const double r = lu_.rcond();
    return std::isfinite(r) ? r : 0.0;
  }
  double det_sign() const override {
    double sign = lu_.permutationP().determinant();
    for (int k = 0; k < lu_.rows(); ++k) sign *= lu_.matrixLU()(k, k) < 0 ? -1.0 : 1.0;
    return sign;
  }
  double det_over(const Eigen::VectorXd& norms) const override {
    double g = lu_.permutationP().determinant();
    for (int k = 0; k < lu_.rows(); ++k) g *= norms[k] > 0 ? lu_.matrixLU()(k, k) / norms[k] : 0.0;
    return g;
  }

 private:
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

klu_common common_settings() {
  klu_common c;
  klu_defaults(&c);
  c.tol = 0.1;               // threshold partial pivoting (KLU's default 0.001 prefers the diagonal more)
  c.scale = 0;               // Js is scaled already
  c.halt_if_singular = 0;    // a singular Js (a toggle) still gets a factor: rcond 0 says so
  return c;
}

// Parity of a permutation (+1 even, -1 odd).
double parity(const int* p, int n) {
  std::vector<char> seen(n, 0);
  double sign = 1;
  for (int i = 0; i < n; ++i) {
    if (seen[i]) continue;
    int len = 0;
    for (int j = i; !seen[j]; j = p[j]) seen[j] = 1, ++len;
    if (len % 2 == 0) sign = -sign;
  }
  return sign;
}

}  // namespace

class KluFactor final : public ConstraintFactor {
 public:
  KluFactor(std::shared_ptr<const SparsePattern> pattern, std::vector<double> values)
      : hold_(std::move(pattern)), p_(*hold_), Ax_(std::move(values)) {
    klu_common c = common_settings();
    numeric_ = klu_factor(const_cast<int*>(p_.Ap_.data()), const_cast<int*>(p_.Ai_.data()), Ax_.data(),
                          static_cast<klu_symbolic*>(p_.symbolic_), &c);
    if (!numeric_) throw std::bad_alloc();
    singular_ = c.status == KLU_SINGULAR;
    const int n = p_.n_;
    const double* u = static_cast<const double*>(numeric_->Udiag);
    const auto* sym = static_cast<const klu_symbolic*>(p_.symbolic_);
    sign_ = parity(numeric_->Pnum, n) * parity(sym->Q, n);
    log_abs_det_ = 0;
    for (int k = 0; k < n; ++k) {
      if (u[k] == 0) sign_ = 0;
      if (u[k] < 0) sign_ = -sign_;
      log_abs_det_ += std::log(std::abs(u[k]));
    }
    if (singular_ || sign_ == 0) {
      rcond_ = 0;
    } else if (klu_condest(const_cast<int*>(p_.Ap_.data()), Ax_.data(), static_cast<klu_symbolic*>(p_.symbolic_),
                           numeric_, &c) && std::isfinite(c.condest) && c.condest > 0) {
      rcond_ = 1 / c.condest;
    } else {
      rcond_ = 0;
    }
  }
  ~KluFactor() override {
    klu_common c = common_settings();
    klu_free_numeric(&numeric_, &c);
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const override {
    Eigen::VectorXd x = b;
    klu_common c = common_settings();
    klu_solve(static_cast<klu_symbolic*>(p_.symbolic_), numeric_, p_.n_, 1, x.data(), &c);
    return x;
  }
  Eigen::VectorXd solve_transpose(const Eigen::VectorXd& b) const override {
    Eigen::VectorXd x = b;
    klu_common c = common_settings();
    klu_tsolve(static_cast<klu_symbolic*>(p_.symbolic_), numeric_, p_.n_, 1, x.data(), &c);
    return x;
  }
  double rcond() const override { return rcond_; }
  double det_sign() const override { return sign_; }
  double det_over(const Eigen::VectorXd& norms) const override {
    if (sign_ == 0) return 0.0;
    double log_norms = 0;
    for (int k = 0; k < p_.n_; ++k) {
      if (!(norms[k] > 0)) return 0.0;
      log_norms += std::log(norms[k]);
    }
    return sign_ * std::exp(log_abs_det_ - log_norms);
  }

 private:
  std::shared_ptr<const SparsePattern> hold_;
  const SparsePattern& p_;
  std::vector<double> Ax_;
  klu_numeric* numeric_ = nullptr;
  bool singular_ = false;
  double sign_ = 1, log_abs_det_ = 0, rcond_ = 0;
};

SparsePattern::SparsePattern(int rows, const std::vector<int>& row, const std::vector<int>& col,
                             const std::vector<double>& scale)
    : n_(rows), scale_(scale) {
  // CSC with unique entries; an entry emitted twice takes the later value (as J(r, c) = v would).
  std::map<std::pair<int, int>, int> index;  // (col, row) -> CSC index
  for (std::size_t k = 0; k < row.size(); ++k) index.emplace(std::make_pair(col[k], row[k]), 0);
  Ap_.assign(n_ + 1, 0);
  Ai_.clear();
  int at = 0;
  for (auto& [cr, idx] : index) {
    idx = at++;
    Ai_.push_back(cr.second);
    ++Ap_[cr.first + 1];
  }
  for (int c = 0; c < n_; ++c) Ap_[c + 1] += Ap_[c];
  slot_.resize(row.size());
  for (std::size_t k = 0; k < row.size(); ++k) slot_[k] = index.at({col[k], row[k]});
  klu_common c = common_settings();
  symbolic_ = klu_analyze(n_, Ap_.data(), Ai_.data(), &c);
  if (!symbolic_) throw std::runtime_error("KLU could not analyse the constraint Jacobian's pattern");
}

SparsePattern::~SparsePattern() {
  klu_common c = common_settings();
  auto* s = static_cast<klu_symbolic*>(symbolic_);
  klu_free_symbolic(&s, &c);
}

std::shared_ptr<const ConstraintFactor> SparsePattern::factor(const double* values) const {
  std::vector<double> Ax(Ai_.size(), 0.0);
  for (std::size_t k = 0; k < slot_.size(); ++k) Ax[slot_[k]] = values[k] * scale_[k];
  return std::make_shared<KluFactor>(shared_from_this(), std::move(Ax));
}

std::shared_ptr<const ConstraintFactor> dense_constraint_factor(const Eigen::MatrixXd& Js) {
  return std::make_shared<DenseFactor>(Js);
}

}  // namespace flexlink
