#include "integrators/ExponentialMidpoint.hpp"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

namespace flexlink {

namespace {

// For y = lambda h^2 (x^2, negative for an unstable mode): c = cos x, g1 = sin x / x,
// g2 = (1 - cos x) / x^2, g3 = (x - sin x) / x^3, with their hyperbolic continuations for y < 0
// and Taylor series in y near 0 (no cancellation).
struct ModeFunctions {
  double c, g1, g2, g3;
};
ModeFunctions mode_functions(double y) {
  ModeFunctions f{};
  if (std::abs(y) < 0.25) {
    double term = 1.0;  // (-y)^k / (2k)!
    f = {0, 0, 0, 0};
    for (int k = 0; k < 12; ++k) {
      const double n = 2.0 * k;
      f.c += term;
      f.g1 += term / (n + 1);
      f.g2 += term / ((n + 1) * (n + 2));
      f.g3 += term / ((n + 1) * (n + 2) * (n + 3));
      term *= -y / ((n + 1) * (n + 2));
    }
  } else if (y > 0) {
    const double x = std::sqrt(y);
    f = {std::cos(x), std::sin(x) / x, (1 - std::cos(x)) / y, (x - std::sin(x)) / (y * x)};
  } else {
    const double x = std::sqrt(-y);
    f = {std::cosh(x), std::sinh(x) / x, (1 - std::cosh(x)) / y, (x - std::sinh(x)) / (y * x)};
  }
  return f;
}

}  // namespace

void ExponentialMidpoint::start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) {
  stats_ = {};
  blocks_ = diagonal_blocks(sys.pattern());
  M_ = C_ = K_ = sys.pattern();
  sys.set_time(s.t);
  sys.load(F0_);
  f0_time_ = s.t;
  have_f0_ = true;
  mass_.update(sys, solver);
  if (consistent)
    mass_.acceleration(sys, s.u, s.v, s.a);
  else
    s.a = Vector::Zero(sys.size());
}

void ExponentialMidpoint::step(SecondOrderSystem& sys, LinearSolver& solver, double h, State& s) {
  const double t0 = s.t;
  if (!have_f0_ || std::abs(f0_time_ - t0) > 1e-12 * std::max(1.0, std::abs(t0))) {
    sys.set_time(t0);
    sys.load(F0_);
  }
  sys.set_time(t0 + h / 2);
  sys.assemble(1.0, 0.0, 0.0, M_);
  sys.assemble(0.0, 1.0, 0.0, C_);
  sys.assemble(0.0, 0.0, 1.0, K_);
  sys.set_time(t0 + h);
  sys.load(F1_);
  for (const DiagonalBlock& b : blocks_) {
    const int n = b.size;
    if (sys.symmetric()) {
      const Eigen::MatrixXd Cb = dense_block(C_, b);
      if (Cb.isZero(0.0)) {  // undamped: modal step, q = Phi^T M u with Phi^T M Phi = I
        const Eigen::MatrixXd Mb = dense_block(M_, b);
        const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(dense_block(K_, b), Mb);
        if (es.info() == Eigen::Success) {
          const Eigen::MatrixXd& Phi = es.eigenvectors();
          const Vector q0 = Phi.transpose() * (Mb * s.u.segment(b.offset, n));
          const Vector p0 = Phi.transpose() * (Mb * s.v.segment(b.offset, n));
          const Vector f0 = Phi.transpose() * F0_.segment(b.offset, n);
          const Vector f1 = Phi.transpose() * (F1_.segment(b.offset, n) - F0_.segment(b.offset, n)) / h;
          Vector q(n), p(n);
          for (int i = 0; i < n; ++i) {
            const double lambda = es.eigenvalues()[i];
            const ModeFunctions g = mode_functions(lambda * h * h);
            q[i] = g.c * q0[i] + h * g.g1 * p0[i] + h * h * (g.g2 * f0[i] + h * g.g3 * f1[i]);
            p[i] = -lambda * h * g.g1 * q0[i] + g.c * p0[i] + h * (g.g1 * f0[i] + h * g.g2 * f1[i]);
          }
          s.u.segment(b.offset, n) = Phi * q;
          s.v.segment(b.offset, n) = Phi * p;
          continue;
        }
      }
    }
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(dense_block(M_, b));
    const Eigen::MatrixXd MK = lu.solve(dense_block(K_, b));
    const Eigen::MatrixXd MC = lu.solve(dense_block(C_, b));
    const Vector f0 = lu.solve(F0_.segment(b.offset, n));
    const Vector f1 = lu.solve(F1_.segment(b.offset, n));
    const double sigma = std::sqrt(std::max(MK.cwiseAbs().rowwise().sum().maxCoeff(), 1e-300));
    aug_.setZero(2 * n + 2, 2 * n + 2);
    aug_.block(0, n, n, n).diagonal().setConstant(sigma);
    aug_.block(n, 0, n, n) = -MK / sigma;
    aug_.block(n, n, n, n) = -MC;
    aug_.col(2 * n).segment(n, n) = (f1 - f0) / (h * sigma);
    aug_.col(2 * n + 1).segment(n, n) = f0 / sigma;
    aug_(2 * n, 2 * n + 1) = 1.0;
    aug_ *= h;
    exp_ = aug_.exp();
    Vector z(2 * n);
    z << s.u.segment(b.offset, n), s.v.segment(b.offset, n) / sigma;
    const Vector z1 = exp_.topLeftCorner(2 * n, 2 * n) * z + exp_.col(2 * n + 1).head(2 * n);
    s.u.segment(b.offset, n) = z1.head(n);
    s.v.segment(b.offset, n) = sigma * z1.tail(n);
  }
  F0_.swap(F1_);
  f0_time_ = t0 + h;
  s.t = t0 + h;
  mass_.update(sys, solver);
  mass_.acceleration(sys, s.u, s.v, s.a);
  ++stats_.steps;
}

}  // namespace flexlink
