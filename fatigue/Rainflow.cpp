#include "fatigue/Rainflow.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace flexlink {

double RainflowCycle::range() const { return std::abs(to - from); }
double RainflowCycle::mean() const { return 0.5 * (from + to); }
double RainflowCycle::amplitude() const { return 0.5 * std::abs(to - from); }

std::vector<double> turning_points(std::span<const double> x) {
  std::vector<double> tp;
  if (x.empty()) return tp;
  tp.push_back(x[0]);
  int direction = 0;  // sign of the last change: +1 rising, -1 falling, 0 none yet
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double d = x[i] - tp.back();
    if (d == 0) continue;
    const int s = d > 0 ? 1 : -1;
    if (s == direction) tp.back() = x[i];  // the run goes on: its end moves
    else tp.push_back(x[i]);               // a reversal at tp.back() (or the first change)
    direction = s;
  }
  return tp;
}

namespace {

// The counting loop of 5.4.4 (periodic = false) and 5.4.5 (periodic = true) over reversals.
std::vector<RainflowCycle> count(const std::vector<double>& reversals, bool periodic) {
  std::vector<RainflowCycle> cycles;
  std::vector<double> s;  // the reversals read and not discarded; s[0] is the starting point S
  s.reserve(reversals.size());
  for (const double p : reversals) {
    s.push_back(p);
    while (s.size() >= 3) {
      const std::size_t n = s.size();
      const double X = std::abs(s[n - 1] - s[n - 2]);
      const double Y = std::abs(s[n - 2] - s[n - 3]);
      if (X < Y) break;
      if (n == 3 && !periodic) {
        // Y contains the starting point: one-half cycle; S is discarded, the start moves on.
        cycles.push_back({.from = s[0], .to = s[1], .count = 0.5});
        s.erase(s.begin());
      } else {
        cycles.push_back({.from = s[n - 3], .to = s[n - 2], .count = 1});
        s.erase(s.begin() + static_cast<std::ptrdiff_t>(n - 3), s.begin() + static_cast<std::ptrdiff_t>(n - 1));
      }
    }
  }
  if (periodic) {
    // The rearranged period starts and ends at its largest |value|, so the last range always
    // closes the one before: nothing but that point remains.
    if (s.size() > 1) throw std::logic_error("rainflow_periodic: ranges left open");
    return cycles;
  }
  for (std::size_t i = 0; i + 1 < s.size(); ++i) cycles.push_back({.from = s[i], .to = s[i + 1], .count = 0.5});
  return cycles;
}

}  // namespace

std::vector<RainflowCycle> rainflow(std::span<const double> history) { return count(turning_points(history), false); }

std::vector<RainflowCycle> rainflow_periodic(std::span<const double> period) {
  if (period.empty()) return {};
  std::size_t k = 0;  // the first sample of largest |value|
  for (std::size_t i = 1; i < period.size(); ++i)
    if (std::abs(period[i]) > std::abs(period[k])) k = i;
  std::vector<double> rotated;
  rotated.reserve(period.size() + 1);
  rotated.insert(rotated.end(), period.begin() + static_cast<std::ptrdiff_t>(k), period.end());
  rotated.insert(rotated.end(), period.begin(), period.begin() + static_cast<std::ptrdiff_t>(k));
  rotated.push_back(period[k]);  // the period closes on its starting point
  return count(turning_points(rotated), true);
}

}  // namespace flexlink
