#pragma once
// Checks of the constant-speed analyses (steady, sweep) that `run` makes of its own time step and
// results: a conditionally stable scheme whose step T / N over one revolution exceeds its stable
// step is refused before any revolution is computed, and a periodic cycle whose closing revolution
// does not come back to its start is an error, not a result.
#include <functional>
#include <string>

#include "core/Scene.hpp"

namespace flexlink {

struct Model;

// The largest closing residual (SteadyState::residual: the largest of |x(T) - x(0)| / max |x| over
// u, v and a) of a cycle that is reported. A cycle solved to working precision closes to 1e-9 or
// better (1e-12 .. 6e-10 over the seed scenes at 3 to 720 steps per revolution); a step count too
// small for the scheme to follow the motion (1 or 2 per revolution) leaves 0.1 .. 2.
inline constexpr double kMaxClosingResidual = 1e-6;

// The scene's scheme checked for the cycle before any revolution is computed, InputError otherwise:
// modal_exponential is refused at integrator.type (it integrates one constant M, C, K_e; the
// shooting integrates a replicated system without one); a conditionally stable scheme whose step
// period / steps exceeds its stable step over the revolution (the highest frequency sampled over
// one revolution, as run samples its motion) is refused naming both steps. `between` is called
// before each sampled instant (it may throw: an interrupt).
void require_stable_cycle_step(const Scene& scene, Model& model, double period, long steps,
                               const std::function<void()>& between = {});

// NumericalError when `residual` exceeds kMaxClosingResidual (or is not finite): names the speed,
// the residual, the limit and the steps per revolution. `what` names the analysis ("steady").
void require_closed_cycle(const std::string& what, double omega, long steps, double residual);

// The crank speed omega (rad/s) in rpm as the user gave it: the number with the fewest significant
// digits whose conversion x * pi / 30 (the one the "...rpm" speed ranges use) is omega exactly, so
// that 110 rpm is written 110, not omega * 30 / pi = 109.99999999999999; omega * 30 / pi when no
// shorter number converts back to omega.
double rpm_of(double omega);

}  // namespace flexlink
