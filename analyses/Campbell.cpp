// The Campbell crossings and the unstable speed ranges of a sweep.
#include "analyses/SteadyRun.hpp"

#include <algorithm>
#include <cmath>

namespace flexlink {

std::vector<CampbellCrossing> campbell_crossings(const std::vector<CycleSummary>& results, int harmonics) {
  std::vector<CampbellCrossing> out;
  if (results.empty()) return out;
  const std::vector<ModeSet>& sets = results.front().modes;
  for (std::size_t l = 0; l < sets.size(); ++l) {
    std::size_t modes = 0;
    for (const CycleSummary& r : results) modes = std::max(modes, l < r.modes.size() ? r.modes[l].omega_min.size() : 0);
    for (std::size_t m = 0; m < modes; ++m)
      for (int k = 1; k <= harmonics; ++k) {
        auto at = [&](std::size_t i, double& lo, double& hi) {
          if (l >= results[i].modes.size()) return lo = hi = NAN;
          const ModeSet& c = results[i].modes[l];
          lo = m < c.omega_min.size() ? c.omega_min[m] : NAN;
          hi = m < c.omega_max.size() ? c.omega_max[m] : NAN;
          return k * results[i].omega - (lo + hi) / 2;  // NaN when the mode is missing
        };
        for (std::size_t i = 0; i < results.size(); ++i) {
          double lo0, hi0, lo1 = NAN, hi1 = NAN;
          const double g0 = at(i, lo0, hi0);
          const double g1 = i + 1 < results.size() ? at(i + 1, lo1, hi1) : NAN;
          CampbellCrossing c{.link = sets[l].name, .mode = static_cast<int>(m) + 1, .k = k, .omega = 0, .frequency = 0,
                             .band_min = 0, .band_max = 0};
          if (g0 == 0) {
            c.omega = results[i].omega, c.band_min = lo0, c.band_max = hi0;
          } else if (std::isfinite(g0) && std::isfinite(g1) && g1 != 0 && (g0 < 0) != (g1 < 0)) {
            const double f = g0 / (g0 - g1);
            c.omega = results[i].omega + f * (results[i + 1].omega - results[i].omega);
            c.band_min = lo0 + f * (lo1 - lo0), c.band_max = hi0 + f * (hi1 - hi0);
          } else {
            continue;
          }
          c.frequency = k * c.omega;
          out.push_back(std::move(c));
        }
      }
  }
  return out;
}

std::vector<std::pair<double, double>> unstable_zones(const std::vector<CycleSummary>& results) {
  std::vector<std::pair<double, double>> zones;
  bool open = false;
  for (const CycleSummary& r : results) {
    const bool bad = r.verdict == to_string(Verdict::unstable) || r.verdict == to_string(Verdict::resonant);
    if (bad && open) zones.back().second = r.omega;
    if (bad && !open) zones.emplace_back(r.omega, r.omega);
    open = bad;
  }
  return zones;
}

}  // namespace flexlink
