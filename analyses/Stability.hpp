#pragma once
// Stability of a time step for a scene: the system's highest natural frequency omega_max (largest
// sqrt(lambda) of K(t) x = lambda M x, per diagonal block) at t = 0 and its maximum over the
// motion, and for every scheme with a finite stability bound (Integrator::stability_limit(),
// omega dt) the largest stable dt = bound / omega_max. `flexlink info` prints it; `flexlink run`
// refuses a conditionally stable scheme whose dt exceeds it (unless --force).
#include <functional>
#include <string>
#include <vector>

#include "analyses/HighestFrequency.hpp"
#include "core/Scene.hpp"
#include "core/SecondOrderSystem.hpp"

namespace flexlink {

// omega_max (rad/s) of the system at its current time: highest_frequency() and the class behind
// it, analyses/HighestFrequency.hpp (banded bracket for narrow-band blocks, dense otherwise).

struct ExplicitBound {
  std::string integrator;    // registry key, built with its defaults
  double omega_dt = 0;       // the scheme's bound on omega_max dt
  double stable_dt = 0;      // omega_dt / omega_max (over the motion)
};

struct StabilityReport {
  double omega_max_start = 0;     // at t = 0 (rad/s)
  double omega_max = 0;           // maximum over the sampled motion (rad/s)
  double omega_max_time = 0;      // where it occurs (s)
  long samples = 0;               // instants sampled: the scene's steps, at most 2001
  double dt = 0;                  // the scene's step
  std::string integrator;         // the scene's integrator, name()
  double integrator_omega_dt = 0; // its bound (infinity: unconditionally stable / adaptive)
  std::vector<ExplicitBound> explicit_bounds;  // every registered scheme with a finite bound
  std::vector<std::string> unconditional;      // the registered schemes (defaults) with none
  // The system's matrices change over the sampled motion (K(t)): "unconditionally stable" is a
  // statement about constant coefficients, and `unconditional_note` says what holds here.
  bool time_varying = false;
  std::string unconditional_note;
};

struct Model;

// Called before each sampled instant k (0-based) with its time: a caller may throw from it to
// abandon the analysis (the CLI's Ctrl-C).
using SampleCallback = std::function<void(long k, double t)>;

// Walks the rigid motion of the scene's model (built once by build_model(scene), moved through the
// motion and left at its last sample; a run starts it again at t = 0). Samples up to `t_limit`
// only when it is given (below t_end: `flexlink info` on a motion that fails at t_limit); an
// instant whose matrices did not change (SecondOrderSystem::matrix_revision) is not solved again.
StabilityReport stability_report(const Scene& scene, Model& model, const SampleCallback& on_sample = {},
                                 double t_limit = -1);
// The same on a model built here.
StabilityReport stability_report(const Scene& scene);
// stability_report(scene, model, on_sample), computed on the first call and kept in model.stability.
const StabilityReport& stability_of(const Scene& scene, Model& model, const SampleCallback& on_sample = {});

// Throws InputError naming both dt and the stable dt when the scene's integrator is conditionally
// stable and dt * omega_max exceeds its bound.
void require_stable_step(const Scene& scene, Model& model, const SampleCallback& on_sample = {});
void require_stable_step(const Scene& scene);

}  // namespace flexlink
