#include "elements/RigidLink.hpp"

namespace flexlink {

RigidLink::RigidLink(const LinkSpec& spec) : name_(spec.name), length_(spec.length), mass_(spec.mass) {
  for (const Payload& p : spec.payloads) {
    payload_mass_ += p.mass;
    payload_first_ += p.mass * p.at;
    payload_second_ += p.mass * p.at * p.at + p.inertia;
  }
}

}  // namespace flexlink
