#pragma once
// Accuracy on demand for the constant-speed analyses (steady, sweep; docs/analyses.md, "Accuracy"):
//
//  - the scheme of the steady cycle and its monodromy, chosen from the physics of the scene and not
//    from its transient scheme: a damped scene gets generalized-alpha with rho_inf = 0.8 (an
//    unresolved mode's multiplier is at most 0.8^N per revolution of N steps, as a heavily damped
//    mode's physical one is near 0, where the trapezoidal rule maps it near -1 per step, so near 1
//    per revolution), an undamped one Newmark's average acceleration (no numerical dissipation, so
//    that "undamped-neutral" is decided by the physics);
//  - the steps per revolution chosen for a relative accuracy target (`accuracy:` in the scene,
//    default 1e-3) when no count is given, verified by a refinement;
//  - an estimated (relative) error for rho and every peak from that refinement: the same analysis at
//    a coarser step, Richardson with the scheme's order.
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "analyses/Simulation.hpp"
#include "analyses/SteadyRun.hpp"
#include "analyses/SteadyState.hpp"
#include "core/Scene.hpp"
#include "integrators/Integrator.hpp"

namespace flexlink {

// `accuracy:` in the scene: a number (the target), or a map {target, steps_per_revolution}.
struct AccuracySpec {
  double target = 1e-3;          // relative error of rho and of every peak
  long steps_per_revolution = 0; // 0: automatic (absent or `auto`)
};
// InputError at file:line:col for a bad value.
AccuracySpec accuracy_spec(const Scene& scene);

// The scheme of the steady state and its monodromy.
struct FloquetScheme {
  bool damped = false;        // the scene has Rayleigh damping
  int order = 2;              // of the global error, for Richardson
  bool consistent = false;    // ends every step on the equation of motion (Newmark)
  std::string name;           // Integrator::name()
};
FloquetScheme floquet_scheme(const Scene& scene);
// A fresh instance of it, built through the integrator registry.
std::unique_ptr<Integrator> make_floquet_integrator(const Scene& scene);

// The transient scheme of a scene that names none: generalized-alpha (rho_inf = 0.8) for
// finite-element links (their axial modes are stiff and K(t) varies: the trapezoidal rule does not
// damp the unresolved ones, and a long run grows in them), Newmark's average acceleration for the
// lumped_fd links (no axial DOFs; the default of earlier versions).
std::unique_ptr<Integrator> default_integrator(const Scene& scene);

// Per link, the largest |deflection| and |stress| over the stations and the closing revolution
// (0 for a rigid link), with their stations and crank angles. Between two steps each station's
// value is the cubic Hermite interpolant of its values and rates (the outputs are linear in the
// DOFs, so the rate is the output of v), whose extremum is found in closed form: the peak then
// carries the scheme's error only, not the sampling error of the steps (which would be as large,
// O(dt^2), and erratic in the step, spoiling the refinement's estimate).
class PeakTracker {
 public:
  PeakTracker(const ElasticModel& model, std::vector<LinkCycle> links, double theta0, double omega);
  void observe(const State& x);
  const std::vector<LinkCycle>& links() const { return links_; }

