#include "elements/RigidLink.hpp"

namespace flexlink {

RigidLink::RigidLink(const LinkSpec& spec) : name_(spec.name), length_(spec.length), mass_(spec.mass) {}

}  // namespace flexlink
