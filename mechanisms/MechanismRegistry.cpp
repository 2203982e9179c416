#include "mechanisms/MechanismRegistry.hpp"

#include "mechanisms/FourBar.hpp"
#include "mechanisms/QuickReturn.hpp"
#include "mechanisms/SliderCrank.hpp"

namespace flexlink {

const MechanismRegistry& mechanisms() {
  static const MechanismRegistry registry = [] {
    MechanismRegistry r;
    r.add("four_bar", "planar four-bar: crank, coupler, rocker on a ground link",
          [](const SceneNode& n, const std::string& form) {
            return std::make_unique<MechanismParts>(read_four_bar(n, form));
          });
    r.add("slider_crank", "slider-crank: crank, connecting rod, slider on a straight guide",
          [](const SceneNode& n, const std::string& form) {
            return std::make_unique<MechanismParts>(read_slider_crank(n, form));
          });
    r.add("quick_return", "crank-shaper quick-return: crank, sliding block in a slotted rocker, link, ram",
          [](const SceneNode& n, const std::string& form) {
            return std::make_unique<MechanismParts>(read_quick_return(n, form));
          });
    return r;
  }();
  return registry;
}

}  // namespace flexlink