 private:
  struct Field {
    Eigen::VectorXd value, rate;
  };
  void take(LinkCycle& l, bool stress, const Field& before, const Field& now, double t0, double t1);
  const ElasticModel& model_;
  std::vector<LinkCycle> links_;
  double theta0_, omega_;
  bool first_ = true;
  double t_ = 0;
  std::vector<Field> deflection_, stress_;  // per link, at the last step
  Eigen::VectorXd local_;
  StationOutput station_;
};

// One steady cycle's values: the shooting's result and the peaks.
struct CycleValues {
  long steps = 0;
  SteadyState state;
  std::vector<LinkCycle> links;
};

// The largest |p(s)| over s in [0, 1] of the cubic Hermite interpolant with p(0) = f0, p(1) = f1,
// p'(0) = d0, p'(1) = d1 (rates times the step), and where (s).
std::pair<double, double> hermite_peak(double f0, double f1, double d0, double d1);

// One value at steps N/r^2, N/r, N (c4, c2, f; c4 NaN: two levels only; r = `ratio`, 2 by
// default): the estimated error of f, |f - c2| / (r^p - 1), with p the observed order
// log_r(|c2 - c4| / |f - c2|) clamped to [1, order] (a first-order stretch, as when rho is set by
// modes the step barely resolves, is then not taken for the scheme's second order; a non-monotone
// sequence counts as first order), or the scheme's order with two levels; and the error predicted
// at the next refinement by r, estimate / r^p. Absolute: the caller divides by |f|.
struct Estimate {
  double error = std::numeric_limits<double>::quiet_NaN(), next = std::numeric_limits<double>::quiet_NaN();
};
Estimate estimate_of(double c4, double c2, double f, int order, double ratio = 2);

// Relative estimated errors of the finer of two cycles (NaN: not estimated).
struct CycleErrors {
  double rho = std::numeric_limits<double>::quiet_NaN();
  // rho's estimated error relative to 1, the stability boundary it is read against (= rho's
  // absolute error): what the accuracy target bounds for rho, so that a strongly damped rho = 0.004
  // does not ask for the steps a relative 1e-3 of it would (it decides nothing at that precision).
  double rho_absolute = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> deflection, stress;  // per link
  // The largest finite one that the target bounds: rho_absolute and the peaks' (0 when none is finite).
  double worst() const;
  // The same predicted for half the step (each estimate divided by 2^p).
  double predicted_next = std::numeric_limits<double>::quiet_NaN();
};
// Richardson on cycles at N/4 (optional), N/2 and N steps: per value |f - c2| / (2^p - 1) with the
// observed order p = log2(|c2 - c4| / |f - c2|) clamped to [1, order] (order itself without the
// quarter; a non-monotone sequence: 1), relative to |f| (rho also absolute). NaN throughout when the
// steps do not halve exactly or a cycle is resonant.
CycleErrors richardson(const CycleValues* quarter, const CycleValues& half, const CycleValues& fine, int order);

// What the analysis chose and found.
struct StepChoice {
  CycleValues cycle;              // the reported cycle (at `steps`)
  long steps = 0;                 // of the reported cycle
  long coarse_steps = 0;          // of the refinement's partner
  bool automatic = false;
  double target = 1e-3;
  double omega_matters = 0;       // lowest first frozen frequency over the blocks at t0 (rad/s)
  double omega_highest = 0;       // highest first frozen frequency over the blocks at t0 (rad/s)
  CycleErrors errors;
  std::vector<std::string> warnings;
};

// The first guess of the steps per revolution for `target`: 2 pi omega_matters / (omega sqrt(12
// target)), the step at which the trapezoidal phase error (omega dt)^2 / 12 of that frequency is the
// target; at least 32, a multiple of 4. The refinement then corrects it.
long initial_steps(double omega_matters, double omega, double target);
// The first frozen frequencies of the system's blocks at its current time (rad/s): the lowest (the
// first to meet a crank harmonic: the frequency that matters for the first guess) and the highest
// (the steps-per-period warning of a given count).
struct FirstFrequencies {
  double lowest = 0, highest = 0;
};
FirstFrequencies first_frequencies(const ElasticModel& model);

// Runs the steady cycle for the accuracy target. run(steps, reported) computes one cycle; the one
// reported is computed last, with reported = true (the caller records its steps then), and
// every other one with false. With an explicit count N: run(N / 4) and run(N / 2) for the estimate,
// then run(N), with a warning when the estimate misses the target. Automatic: N from
// initial_steps(); the estimate at N / 2 (from N / 8, N / 4, N / 2) predicts the error at N, and N
// grows until that meets the target (at most 6 times); then run(N), whose estimate is from N / 4,
// N / 2 and N, with a warning when that misses the target after all.
StepChoice choose_and_run(const std::function<CycleValues(long, bool)>& run, long explicit_steps, double target,
                          const FirstFrequencies& first, double omega, int order);

// The steady cycle of the model's system at `omega` for the scene's accuracy target:
// choose_and_run() over shoot() with `propagator`, the peaks of `links` (link_list) from every step
// of each closing revolution. record(k, steps, x), when given, is called at every step of the
// reported cycle's closing revolution (k = 0..steps).
using RecordVisitor = std::function<void(long, long, const State&)>;
StepChoice accurate_cycle(const Scene& scene, Model& model, const Propagator& propagator, double omega, double theta0,
                          const std::vector<LinkCycle>& links, long explicit_steps, const RecordVisitor& record = {});
// The choice's estimated errors, accuracy fields and warnings into the summary (its links' order).
void apply_choice(const StepChoice& choice, const Scene& scene, CycleSummary& s);

// The monodromy's resolution, for the summary: the step, and the frequency up to which a mode has at
// least 20 steps per period (2 pi / (20 dt)).
inline double resolved_frequency(double dt) { return 2 * 3.14159265358979323846 / (20 * dt); }

}  // namespace flexlink
