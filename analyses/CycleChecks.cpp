#include "analyses/CycleChecks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>

#include "analyses/Simulation.hpp"
#include "analyses/Stability.hpp"
#include "core/Error.hpp"

namespace flexlink {

void require_stable_cycle_step(const Scene& scene, Model& model, double period, long steps,
                               const std::function<void()>& between) {
  if (!scene.integrator) return;  // Newmark's average acceleration: unconditionally stable
  if (scene.integrator->is_map() && scene.integrator->has("type") &&
      scene.integrator->at("type").text() == "modal_exponential")
    scene.integrator->at("type").fail(
        "modal_exponential cannot integrate the steady state's shooting revolutions (it needs one constant M, C "
        "and K_e, and the shooting propagates a replicated system); use exponential_midpoint or newmark");
  const double bound = model.integrator->stability_limit();
  if (std::isinf(bound)) return;
  // The stability walk of run over one revolution at the cycle's own step.
  Scene cycle = scene;
  cycle.t_end = period;
  cycle.steps = steps;
  cycle.dt_ = period / static_cast<double>(steps);
  const StabilityReport r = stability_report(cycle, model, [&between](long, double) {
    if (between) between();
  });
  if (!std::isfinite(r.omega_max))
    throw InputError(scene.file, fmt::format(
        "{} is only conditionally stable, and the highest natural frequency of this scene is not finite "
        "(stiffness or mass out of the range of doubles: check E, I and the masses and their units); use an "
        "unconditionally stable integrator",
        r.integrator));
  const double stable_dt = bound / r.omega_max;
  if (cycle.dt_ <= stable_dt) return;
  const double needed = std::ceil(period / stable_dt);
  constexpr double kMaxSteps = 2e9;  // --steps-per-rev's upper limit
  const std::string advice = needed <= kMaxSteps
                                 ? fmt::format("use --steps-per-rev {} or more,", static_cast<long>(needed))
                                 : fmt::format("it would need {:.3g} steps per revolution: use", needed);
  throw InputError(scene.file, fmt::format(
      "{} is stable only for omega dt <= {:.4g}: the cycle's step T / {} at omega = {:.6g} rad/s, {:.6g} s, exceeds "
      "its stable step {:.6g} s (omega_max = {:.6g} rad/s over the revolution); {} or an unconditionally stable "
      "integrator",
      r.integrator, bound, steps, 2 * std::numbers::pi / period, cycle.dt_, stable_dt, r.omega_max, advice));
}

void require_closed_cycle(const std::string& what, double omega, long steps, double residual) {
  if (residual <= kMaxClosingResidual) return;
  const std::string distance = std::isfinite(residual) ? fmt::format("{:.3g} (relative)", residual) : "a distance that is not finite";
  throw NumericalError(fmt::format(
      "{}: the cycle at omega = {:.6g} rad/s does not close: its closing revolution ends {} away from its "
      "start, above the limit {:.0e}; {} steps per revolution are too few for the scheme to follow the motion: "
      "use more (--steps-per-rev)",
      what, omega, distance, kMaxClosingResidual, steps));
}

double rpm_of(double omega) {
  constexpr double kPerRpm = std::numbers::pi / 30;
  const double direct = omega * 30 / std::numbers::pi;
  if (!std::isfinite(direct)) return direct;
  for (int digits = 1; digits <= 17; ++digits) {
    const double x = std::stod(fmt::format("{:.{}g}", direct, digits));
    if (x * kPerRpm == omega) return x;
  }
  return direct;
}

}  // namespace flexlink
