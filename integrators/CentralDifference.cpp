#include "integrators/CentralDifference.hpp"

namespace flexlink {

void CentralDifference::start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) {
  stats_ = {};
  mass_.start(sys, solver, s, consistent);
}

void CentralDifference::step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) {
  s.u += dt * s.v + (0.5 * dt * dt) * s.a;
  predicted_ = s.v + dt * s.a;
  sys.set_time(s.t + dt);
  mass_.update(sys, solver);
  mass_.acceleration(sys, s.u, predicted_, a_);
  s.v += (0.5 * dt) * (s.a + a_);
  s.a = a_;
  s.t += dt;
  ++stats_.steps;
}

}  // namespace flexlink
