#include "analyses/Integrate.hpp"

#include <stdexcept>

namespace flexlink {

void integrate(SecondOrderSystem& sys, Integrator& integrator, LinearSolver& solver, State& s, double t0, double t1,
               long steps, const std::function<void(long, const State&)>& after_step) {
  if (steps < 1) throw std::invalid_argument("integrate: steps must be at least 1");
  const double span = t1 - t0;
  const double dt = span / static_cast<double>(steps);
  for (long k = 1; k <= steps; ++k) {
    integrator.step(sys, solver, dt, s);
    s.t = t0 + span * static_cast<double>(k) / static_cast<double>(steps);
    if (after_step) after_step(k, s);
  }
}

}  // namespace flexlink
