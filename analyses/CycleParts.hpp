#pragma once
// What the constant-speed analyses share (analyses/SteadyCycle.cpp, FrozenCycle.cpp, Sweep.cpp):
// the scheme with the cancel check, the link list and its peaks by the one rule of output/Extremes,
// the Floquet verdict per link and the report's head lines. Not a public
// interface: analyses/SteadyRun.hpp is.
#include <string>
#include <vector>

#include "analyses/SteadyRun.hpp"
#include "analyses/SteadyState.hpp"
#include "output/Extremes.hpp"
#include "output/ResultDoc.hpp"

namespace flexlink::cycle_parts {

inline constexpr double kPi = 3.14159265358979323846;

// A CSV field: the shortest text that reads back exactly, empty for a value that is not finite.
std::string csv(double x);

Propagator propagator_for(const Scene& scene, const Model& model, const CycleOptions& o);

std::vector<LinkCycle> link_list(const Scene& scene, const ElasticModel& m);

void fill_floquet(const ElasticModel& m, const SteadyState& st, CycleSummary& s);

// Each link's peaks from the reported cycle's links (analyses/Accuracy's PeakTracker); has_stress
// stays link_list's.
void set_peaks(CycleSummary& s, const std::vector<LinkCycle>& peaks);

// A resonant speed has no periodic solution, so no peak: NaN, written null (summary.json) or an
// empty field (sweep.csv), never a number.
void no_peaks(CycleSummary& s);

// "omega_min": [...], "omega_max": [...] of a mode set.
void frequency_lists(ResultDoc& x, const ModeSet& set);

ReportLines cycle_lines(const Scene& scene, const CycleSummary& s);

}  // namespace flexlink::cycle_parts
