#include "integrators/IntegratorRegistry.hpp"

#include "integrators/Newmark.hpp"

namespace flexlink {

const IntegratorRegistry& integrators() {
  static const IntegratorRegistry registry = [] {
    IntegratorRegistry r;
    r.add("newmark", "Newmark beta-gamma (presets average_acceleration, linear_acceleration, fox_goodwin)",
          [](const SceneNode& n) { return std::make_unique<Newmark>(n); });
    return r;
  }();
  return registry;
}

}  // namespace flexlink
