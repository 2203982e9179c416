#include "analyses/FloquetKrylov.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "analyses/Integrate.hpp"
#include "core/Error.hpp"

namespace flexlink {

Vector HomogeneousRevolution::apply(const Vector& z) {
  State s;
  s.t = o_.t0;
  s.u = Vector::Zero(hom_.size());
  s.v = s.u;
  integrator_->start(hom_, solver_, s, false);
  s.a = Vector::Zero(hom_.size());
  Eigen::Index at = 0;
  for (const DiagonalBlock& b : blocks_) {
    s.u.segment(b.offset, b.size) = z.segment(at, b.size);
    s.v.segment(b.offset, b.size) = z.segment(at + b.size, b.size);
    s.a.segment(b.offset, b.size) = z.segment(at + 2 * b.size, b.size);
    at += 3 * b.size;
  }
  integrate(hom_, *integrator_, solver_, s, o_.t0, o_.t0 + o_.period, o_.steps);
  Vector out(size_);
  at = 0;
  for (const DiagonalBlock& b : blocks_) {
    out.segment(at, b.size) = s.u.segment(b.offset, b.size);
    out.segment(at + b.size, b.size) = s.v.segment(b.offset, b.size);
    out.segment(at + 2 * b.size, b.size) = s.a.segment(b.offset, b.size);
    at += 3 * b.size;
  }
  ++revolutions_;
  return out;
}

KrylovResult gmres(HomogeneousRevolution& op, const Vector& b, double tol, int max_iterations) {
  KrylovResult r;
  r.z = Vector::Zero(b.size());
  const double beta = b.norm();
  if (beta == 0) {
    r.rcond = 1;
    return r;
  }
  // Hbar is kept as built (for the Ritz values and the conditioning) and, beside it, its QR by
  // Givens rotations (R in `R`, rotations in cs/sn, the rotated right-hand side in g), so the
  // residual |g[k+1]| is known after every iteration at O(k) cost.
  std::vector<Vector> V{b / beta};
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(max_iterations + 1, max_iterations);
  Eigen::MatrixXd R = H;
  Vector cs = Vector::Zero(max_iterations), sn = cs, g = Vector::Zero(max_iterations + 1);
  g[0] = beta;
  int k = 0;
  while (k < max_iterations) {
    Vector w = V[k] - op.apply(V[k]);
    for (int i = 0; i <= k; ++i) {
      H(i, k) = V[i].dot(w);
      w -= H(i, k) * V[i];
    }
    H(k + 1, k) = w.norm();
    for (int i = 0; i <= k + 1; ++i) R(i, k) = H(i, k);
    for (int i = 0; i < k; ++i) {
      const double t = cs[i] * R(i, k) + sn[i] * R(i + 1, k);
      R(i + 1, k) = -sn[i] * R(i, k) + cs[i] * R(i + 1, k);
      R(i, k) = t;
    }
    const double rho = std::hypot(R(k, k), R(k + 1, k));
    cs[k] = rho > 0 ? R(k, k) / rho : 1.0;
    sn[k] = rho > 0 ? R(k + 1, k) / rho : 0.0;
    R(k, k) = rho;
    R(k + 1, k) = 0;
    g[k + 1] = -sn[k] * g[k];
    g[k] = cs[k] * g[k];
    r.residual = std::abs(g[k + 1]) / beta;
    const bool breakdown = H(k + 1, k) <= 1e-14 * beta;
    ++k;
    if (r.residual <= tol || breakdown) break;
    V.push_back(w / H(k, k - 1));
  }
  r.iterations = k;
  const Vector y = R.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
  for (int i = 0; i < k; ++i) r.z += y[i] * V[i];
  // sigma of Hbar from the eigenvalues of Hbar^T Hbar (k x k, symmetric).
  const Eigen::MatrixXd Hbar = H.topLeftCorner(k + 1, k);
  const Vector s2 = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Hbar.transpose() * Hbar, Eigen::EigenvaluesOnly).eigenvalues();
  r.rcond = s2.size() && s2[s2.size() - 1] > 0 ? std::sqrt(std::max(s2[0], 0.0) / s2[s2.size() - 1]) : 0.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(H.topLeftCorner(k, k), false);
  if (!H.topLeftCorner(k + 1, k).allFinite() || es.info() != Eigen::Success)
    throw NumericalError("steady: the Krylov solve of the one-revolution map broke down (values not finite, or its "
                         "Ritz values did not converge)");
  const Eigen::VectorXcd theta = es.eigenvalues();
  for (const auto& t : theta) r.ritz.push_back(1.0 - t);
  return r;
}

