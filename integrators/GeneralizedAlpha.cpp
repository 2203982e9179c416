#include "integrators/GeneralizedAlpha.hpp"

namespace flexlink {

GeneralizedAlpha::GeneralizedAlpha(double alpha_m, double alpha_f, double beta, double gamma, std::string label)
    : am_(alpha_m), af_(alpha_f), beta_(beta), gamma_(gamma), label_(std::move(label)) {}

GeneralizedAlpha GeneralizedAlpha::chung_hulbert(double rho) {
  const double am = (2 * rho - 1) / (rho + 1), af = rho / (rho + 1);
  const double g = 0.5 - am + af, b = 0.25 * (1 - am + af) * (1 - am + af);
  return GeneralizedAlpha(am, af, b, g, describe(GeneralizedAlphaParams{.rho_inf = rho}));
}

GeneralizedAlpha GeneralizedAlpha::hht(double alpha) {
  return GeneralizedAlpha(0.0, -alpha, 0.25 * (1 - alpha) * (1 - alpha), 0.5 - alpha,
                          describe(HhtParams{.alpha = alpha}));
}

void GeneralizedAlpha::start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) {
  start_at_rest_or_consistent(sys, solver, s, consistent);
}

void GeneralizedAlpha::step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) {
  const double b = beta_, g = gamma_, am = am_, af = af_;
  const double a0 = 1.0 / (b * dt * dt), a1 = 1.0 / (b * dt), a2 = 1.0 / (2 * b) - 1.0;
  const double c0 = g / (b * dt), c1 = 1.0 - g / b, c2 = dt * (1.0 - g / (2 * b));
  // a_{n+1} = a0 du - a1 v_n - a2 a_n ;  v_{n+1} = c0 du + c1 v_n + c2 a_n
  // [(1-am) a0 M + (1-af) c0 C + (1-af) K] du
  //     = F - K u_n + M [(1-am)(a1 v_n + a2 a_n) - am a_n] - C [(1-af)(c1 v_n + c2 a_n) + af v_n]
  sys.set_time(s.t + (1 - af) * dt);
  H_.update(sys, solver, (1 - am) * a0, (1 - af) * c0, 1 - af);
  sys.load(F_);
  sys.apply(0.0, 0.0, 1.0, s.u, work_);
  rhs_ = F_ - work_;
  work_ = (1 - am) * (a1 * s.v + a2 * s.a) - am * s.a;
  sys.apply(1.0, 0.0, 0.0, work_, mw_);
  rhs_ += mw_;
  work_ = (1 - af) * (c1 * s.v + c2 * s.a) + af * s.v;
  sys.apply(0.0, 1.0, 0.0, work_, mw_);
  rhs_ -= mw_;
  H_.solve(rhs_, du_);
  s.u += du_;
  a_ = a0 * du_ - a1 * s.v - a2 * s.a;
  s.v = c0 * du_ + c1 * s.v + c2 * s.a;
  s.a = a_;
  s.t += dt;
  if (af != 0) sys.set_time(s.t);  // the contract: coefficients at the committed time
  ++stats_.steps;
}

}  // namespace flexlink
