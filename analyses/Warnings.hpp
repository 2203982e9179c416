#pragma once
// Warnings: a run that succeeds but whose numbers a careful engineer should not take at face value.
// Each is one line; the CLI prints it on stderr ("flexlink: warning: ...") and run_scene lists it
// in summary.json "warnings". They never change a result or the exit code.
//
// Checked before the run (input_warnings):
//  - implausible units: every link longer than kMaxPlausibleLength (100 m; a scene in
//    millimetres), each named, and a section deeper than kMaxDepthFraction of its link's length
//    (beam theory fails there; a diameter in millimetres on lengths in metres), E
//    outside [1e8, 1e13] Pa (steel 2.1e11, polymers ~1e9..1e10), a density outside
//    [100, 25000] kg/m^3 (the values are read in SI units);
//  - a scheme known to overshoot: Wilson-theta extrapolates the load over theta dt, and on a
//    start from rest its first steps can show many times the stress of the other schemes
//    (docs/integrators.md);
//  - a run forced (--force) past the stable step of a conditionally stable scheme.
// Checked on the built model before the run (resolution_warnings):
//  - a step that resolves a link's lowest natural frequency with fewer than kMinStepsPerPeriod
//    (10) steps per period: the link's own vibration, which sets its deflection and stress, is
//    then not resolved (and the extremes, taken at the computed instants, miss its peaks). The
//    frequency is the first of the link's diagonal block frozen at up to 9 computed instants over
//    the run (analyses/FrozenModes, the `info` frequencies), its largest value.
// Checked after the run (result_warnings):
//  - a deflection beyond kMaxDeflectionFraction (1 %) of the link's length: the linear,
//    small-deflection beam theory of the model no longer holds there;
//  - a stress above kMaxPlausibleStress (5 GPa): beyond any structural material's strength.
#include <functional>
#include <string>
#include <vector>

#include "core/Scene.hpp"

namespace flexlink {

inline constexpr double kMaxPlausibleLength = 100.0;     // m
inline constexpr double kMaxDeflectionFraction = 0.01;   // of the link length
inline constexpr double kMinStepsPerPeriod = 10.0;       // of a link's lowest natural frequency
// A section deeper than this fraction of its link's length: shear deformation and rotary inertia,
// which slender-beam (Euler-Bernoulli) theory leaves out, are no longer small (Timoshenko's
// correction to the first frequency is about 10 % at depth / length = 0.1 and grows as its square).
inline constexpr double kMaxDepthFraction = 0.1;
// A stress above any structural material's strength (the strongest steels: about 2 GPa): a slip in
// units (E in MPa, a section in millimetres) rather than a result.
inline constexpr double kMaxPlausibleStress = 5e9;       // Pa

std::vector<std::string> input_warnings(const Scene& scene);

struct Model;
// The model is moved through the motion (set_time) and left at its last sample; a run starts it
// again at t = 0.
// `interrupt` (may be empty) is called between the instants and inside the eigen solves and may
// throw to abandon the check (the CLI's Ctrl-C).
std::vector<std::string> resolution_warnings(const Scene& scene, Model& model,
                                             const std::function<void()>& interrupt = {});
// What resolution_warnings() found: its warning (empty: none), the links' part of it and the steps
// it asks for. model_warnings() keeps it in the model, so that run's accuracy warning
// (analyses/RunAccuracy) can take it in rather than repeat it.
struct StepResolution {
  std::string text, parts;
  double needed_steps = 0;
};
StepResolution step_resolution(const Scene& scene, Model& model, const std::function<void()>& interrupt = {});

// A `type: linkage` whose assembly at the drawing's crank angle moved a drawn point more than 5 %
// of its longest member away (mechanisms/Linkage moved_points): the link lengths do not fit the
// drawing, and the linkage may run on another assembly branch than drawn. One line naming the
// points (file:line:col of the farthest) and the distances; nothing for other mechanisms.
std::vector<std::string> drawing_warnings(const Scene& scene, const Model& model);

// The forced-step warning when the scene's scheme is conditionally stable and dt exceeds the stable
// step of stability_of() (which only a forced run reaches); empty otherwise.
std::vector<std::string> forced_warnings(const Scene& scene, Model& model);

// Everything checked on the built model before the run: forced_warnings() then
// resolution_warnings(). Computed once and kept in model.warnings; run_scene lists them in
// summary.json. The CLI prints the forced step before the run (it explains an explosion) and the
// others after a successful run, so that a failing run still ends with its one error line.
const std::vector<std::string>& model_warnings(const Scene& scene, Model& model,
                                               const std::function<void()>& interrupt = {});

// `forced`: the run was started with --force and dt exceeds the stable step `stable_dt` (s).
std::string forced_step_warning(const Scene& scene, double stable_dt);

// A link's largest deflection against its length.
struct LinkDeflection {
  std::string name;
  double length = 0, max_deflection = 0, t = 0;
  double max_stress = 0, stress_t = 0;  // Pa; 0 when stress is not computed
};
std::vector<std::string> result_warnings(const std::vector<LinkDeflection>& links);

}  // namespace flexlink
