#include "integrators/DormandPrince.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/Error.hpp"

namespace flexlink {

namespace {
// Butcher tableau of DOPRI5 (Hairer-Norsett-Wanner I, table II.5.2).
constexpr double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
constexpr double A[7][6] = {
    {},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
// Difference of the 5th- and 4th-order weights: e = h sum_i E[i] k_i.
constexpr double E[7] = {71.0 / 57600, 0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
}  // namespace

DormandPrince::DormandPrince(double rtol, double atol, double atol_velocity)
    : rtol_(rtol), atol_(atol), atol_v_(atol_velocity) {}

std::string DormandPrince::name() const {
  return describe(DormandPrinceParams{.rtol = rtol_, .atol = atol_, .atol_velocity = atol_v_});
}

void DormandPrince::start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) {
  stats_ = {};
  h_ = 0;
  err_old_ = 1e-4;
  mass_.start(sys, solver, s, consistent);
}

double DormandPrince::error_norm(const State& s) const {
  double sum = 0;
  const Eigen::Index n = s.u.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double su = atol_ + rtol_ * std::max(std::abs(s.u[i]), std::abs(u_[i]));
    const double sv = atol_v_ + rtol_ * std::max(std::abs(s.v[i]), std::abs(v_[i]));
    sum += (eu_[i] / su) * (eu_[i] / su) + (ev_[i] / sv) * (ev_[i] / sv);
  }
  return std::sqrt(sum / static_cast<double>(2 * n));
}

void DormandPrince::step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) {
  const double t_end = s.t + dt;
  // k1 = f(t, y): the committed state's own derivative (exact FSAL after an accepted step).
  ku_[0] = s.v;
  mass_.acceleration_at(sys, solver, s.t, s.u, s.v, kv_[0]);
  if (h_ <= 0) {  // Hairer's initial step guess: from |y|, |f| and a trial Euler step.
    const double d0 = std::sqrt(s.u.squaredNorm() / (atol_ * atol_) + s.v.squaredNorm() / (atol_v_ * atol_v_));
    const double d1 =
        std::sqrt(ku_[0].squaredNorm() / (atol_ * atol_) + kv_[0].squaredNorm() / (atol_v_ * atol_v_));
    h_ = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h_ = std::min(h_, dt);
  }
  while (s.t < t_end) {
    const bool last = s.t + h_ >= t_end * (1 - 1e-14) || s.t + 1.01 * h_ >= t_end;
    const double h = last ? t_end - s.t : h_;
    if (!(h > 1e-14 * std::max(1.0, std::abs(s.t))))
      throw NumericalError(fmt::format("dopri5: step size {:.3g} s underflows at t = {:.9g} s", h, s.t));
    for (int i = 1; i < 7; ++i) {
      u_ = s.u;
      v_ = s.v;
      for (int j = 0; j < i; ++j) {
        if (A[i][j] == 0) continue;
        u_ += (h * A[i][j]) * ku_[j];
        v_ += (h * A[i][j]) * kv_[j];
      }
      ku_[i] = v_;
      mass_.acceleration_at(sys, solver, i == 6 || i == 5 ? (last ? t_end : s.t + h) : s.t + c[i] * h, u_, v_, kv_[i]);
    }
    // u_, v_ now hold the 5th-order solution (stage 7 is evaluated there: FSAL).
    eu_ = (h * E[0]) * ku_[0];
    ev_ = (h * E[0]) * kv_[0];
    for (int i = 2; i < 7; ++i) {
      eu_ += (h * E[i]) * ku_[i];
      ev_ += (h * E[i]) * kv_[i];
    }
    double err = error_norm(s);
    if (!std::isfinite(err)) err = 1e10;
    // PI control (Hairer's dopri5: beta = 0.04, safety 0.9, factor in [1/10, 5]).
    const double beta = 0.04, expo = 0.2 - 0.75 * beta;
    const double fac11 = std::pow(err, expo);
    if (err <= 1.0) {
      double fac = fac11 / std::pow(err_old_, beta) / 0.9;
      fac = std::clamp(fac, 1.0 / 5, 10.0);
      err_old_ = std::max(err, 1e-4);
      s.u = u_;
      s.v = v_;
      s.a = kv_[6];
      s.t = last ? t_end : s.t + h;
      ku_[0] = ku_[6];
      kv_[0] = kv_[6];
      ++stats_.steps;
      const double proposal = h / fac;
      if (!last || proposal < h_) h_ = proposal;  // a clipped last step does not shrink the proposal
    } else {
      h_ = h / std::min(10.0, fac11 / 0.9);
      ++stats_.rejected;
    }
    if (stats_.steps + stats_.rejected > 100000000L)
      throw NumericalError(fmt::format("dopri5: more than 1e8 internal steps by t = {:.9g} s", s.t));
  }
}

}  // namespace flexlink
