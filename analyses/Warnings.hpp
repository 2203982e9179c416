#pragma once
// Warnings: a run that succeeds but whose numbers a careful engineer should not take at face value.
// Each is one line; the CLI prints it on stderr ("flexlink: warning: ...") and run_scene lists it
// in summary.json "warnings". They never change a result or the exit code.
//
// Checked before the run (input_warnings):
//  - implausible units: a link longer than kMaxPlausibleLength (100 m; a scene in millimetres), E
//    outside [1e8, 1e13] Pa (steel 2.1e11, polymers ~1e9..1e10), a density outside
//    [100, 25000] kg/m^3 (the values are read in SI units);
//  - a scheme known to overshoot: Wilson-theta extrapolates the load over theta dt, and on a
//    start from rest its first steps can show many times the stress of the other schemes
//    (docs/integrators.md);
//  - a run forced (--force) past the stable step of a conditionally stable scheme.
// Checked after the run (result_warnings):
//  - a deflection beyond kMaxDeflectionFraction (1 %) of the link's length: the linear,
//    small-deflection beam theory of the model no longer holds there.
#include <string>
#include <vector>

#include "core/Scene.hpp"

namespace flexlink {

inline constexpr double kMaxPlausibleLength = 100.0;     // m
inline constexpr double kMaxDeflectionFraction = 0.01;   // of the link length

std::vector<std::string> input_warnings(const Scene& scene);

// `forced`: the run was started with --force and dt exceeds the stable step `stable_dt` (s).
std::string forced_step_warning(const Scene& scene, double stable_dt);

// A link's largest deflection against its length.
struct LinkDeflection {
  std::string name;
  double length = 0, max_deflection = 0, t = 0;
};
std::vector<std::string> result_warnings(const std::vector<LinkDeflection>& links);

}  // namespace flexlink
