#include "analyses/CrankRange.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/Error.hpp"

namespace flexlink {

namespace {

// The change between a (assembles: ok_a) and b (the other way round), to 1e-12 rad.
double boundary(const std::function<bool(double)>& assembles, double a, double b, bool ok_a) {
  for (int i = 0; i < 60 && std::abs(b - a) > 1e-12; ++i) {
    const double mid = 0.5 * (a + b);
    (assembles(mid) == ok_a ? a : b) = mid;
  }
  return ok_a ? a : b;  // the end that assembles
}

}  // namespace

CrankRanges crank_ranges(const Mechanism& m, int samples, double t) {
  return crank_ranges(
      [&m, t](double theta) {
        RigidState out;
        try {
          m.evaluate(DriveValue{t, theta, 0.0, 0.0}, out);
          return true;
        } catch (const KinematicsError&) {
          return false;
        }
      },
      m.drive().at(t).theta, samples);
}

CrankRanges crank_ranges(const std::function<bool(double)>& assembles, double theta0, int samples) {
  constexpr double turn = 2 * std::numbers::pi;
  CrankRanges r;
  r.samples = samples;
  const double step = turn / samples;
  if (assembles(theta0)) {
    // From the start angle both ways, one sample at a time: a mechanism that continues its
    // position from the nearest solution found (the general linkage) stays on its branch.
    int up = 0;
    while (up < samples && assembles(theta0 + (up + 1) * step)) ++up;
    if (up == samples) {
      r.full_turn = true;
      r.ranges.push_back({0.0, turn});
      return r;
    }
    const double hi = boundary(assembles, theta0 + up * step, theta0 + (up + 1) * step, true);
    int down = 0;
    while (down < samples - up && assembles(theta0 - (down + 1) * step)) ++down;
    const double lo = boundary(assembles, theta0 - down * step, theta0 - (down + 1) * step, true);
    double from = std::fmod(lo, turn);
    if (from < 0) from += turn;
    r.ranges.push_back({from, from + (hi - lo)});
    r.from_start = true;
    return r;
  }
  std::vector<char> ok(samples);
  for (int i = 0; i < samples; ++i) ok[i] = assembles(turn * i / samples);
  int count = 0;
  for (char c : ok) count += c;
  if (count == samples) {
    r.full_turn = true;
    r.ranges.push_back({0.0, turn});
    return r;
  }
  if (count == 0) return r;
  // Start from a sample that does not assemble, so every range has both ends inside the walk.
  int first = 0;
  while (ok[first]) ++first;
  double from = 0;
  for (int s = 1; s <= samples; ++s) {
    const int i = (first + s) % samples, prev = (first + s - 1) % samples;
    if (ok[i] == ok[prev]) continue;
    const double a = turn * (first + s - 1) / samples, b = turn * (first + s) / samples;
    if (ok[i]) {
      from = boundary(assembles, b, a, true);
    } else {
      double to = boundary(assembles, a, b, true);
      double f = std::fmod(from, turn);
      if (f < 0) f += turn;
      to = f + (to - from);
      r.ranges.push_back({f, to});
    }
  }
  std::sort(r.ranges.begin(), r.ranges.end(), [](const CrankRange& x, const CrankRange& y) { return x.from < y.from; });
  return r;
}

std::string describe(const CrankRanges& r) {
  if (r.full_turn) return fmt::format("full turn (assembles at all {} sampled crank angles)", r.samples);
  if (r.ranges.empty())
    return fmt::format("none: the linkage closes at none of {} crank angles over one turn", r.samples);
  constexpr double to_deg = 180 / std::numbers::pi;
  std::string out;
  for (const CrankRange& c : r.ranges) {
    out += fmt::format("{}{:.4f} .. {:.4f} deg", out.empty() ? "" : ", ", c.from * to_deg, c.to * to_deg);
    if (c.to > 2 * std::numbers::pi) out += " (through 0 deg)";
  }
  return out + "; the crank cannot turn fully";
}

}  // namespace flexlink
