#pragma once
// Where a linkage can assemble: the crank angles at which Mechanism::evaluate succeeds, as ranges.
// `flexlink info` prints them, so a scene whose linkage cannot start (or cannot turn through its
// motion) is described rather than refused.
//
// Method (zero speed and acceleration: assembly is a matter of position only): when the linkage
// assembles at its start angle, walk from there both ways in steps of one turn / `samples` until it
// does not, and bisect each end down to 1e-12 rad: the range the crank can reach from its start
// (the general linkage continues its position from the nearest solution found, so it stays on its
// branch). Otherwise evaluate at `samples` evenly spaced angles over one turn and bisect every
// change between a sample that assembles and one that does not: every range. A toggle position
// counts as not assembling (evaluate throws there), so the ends of a range are the limit positions.
#include <functional>
#include <string>
#include <vector>

#include "mechanisms/Mechanism.hpp"

namespace flexlink {

struct CrankRange {
  double from = 0, to = 0;  // rad, from in [0, 2 pi), from < to; to > 2 pi: the range passes 0 deg
};

struct CrankRanges {
  std::vector<CrankRange> ranges;  // ascending, disjoint
  bool full_turn = false;          // assembles at every sample: the crank turns fully
  bool from_start = false;         // the one range reachable from the start angle
  int samples = 0;
};

// evaluate(DriveValue{t, theta, 0, 0}) tried over one turn of theta. Any mechanism type.
CrankRanges crank_ranges(const Mechanism& m, int samples = 3600, double t = 0.0);
// The same with `assembles(theta)` saying whether the linkage closes at crank angle theta (rad),
// starting from theta0 (a linkage that cannot be built: LinkageKinematics::assembles_at).
CrankRanges crank_ranges(const std::function<bool(double)>& assembles, double theta0, int samples = 3600);

// One line: "full turn", "none (the linkage closes at no crank angle)", or
// "110.1 .. 249.9 deg, 300 .. 420 deg (through 0 deg)".
std::string describe(const CrankRanges& r);

}  // namespace flexlink
