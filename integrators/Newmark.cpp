#include "integrators/Newmark.hpp"

#include <cmath>

#include "core/Error.hpp"

namespace flexlink {

Newmark::Newmark(double beta, double gamma) : beta_(beta), gamma_(gamma) {}

std::string Newmark::name() const { return describe(NewmarkParams{.beta = beta_, .gamma = gamma_}); }

double Newmark::stability_limit() const {
  if (2 * beta_ >= gamma_) return std::numeric_limits<double>::infinity();
  return 1.0 / std::sqrt(gamma_ / 2 - beta_);
}

void Newmark::start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) {
  start_at_rest_or_consistent(sys, solver, s, consistent);
}

void Newmark::step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) {
  const double b = beta_, g = gamma_;
  const double a0 = 1.0 / (b * dt * dt), a1 = 1.0 / (b * dt), a2 = 1.0 / (2 * b) - 1.0;
  const double c0 = g / (b * dt), c1 = 1.0 - g / b, c2 = dt * (1.0 - g / (2 * b));
  sys.set_time(s.t + dt);
  H_.update(sys, solver, a0, c0, 1.0);
  // a_{n+1} = a0 du - a1 v_n - a2 a_n ;  v_{n+1} = c0 du + c1 v_n + c2 a_n
  // (a0 M + c0 C + K) du = F - K u_n + M (a1 v_n + a2 a_n) - C (c1 v_n + c2 a_n)
  // The element-wise updates are written as loops that do two or three of them in one pass over
  // the vectors (a replicated system's are long); each entry's arithmetic is unchanged.
  const Eigen::Index n = s.u.size();
  sys.load(F_);
  sys.apply(0.0, 0.0, 1.0, s.u, work_);
  rhs_.resize(n);
  double* r = rhs_.data();
  double* w = work_.data();
  const double* v = s.v.data();
  const double* a = s.a.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    r[i] = F_[i] - w[i];
    w[i] = a1 * v[i] + a2 * a[i];
  }
  Vector& mv = du_;  // reuse as scratch before the solve
  sys.apply(1.0, 0.0, 0.0, work_, mv);
  if (sys.has_damping()) {
    const double* p = mv.data();
    for (Eigen::Index i = 0; i < n; ++i) {
      r[i] += p[i];
      w[i] = c1 * v[i] + c2 * a[i];
    }
    sys.apply(0.0, 1.0, 0.0, work_, mv);
    rhs_ -= mv;
  } else {
    rhs_ += mv;
  }
  H_.solve(rhs_, du_);
  double* u = s.u.data();
  double* vn = s.v.data();
  double* an = s.a.data();
  const double* d = du_.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    u[i] += d[i];
    const double next_a = a0 * d[i] - a1 * vn[i] - a2 * an[i];  // a_{n+1}
    vn[i] = c0 * d[i] + c1 * vn[i] + c2 * an[i];
    an[i] = next_a;
  }
  s.t += dt;
  ++stats_.steps;
}

}  // namespace flexlink
