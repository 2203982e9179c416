#include "integrators/ModePropagator.hpp"

#include <cmath>
#include <complex>

namespace flexlink {

namespace {

// phi_0 ... phi_3 at z (real or complex). |z| < 1: the series of phi_3 (24 terms, remainder below
// 1/27!) and the recurrence downwards, phi_{k-1} = z phi_k + 1/(k-1)!, which multiplies the
// rounding by |z| < 1; otherwise exp and the recurrence upwards, which divides it by |z| >= 1.
template <class T>
std::array<T, 4> phis(T z) {
  std::array<T, 4> p;
  if (std::abs(z) < 1.0) {
    T term = 1.0 / 6.0, sum = term;
    for (int j = 1; j < 25; ++j) {
      term *= z / static_cast<double>(j + 3);
      sum += term;
    }
    p[3] = sum;
    p[2] = z * p[3] + 0.5;
    p[1] = z * p[2] + 1.0;
    p[0] = z * p[1] + 1.0;
  } else {
    p[0] = std::exp(z);
    p[1] = (p[0] - 1.0) / z;
    p[2] = (p[1] - 1.0) / z;
    p[3] = (p[2] - 0.5) / z;
  }
  return p;
}

}  // namespace

ModePropagator ModePropagator::compute(double lambda, double d, double tau) {
  // The eigenvalues of X = tau A are m +- delta: m = -tau d / 2, delta^2 = m^2 - det X with
  // det X = tau^2 lambda.
  const double m = -0.5 * tau * d;
  const double det = tau * tau * lambda;
  const double delta2 = m * m - det;
  // E_0 = (e^{mu1} + e^{mu2}) / 2 and O_0 = exp[mu1, mu2] in closed form.
  double E0 = 0, O0 = 0, w = 0, dl = 0, mu1 = 0, mu2 = 0;
  if (delta2 < 0) {  // underdamped: mu = m +- i w
    w = std::sqrt(-delta2);
    const double em = std::exp(m);
    E0 = em * std::cos(w);
    O0 = em * std::sin(w) / w;
  } else if (delta2 <= 1.0) {  // critically damped or slightly overdamped: no overflow in cosh
    dl = std::sqrt(delta2);
    const double em = std::exp(m);
    E0 = em * std::cosh(dl);
    O0 = dl == 0 ? em : em * std::sinh(dl) / dl;
  } else {  // overdamped: two real exponentials (e^m alone may underflow while cosh overflows)
    dl = std::sqrt(delta2);
    mu2 = m - dl;         // the fast root, no cancellation (m <= 0)
    mu1 = det / mu2;      // the slow root from the product mu1 mu2 = det, no cancellation
    const double e1 = std::exp(mu1), e2 = std::exp(mu2);
    E0 = 0.5 * (e1 + e2);
    O0 = (e1 - e2) / (2 * dl);
  }
  // O_k = phi_k[mu1, mu2], k = 1, 2, 3.
  std::array<double, 4> O{O0, 0, 0, 0};
  if (delta2 < -0.25) {
    const std::array<std::complex<double>, 4> p = phis(std::complex<double>(m, w));
    for (int k = 1; k < 4; ++k) O[k] = p[k].imag() / w;
  } else if (delta2 > 0.25) {
    if (mu2 == 0) mu2 = m - dl, mu1 = det / mu2;
    const std::array<double, 4> p1 = phis(mu1), p2 = phis(mu2);
    for (int k = 1; k < 4; ++k) O[k] = (p1[k] - p2[k]) / (2 * dl);
  } else if (std::abs(m) <= 1.0) {
    // phi_k(X) = sum_j X^j / (j + k)!, X^j = alpha_j I + beta_j (X - m I); |alpha_j|, |beta_j|
    // <= 1.5^j, 34 terms leave less than 1.5^34 / 34! ~ 1e-32.
    double alpha = 1, beta = 0;
    double inv[4] = {1.0, 1.0, 0.5, 1.0 / 6.0};  // 1/(j + k)! for j = 0
    for (int j = 0; j < 34; ++j) {
      for (int k = 1; k < 4; ++k) O[k] += beta * inv[k];
      const double next_alpha = m * alpha + delta2 * beta;
      beta = alpha + m * beta;
      alpha = next_alpha;
      for (int k = 1; k < 4; ++k) inv[k] /= static_cast<double>(j + 1 + k);
    }
  } else {
    // Taylor coefficients a_{k,n} = phi_k^{(n)}(m) / n!: a_{0,n} = e^m / n!, and from
    // (m + e) phi_{k+1}(m + e) = phi_k(m + e) - 1/k!:  m a_{k+1,n} = a_{k,n} - [n = 0]/k! - a_{k+1,n-1}.
    // O_k = sum_j a_{k,2j+1} delta^{2j}; |delta^2| <= 1/4 and |a| <= 1 here: 29 terms.
    constexpr int J = 29, N = 2 * J + 2;
    double a[4][N];
    a[0][0] = std::exp(m);
    for (int n = 1; n < N; ++n) a[0][n] = a[0][n - 1] / n;
    const double inv_fact[3] = {1.0, 1.0, 0.5};
    for (int k = 0; k < 3; ++k) {
      a[k + 1][0] = (a[k][0] - inv_fact[k]) / m;
      for (int n = 1; n < N; ++n) a[k + 1][n] = (a[k][n] - a[k + 1][n - 1]) / m;
    }
    for (int k = 1; k < 4; ++k) {
      double s = 0;
      for (int j = J; j >= 0; --j) s = a[k][2 * j + 1] + delta2 * s;
      O[k] = s;
    }
  }
  ModePropagator P;
  P.eqq = E0 - m * O0;
  P.epp = E0 + m * O0;
  P.eqp = tau * O0;
  P.epq = -tau * lambda * O0;
  for (int k = 1; k < 4; ++k) {
    P.phi_q[k - 1] = tau * O[k];
    P.phi_p[k - 1] = O[k - 1];
  }
  return P;
}

}  // namespace flexlink
