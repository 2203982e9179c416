#pragma once
// The rules every result consumer shares about which fields a link reports: the CSV recorder
// (RecordRows), the per-link peaks of run, steady and sweep, and the reports. One place, so that
// `steady` and `sweep` cannot disagree about whether a link has a stress peak.
#include "core/Scene.hpp"
#include "elements/LinkElement.hpp"

namespace flexlink {

// A link has a stress peak when the scene's output asks for stress (output.fields; every field by
// default) and its section gives stress (an outer-fibre distance): the same whether the peak is
// taken over time (run) or over the crank angle (steady, each speed of a sweep).
inline bool reports_stress(const OutputSpec& spec, const LinkElement& e) {
  return spec.stress && e.dofs() > 0 && (e.output_fields() & kStress) != 0;
}

// Moment extremes: asked for directly or needed for stress.
inline bool reports_moment(const OutputSpec& spec, const LinkElement& e) {
  return (spec.moment || spec.stress) && e.dofs() > 0 && (e.output_fields() & kMoment) != 0;
}

}  // namespace flexlink
