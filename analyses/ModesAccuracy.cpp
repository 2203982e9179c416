// The estimated errors of `modes`' frequencies: the same frozen cycle with every flexible link at
// twice and four times its mass points (elements), Richardson with the observed order.
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "analyses/Accuracy.hpp"
#include "analyses/SteadyRun.hpp"
#include "core/Error.hpp"

namespace flexlink {

std::vector<std::string> refined_overrides(const Scene& scene, int factor) {
  std::vector<std::string> out;
  const std::optional<SceneNode> links = scene.mechanism.find("links");
  if (!links || !links->is_map()) return out;
  const bool fe = scene.model.element == "hermite_fe";
  const char* key = fe ? "elements" : "mass_points";
  const long cap = fe ? kMaxFiniteElements : (scene.model.form == "moment" ? kMaxMassPointsMomentForm : kMaxMassPointsLoadForm);
  for (const std::string& name : links->keys()) {
    const SceneNode l = links->at(name);
    if (!l.is_map() || !l.has(key)) continue;
    const long n = l.at(key).integer(1, cap);
    // Both grids scale with L / N (lumped_fd: points at (2p + 1) L / 2N; hermite_fe: L / k).
    const long refined = n * factor;
    if (refined > cap)
      l.at(key).fail(fmt::format("{} x {} = {} {} passes the cap {} for the frequencies' error estimate", n, factor, refined, key, cap));
    out.push_back(fmt::format("mechanism.links.{}.{}={}", name, key, refined));
  }
  return out;
}

std::string estimate_frequencies(const Scene& scene, const CycleOptions& o, double omega, std::vector<ModeSet>& sets) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (ModeSet& set : sets) {
    set.omega_min_estimated_error.assign(set.omega_min.size(), kNaN);
    set.omega_max_estimated_error.assign(set.omega_max.size(), kNaN);
  }
  if (!o.refined) return "no refined scene (the scene was not read from a file)";
  std::vector<std::vector<ModeSet>> levels;  // at 2N, 4N
  for (int factor : {2, 4}) {
    try {
      const Scene refined = o.refined(factor);
      Model model = build_model(refined);
      std::vector<ModeSet> at;
      frozen_cycle(model, omega, o, at);
      if (at.size() != sets.size()) return "the refined model has other blocks";
      levels.push_back(std::move(at));
    } catch (const InputError& e) {
      return fmt::format("the refined model is refused: {}", e.what());
    } catch (const NumericalError& e) {
      return fmt::format("the refined model's frequencies are not resolved: {}", e.what());
    }
  }
  const int order = scene.model.element == "hermite_fe" && scene.model.mass == "consistent" ? 4 : 2;
  auto error = [&](double w, double w2, double w4) {
    if (!std::isfinite(w) || !std::isfinite(w2) || !std::isfinite(w4) || w == 0) return kNaN;
    const Estimate e = estimate_of(w, w2, w4, order);
    return (std::abs(w4 - w) + e.error) / std::abs(w);
  };
  for (std::size_t k = 0; k < sets.size(); ++k)
    for (std::size_t i = 0; i < sets[k].omega_min.size(); ++i) {
      const ModeSet &a = levels[0][k], &b = levels[1][k];
      if (i >= a.omega_min.size() || i >= b.omega_min.size()) continue;
      sets[k].omega_min_estimated_error[i] = error(sets[k].omega_min[i], a.omega_min[i], b.omega_min[i]);
      sets[k].omega_max_estimated_error[i] = error(sets[k].omega_max[i], a.omega_max[i], b.omega_max[i]);
    }
  return "";
}

}  // namespace flexlink
