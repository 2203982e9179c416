#pragma once
// The generalized-alpha method (J. Chung, G. M. Hulbert, "A time integration algorithm for
// structural dynamics with improved numerical dissipation: the generalized-alpha method",
// J. Appl. Mech. 60, 1993) with the Hilber-Hughes-Taylor method as a preset (H. M. Hilber,
// T. J. R. Hughes, R. L. Taylor, "Improved numerical dissipation for time integration algorithms
// in structural dynamics", Earthquake Eng. Struct. Dyn. 5, 1977).
//
// Convention (Chung-Hulbert): alpha_m and alpha_f weight the OLD values,
//     M a_{n+1-am} + C v_{n+1-af} + K u_{n+1-af} = F(t_{n+1-af}),  x_{n+1-a} = (1-a) x_{n+1} + a x_n,
// with Newmark's update for u_{n+1}, v_{n+1}; K, C, M and F are evaluated at t_n + (1-af) dt.
//  - generalized_alpha(rho_inf), rho_inf in [0, 1]: am = (2 rho - 1)/(rho + 1), af = rho/(rho + 1),
//    gamma = 1/2 - am + af, beta = (1 - am + af)^2 / 4; spectral radius rho_inf as omega dt -> inf.
//  - hht(alpha), alpha in [-1/3, 0] (Hilber's sign: alpha <= 0 dissipates): am = 0, af = -alpha,
//    gamma = (1 - 2 alpha)/2, beta = (1 - alpha)^2/4; rho_inf = (1 + alpha)/(1 - alpha).
//    alpha = 0 is Newmark's average acceleration.
// Solved for du = u_{n+1} - u_n. State.a carries the scheme's acceleration variable a_n.
#include "integrators/Integrator.hpp"
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class GeneralizedAlpha final : public Integrator {
 public:
  GeneralizedAlpha(double alpha_m, double alpha_f, double beta, double gamma, std::string label);
  static GeneralizedAlpha chung_hulbert(double rho_inf);
  static GeneralizedAlpha hht(double alpha);
  explicit GeneralizedAlpha(const GeneralizedAlphaParams& p) : GeneralizedAlpha(chung_hulbert(p.rho_inf)) {}
  explicit GeneralizedAlpha(const HhtParams& p) : GeneralizedAlpha(hht(p.alpha)) {}

  std::string name() const override { return label_; }
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) override;
  void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) override;

  double alpha_m() const { return am_; }
  double alpha_f() const { return af_; }
  double beta() const { return beta_; }
  double gamma() const { return gamma_; }

 private:
  double am_, af_, beta_, gamma_;
  std::string label_;
  FactoredOperator H_;
  Vector F_, rhs_, work_, mw_, du_, a_;
};

}  // namespace flexlink
