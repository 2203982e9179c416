#pragma once
// A small dense SecondOrderSystem for integrator tests: M u'' + C u' + K(t) u = F(t) with
// user-given matrices and functions, no mechanism. Every set_time() counts as a matrix change.
#include <Eigen/Dense>

#include <functional>

#include "core/SecondOrderSystem.hpp"

namespace flexlink::testing {

class DenseTestSystem final : public SecondOrderSystem {
 public:
  using MatrixAt = std::function<Eigen::MatrixXd(double)>;
  using VectorAt = std::function<Vector(double)>;
  DenseTestSystem(Eigen::MatrixXd M, Eigen::MatrixXd C, MatrixAt K, VectorAt F)
      : M_(std::move(M)), C_(std::move(C)), Kf_(std::move(K)), Ff_(std::move(F)) {
    const int n = static_cast<int>(M_.rows());
    Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(n, n);
    pattern_ = ones.sparseView();
    pattern_.makeCompressed();
    set_time(0.0);
  }
  Eigen::Index size() const override { return M_.rows(); }
  bool symmetric() const override {
    return M_.isApprox(M_.transpose()) && C_.isApprox(C_.transpose()) && K_.isApprox(K_.transpose());
  }
  void set_time(double t) override {
    t_ = t;
    K_ = Kf_(t);
    F_ = Ff_(t);
    ++revision_;
  }
  double time() const override { return t_; }
  const SparseMatrix& pattern() const override { return pattern_; }
  void assemble(double cM, double cC, double cK, SparseMatrix& H) const override {
    const Eigen::MatrixXd D = cM * M_ + cC * C_ + cK * K_;
    for (int j = 0; j < H.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(H, j); it; ++it) it.valueRef() = D(it.row(), it.col());
  }
  void apply(double cM, double cC, double cK, const Vector& x, Vector& y) const override {
    y = (cM * M_ + cC * C_ + cK * K_) * x;
  }
  void load(Vector& F) const override { F = F_; }
  std::uint64_t matrix_revision() const override { return revision_; }
  bool has_damping() const override { return C_.norm() > 0; }
  bool mass_is_diagonal() const override { return M_.isDiagonal(); }

 private:
  Eigen::MatrixXd M_, C_, K_;
  MatrixAt Kf_;
  VectorAt Ff_;
  Vector F_;
  double t_ = 0;
  std::uint64_t revision_ = 0;
  SparseMatrix pattern_;
};

}  // namespace flexlink::testing
