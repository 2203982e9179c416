#include "mechanisms/Mechanism.hpp"

#include "elements/LumpedFdLink.hpp"
#include "elements/RigidLink.hpp"

namespace flexlink {

std::unique_ptr<LinkElement> make_link_element(const LinkSpec& spec, const std::string& form) {
  if (spec.rigid) return std::make_unique<RigidLink>(spec);
  if (form == "moment") return std::make_unique<LumpedFdMomentLink>(spec);
  return std::make_unique<LumpedFdLink>(spec);
}

}  // namespace flexlink
