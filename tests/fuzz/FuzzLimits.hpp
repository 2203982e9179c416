#pragma once
// What the two fuzz targets leave out: scenes that are valid but slow by their size, not by a bug.
// The fuzzers look for crashes in the checks; a timeout must then mean a hang.
#include <cmath>
#include <numbers>

#include "core/Scene.hpp"
#include "mechanisms/DriveLaw.hpp"

namespace flexlink::fuzz {

// Mass points over all links of the scene's mechanism.
inline double total_mass_points(const Scene& scene) {
  double total = 0;
  if (auto links = scene.mechanism.find("links"); links && links->is_map())
    for (const auto& name : links->keys()) {
      const SceneNode link = links->at(name);
      if (link.is_map() && link.has("mass_points")) total += link.at("mass_points").number();
    }
  return total;
}

// Crank revolutions from t = 0 to the scene's end by its drive law (InputError for a bad drive, as
// building the model gives). A linkage is evaluated by continuation through every angle the crank
// passes, about 0.7 ms per revolution in a release build and 20 times that under the sanitizers: a
// motion of ten thousand revolutions in 30 coarse steps (time.end = 380 s at alpha = 0.85 rad/s^2)
// took 23 s under the fuzzer, honest work rather than a hang.
inline double crank_revolutions(const Scene& scene) {
  const auto law = make_drive_law(scene.mechanism.at("drive"));
  return std::abs(law->at(scene.t_end).theta - law->at(0.0).theta) / (2 * std::numbers::pi);
}

}  // namespace flexlink::fuzz
