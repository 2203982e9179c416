#include "mechanisms/Mechanism.hpp"

#include "elements/LumpedFdLink.hpp"
#include "elements/RigidLink.hpp"

#include "core/Error.hpp"

namespace flexlink {

void Mechanism::check_start(const SceneNode& node) const {
  RigidState r;
  try {
    evaluate(0.0, r);
  } catch (const KinematicsError& e) {
    node.fail(e.what());
  }
}

DriveValue Mechanism::begin_state(double t, RigidState& out, int hinges) const {
  const DriveValue d = drive_->at(t);
  out.t = t;
  out.drive_angle = d.theta, out.drive_speed = d.omega, out.drive_acceleration = d.alpha;
  out.motion.resize(link_count());
  out.coupling.resize(link_count());
  out.hinge_force.resize(hinges);
  return d;
}

std::unique_ptr<LinkElement> make_link_element(const LinkSpec& spec, const std::string& form) {
  if (spec.rigid) return std::make_unique<RigidLink>(spec);
  if (form == "moment") return std::make_unique<LumpedFdMomentLink>(spec);
  return std::make_unique<LumpedFdLink>(spec);
}

}  // namespace flexlink
