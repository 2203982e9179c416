#include "integrators/ExponentialMidpoint.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

namespace flexlink {

ExponentialMidpoint::ExponentialMidpoint(const SceneNode& node) { node.allow({"type"}); }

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
    mass_.acceleration(sys, solver, s.u, s.v, s.a);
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
  mass_.acceleration(sys, solver, s.u, s.v, s.a);
  ++stats_.steps;
}

}  // namespace flexlink
