#include "mechanisms/MechanismRegistry.hpp"

#include "mechanisms/FourBar.hpp"

namespace flexlink {

const MechanismRegistry& mechanisms() {
  static const MechanismRegistry registry = [] {
    MechanismRegistry r;
    r.add("four_bar", "planar four-bar: crank, coupler, rocker on a ground link",
          [](const SceneNode& n, const std::string& form) { return std::make_unique<FourBar>(n, form); });
    return r;
  }();
  return registry;
}

}  // namespace flexlink
