#pragma once
// The time loop every analysis shares, apart from any scene: a transient run, the one-revolution
// map of the steady-state shooting, a Floquet monodromy column, a benchmark.
//
// Contract: `s` is the committed state at t0 and `integrator.start(sys, solver, s, ...)` has been
// called for it (or a previous integrate() ended there). integrate() takes `steps` equal steps of
// dt = (t1 - t0) / steps; after step k the state's time is t0 + (t1 - t0) k / steps, evaluated as written
// (no drift by summing dt: it replaces the step's own t + dt), the system's coefficients are at the
// step's t + dt (equal to it or one rounding apart: 74 of 240 steps over [0, 3 s]), and after_step(k, s)
// is called when given. It may throw to abandon the loop.
#include <functional>

#include "core/LinearSolver.hpp"
#include "core/SecondOrderSystem.hpp"
#include "integrators/Integrator.hpp"

namespace flexlink {

void integrate(SecondOrderSystem& sys, Integrator& integrator, LinearSolver& solver, State& s, double t0, double t1,
               long steps, const std::function<void(long, const State&)>& after_step = {});

}  // namespace flexlink