ArnoldiResult dominant_multipliers(HomogeneousRevolution& op, const std::vector<DiagonalBlock>& blocks, double dt,
                                   double tol, int max_iterations) {
  const Eigen::Index n = op.size();
  Vector scale(n);  // D: the scaled state is D z
  Eigen::Index at = 0;
  for (const DiagonalBlock& b : blocks) {
    scale.segment(at, b.size).setConstant(1.0);
    scale.segment(at + b.size, b.size).setConstant(dt);
    scale.segment(at + 2 * b.size, b.size).setConstant(dt * dt);
    at += 3 * b.size;
  }
  auto apply = [&](const Vector& y) -> Vector { return scale.cwiseProduct(op.apply(y.cwiseQuotient(scale))); };
  Vector r(n);
  std::uint64_t x = 0x9E3779B97F4A7C15ull;  // splitmix64: the same start on every machine
  for (Eigen::Index i = 0; i < n; ++i) {
    x += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    r[i] = static_cast<double>(z >> 11) * 0x1.0p-53 - 0.5;
  }
  r = scale.cwiseProduct(r);
  Vector q = apply(r);
  ArnoldiResult out;
  double qn = q.norm();
  if (!(qn > 0)) {  // Phi annihilates the start: every multiplier is 0 to working precision
    out.ritz.assign(1, 0.0);
    return out;
  }
  const int m = static_cast<int>(std::min<Eigen::Index>(n, max_iterations));
  Eigen::MatrixXd V(n, m + 1);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
  V.col(0) = q / qn;
  int k = 0;
  bool converged = false;
  while (k < m) {
    Vector w = apply(V.col(k));
    for (int pass = 0; pass < 2; ++pass)  // classical Gram-Schmidt, twice
      for (int i = 0; i <= k; ++i) {
        const double h = V.col(i).dot(w);
        H(i, k) += h;
        w -= h * V.col(i);
      }
    H(k + 1, k) = w.norm();
    ++k;
    const double hnorm = H.topLeftCorner(k + 1, k).norm();
    const bool invariant = H(k, k - 1) <= 1e-14 * hnorm;
    if (!invariant) V.col(k) = w / H(k, k - 1);
    if (k >= 2 || invariant) {
      Eigen::EigenSolver<Eigen::MatrixXd> es(H.topLeftCorner(k, k), true);
      const Eigen::VectorXcd theta = es.eigenvalues();
      Eigen::Index top = 0;
      theta.cwiseAbs().maxCoeff(&top);
      const Eigen::VectorXcd y = es.eigenvectors().col(top);
      const double residual = std::abs(H(k, k - 1) * y[k - 1]) / y.norm();
      out.ritz.assign(theta.data(), theta.data() + theta.size());
      if (invariant || residual <= tol * std::max(std::abs(theta[top]), 1e-300)) {
        converged = true;
        break;
      }
    }
  }
  out.iterations = k;
  if (!converged)
    throw NumericalError(fmt::format(
        "the Floquet multipliers of a block of {} states did not converge in {} revolutions of the Arnoldi iteration; "
        "use fewer points or elements per link",
        n, k));
  std::sort(out.ritz.begin(), out.ritz.end(), [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  return out;
}

}  // namespace flexlink
