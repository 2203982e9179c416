#pragma once
// Closed-form propagators of one damped mode q'' + d q' + lambda q = g over a step tau: with
// A = [[0, 1], [-lambda, -d]] and e2 = (0, 1), the 2 x 2 exponential exp(tau A) and the vectors
// phi_k(tau A) e2, k = 1, 2, 3 (phi_0 = exp, phi_k(z) = (phi_{k-1}(z) - 1/(k-1)!) / z; Hochbruck &
// Ostermann, Acta Numerica 19, 2010, sec. 2.1). modal_exponential needs them once per mode and
// step size.
//
// Method (docs/integrators.md, "Closed-form mode propagators"). In balanced coordinates
// (sigma q, q'), sigma = max(sqrt|lambda|, 1/tau), X = tau A becomes [[0, a], [b, c]] with
// a = tau sigma, b = -tau lambda / sigma, c = -tau d. Its eigenvalues are m +- delta, m = c/2,
// delta^2 = tau^2 (d^2/4 - lambda) (negative: underdamped, zero: critically damped, positive:
// overdamped). For any entire f, f(X) = E_f I + O_f (X - m I) with the even part
// E_f = (f(m + delta) + f(m - delta)) / 2 and the divided difference O_f = f[m + delta, m - delta],
// both entire functions of delta^2 (Cayley-Hamilton: (X - m I)^2 = delta^2 I). With
// z phi_k(z) = phi_{k-1}(z) - 1/(k-1)!, the second row of phi_k(X) e2 is O_{phi_{k-1}}, so
//     exp(X) = [[E_0 - m O_0, a O_0], [b O_0, E_0 + m O_0]],  phi_k(X) e2 = (a O_k, O_{k-1}).
// E_0, O_0 are e^m (cos, sin(w)/w), e^m (cosh, sinh(delta)/delta) or two real exponentials.
// O_1..O_3 come from one of three forms, each used where it has no cancellation:
//  - |delta^2| > 1/4: phi_k at the two eigenvalues (complex conjugate or real) divided by 2 delta;
//  - |delta^2| <= 1/4, |m| <= 1: the power series sum_j (X^j e2) / (j + k)!, X^j = alpha_j I + beta_j (X - m I);
//  - |delta^2| <= 1/4, |m| > 1: the Taylor series about m in delta^2, its coefficients by the
//    recurrence of phi_k's Taylor coefficients, which divides by |m| > 1.
// Near critical damping (delta^2 -> 0 from either side) only the last two are used: no division
// by delta. Checked against Eigen's matrix exponential of the augmented matrix (Sidje 1998) in long
// double, tests/test_integrators_mode_propagator.cpp.
#include <array>

namespace flexlink {

class ModePropagator {
 public:
  // exp(tau A) entries (q = first row), and phi_k(tau A) e2, k = 1, 2, 3, in the original
  // coordinates (q, q').
  double eqq = 0, eqp = 0, epq = 0, epp = 0;
  std::array<double, 3> phi_q{}, phi_p{};

  // Requires tau > 0, d >= 0 (lambda of any sign).
  static ModePropagator compute(double lambda, double d, double tau);
};

}  // namespace flexlink
