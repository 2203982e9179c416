#include "integrators/RungeKutta4.hpp"

#include <cmath>

namespace flexlink {

double RungeKutta4::stability_limit() const { return 2.0 * std::sqrt(2.0); }

void RungeKutta4::start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) {
  stats_ = {};
  // The scheme does not carry an acceleration: s.a is for output only.
  mass_.start(sys, solver, s, consistent);
}

void RungeKutta4::step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) {
  const double t = s.t, h = dt;
  ku_[0] = s.v;
  mass_.acceleration_at(sys, solver, t, s.u, s.v, kv_[0]);
  u_ = s.u + (h / 2) * ku_[0];
  v_ = s.v + (h / 2) * kv_[0];
  ku_[1] = v_;
  mass_.acceleration_at(sys, solver, t + h / 2, u_, v_, kv_[1]);
  u_ = s.u + (h / 2) * ku_[1];
  v_ = s.v + (h / 2) * kv_[1];
  ku_[2] = v_;
  mass_.acceleration_at(sys, solver, t + h / 2, u_, v_, kv_[2]);
  u_ = s.u + h * ku_[2];
  v_ = s.v + h * kv_[2];
  ku_[3] = v_;
  mass_.acceleration_at(sys, solver, t + h, u_, v_, kv_[3]);
  s.u += (h / 6) * (ku_[0] + 2 * ku_[1] + 2 * ku_[2] + ku_[3]);
  s.v += (h / 6) * (kv_[0] + 2 * kv_[1] + 2 * kv_[2] + kv_[3]);
  s.t = t + h;
  mass_.acceleration(sys, s.u, s.v, s.a);  // the system is at t + h
  ++stats_.steps;
}

}  // namespace flexlink
