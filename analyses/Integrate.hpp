#pragma once
// The time loop every analysis shares, apart from any scene: a transient run, the one-revolution
// map of the steady-state shooting, a Floquet monodromy column, a benchmark.
//
// Contract: `s` is the committed state at t0 and `integrator.start(sys, solver, s, ...)` has been
// called for it (or a previous integrate() ended there). integrate() takes `steps` equal steps of
// dt = (t1 - t0) / steps; after step k the state's time is t0 + (t1 - t0) k / steps, evaluated as written
// (no drift by summing dt), the system's coefficients are at that time, and after_step(k, s) is called
// when given. It may throw to abandon the loop.
#include <functional>

#include "core/LinearSolver.hpp"
#include "core/SecondOrderSystem.hpp"
#include "integrators/Integrator.hpp"

namespace flexlink {

void integrate(SecondOrderSystem& sys, Integrator& integrator, LinearSolver& solver, State& s, double t0, double t1,
               long steps, const std::function<void(long, const State&)>& after_step = {});

}  // namespace flexlink
