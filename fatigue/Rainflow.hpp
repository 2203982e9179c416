#pragma once
// Rainflow cycle counting of a stress (or any load) history, after ASTM E1049-85 (reapproved 2017),
// "Standard Practices for Cycle Counting in Fatigue Analysis", section 5.4 (docs/fatigue.md):
//
//  - rainflow():          5.4.4, rainflow counting of a history with a start and an end. The three
//                         most recent reversals form the ranges X (newest) and Y (the one before);
//                         when X >= Y, Y is counted: as one cycle, its two reversals discarded, or, if
//                         Y contains the history's starting point S, as one-half cycle with S (its
//                         first reversal) discarded and the start moved to its second reversal. What
//                         remains at the end is counted range by range as half cycles.
//  - rainflow_periodic(): 5.4.5, simplified rainflow counting for repeating histories. One period
//                         is rearranged to start (and end) at its largest |value|, a peak or a valley,
//                         so that every range closes: the count has only whole cycles, and it does not
//                         depend on where in the period the samples start.
//
// The input is the sampled history; turning points (reversals) are extracted first (equal
// neighbours merged, points inside a monotone run dropped).
#include <span>
#include <vector>

namespace flexlink {

struct RainflowCycle {
  double from = 0, to = 0;  // the range's two reversals, in the order of the history
  double count = 1;         // 1 (a cycle) or 0.5 (a half cycle)
  double range() const;     // |to - from|
  double mean() const;      // (from + to) / 2
  double amplitude() const; // range / 2
};

// The reversals of a history: the first and last samples and every sample where the direction of
// change reverses; runs of equal samples count once.
std::vector<double> turning_points(std::span<const double> history);

// ASTM E1049-85 5.4.4: the cycles and half cycles of a history in the order they are counted.
std::vector<RainflowCycle> rainflow(std::span<const double> history);

// ASTM E1049-85 5.4.5: the whole cycles of one period of a periodic history (the samples of one
// period, the closing sample that repeats the first one left out). An empty or constant period has
// no cycles.
std::vector<RainflowCycle> rainflow_periodic(std::span<const double> period);

}  // namespace flexlink
