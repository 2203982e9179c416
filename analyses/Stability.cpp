#include "analyses/Stability.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/DiagonalBlocks.hpp"
#include "core/Error.hpp"
#include "analyses/Simulation.hpp"
#include "integrators/IntegratorRegistry.hpp"

namespace flexlink {

StabilityReport stability_report(const Scene& scene) {
  Model model = build_model(scene);
  return stability_report(scene, model);
}

StabilityReport stability_report(const Scene& scene, Model& model, const SampleCallback& on_sample,
                                 double t_limit) {
  StabilityReport r;
  r.dt = scene.dt();
  r.integrator = model.integrator->name();
  r.integrator_omega_dt = model.integrator->stability_limit();
  const long samples = std::min<long>(scene.steps, 2000);
  const double t_last = t_limit >= 0 && t_limit < scene.t_end ? t_limit : scene.t_end;
  HighestFrequency estimate;  // warm-started from one instant to the next
  std::uint64_t revision = 0;
  double w = 0;
  for (long k = 0; k <= samples; ++k) {
    const double t = t_last * static_cast<double>(k) / static_cast<double>(samples);
    if (on_sample) on_sample(k, t);
    model.system->set_time(t);
    if (k > 0 && model.system->matrix_revision() != revision) r.time_varying = true;
    if (k == 0 || model.system->matrix_revision() != revision) w = estimate(*model.system);
    revision = model.system->matrix_revision();
    if (k == 0) r.omega_max_start = w;
    if (w > r.omega_max) r.omega_max = w, r.omega_max_time = t;
  }
  r.samples = samples + 1;
  for (const std::string& key : integrators().keys()) {
    const double bound = integrators().make(integrators().defaults(key))->stability_limit();
    if (std::isfinite(bound))
      r.explicit_bounds.push_back({key, bound, bound / r.omega_max});
    else
      r.unconditional.push_back(key);
  }
  // Newmark is conditionally stable below beta = gamma/2: its presets with beta < 1/4, and the
  // scene's own scheme when its parameters make it so (run refuses those too).
  for (const char* preset : {"linear_acceleration", "fox_goodwin"}) {
    const double bound = integrators().make(*newmark_preset(preset))->stability_limit();
    if (std::isfinite(bound))
      r.explicit_bounds.push_back({std::string("newmark preset=") + preset, bound, bound / r.omega_max});
  }
  if (r.time_varying)
    r.unconditional_note = fmt::format(
        "unconditional stability holds for constant coefficients; this system's matrices change over the motion "
        "(K(t)), where a scheme without numerical dissipation (newmark average acceleration, exponential_midpoint, "
        "modal_exponential) can grow in the modes it does not resolve (omega dt > 1; omega_max dt = {:.3g} here): "
        "the dissipative implicit schemes (generalized_alpha, hht, wilson_theta) damp them",
        r.omega_max * r.dt);
  bool listed = false;  // the scene's scheme with the parameters of a line above (rk4, a preset)
  for (const ExplicitBound& b : r.explicit_bounds) listed |= b.integrator == r.integrator || b.omega_dt == r.integrator_omega_dt;
  if (std::isfinite(r.integrator_omega_dt) && !listed)
    r.explicit_bounds.push_back({r.integrator + " (this scene)", r.integrator_omega_dt, r.integrator_omega_dt / r.omega_max});
  return r;
}

const StabilityReport& stability_of(const Scene& scene, Model& model, const SampleCallback& on_sample) {
  if (!model.stability) model.stability = stability_report(scene, model, on_sample);
  return *model.stability;
}

void require_stable_step(const Scene& scene) {
  if (!scene.integrator) return;
  Model model = build_model(scene);
  require_stable_step(scene, model);
}

void require_stable_step(const Scene& scene, Model& model, const SampleCallback& on_sample) {
  if (!scene.integrator) return;  // the default (analyses/Accuracy's default_integrator) is implicit
  if (std::isinf(model.integrator->stability_limit())) return;
  const StabilityReport& r = stability_of(scene, model, on_sample);
  if (!std::isfinite(r.omega_max))
    throw InputError(scene.file, fmt::format(
        "{} is only conditionally stable, and the highest natural frequency of this scene is not finite "
        "(stiffness or mass out of the range of doubles: check E, I and the masses and their units); use an "
        "unconditionally stable integrator",
        r.integrator));
  const double stable_dt = r.integrator_omega_dt / r.omega_max;
  if (r.dt > stable_dt) {
    // The step count that would be stable, as a double first: for an extreme stiffness (E = 1e300)
    // it is beyond any long, and converting such a double to long is undefined.
    const double needed = std::ceil(scene.t_end / stable_dt);
    constexpr double kMaxSteps = 2e9;  // time.steps' upper limit (core/Scene.cpp)
    const std::string advice = needed <= kMaxSteps
                                   ? fmt::format("use time.steps >= {}", static_cast<long>(needed))
                                   : fmt::format("it would need {:.3g} steps, more than time.steps allows (2000000000): use",
                                                 needed);
    throw InputError(scene.file, fmt::format(
        "{} is stable only for omega dt <= {:.4g}: dt = {:.6g} s exceeds its stable step {:.6g} s "
        "(omega_max = {:.6g} rad/s at t = {:.6g} s); {}{} an unconditionally stable integrator, or --force",
        r.integrator, r.integrator_omega_dt, r.dt, stable_dt, r.omega_max, r.omega_max_time, advice,
        needed <= kMaxSteps ? "," : ""));
  }
}

}  // namespace flexlink
