#include "mechanisms/Mechanism.hpp"

#include <limits>

#include "core/Error.hpp"
#include "core/Geometry.hpp"

namespace flexlink {

LinkInertia link_inertia(const LinkElement& e) {
  return {e.name(), e.length(), e.mass(), e.first_moment(), e.second_moment()};
}

std::vector<LinkInertia> link_inertias(const std::vector<std::unique_ptr<LinkElement>>& elements) {
  std::vector<LinkInertia> out;
  for (const auto& e : elements) out.push_back(link_inertia(*e));
  return out;
}

Mechanism::Mechanism(std::vector<LinkInertia> links, std::unique_ptr<DriveLaw> drive)
    : drive_(std::move(drive)), links_(std::move(links)) {
  if (!drive_) throw Error("a mechanism needs a drive law");
}

std::vector<std::string> Mechanism::link_names() const {
  std::vector<std::string> out;
  for (const LinkInertia& l : links_) out.push_back(l.name);
  return out;
}

double Mechanism::toggle_measure(const DriveValue&) const { return std::numeric_limits<double>::quiet_NaN(); }

void check_start(const Mechanism& m, const SceneNode& node) {
  RigidState r;
  try {
    m.evaluate(0.0, r);
  } catch (const KinematicsError& e) {
    node.fail(e.what());
  }
}

void Mechanism::begin_state(const DriveValue& d, RigidState& out, int hinges) const {
  out.t = d.t;
  out.drive_angle = d.theta, out.drive_speed = d.omega, out.drive_acceleration = d.alpha;
  out.motion.resize(link_count());
  out.coupling.resize(link_count());
  out.hinge_force.resize(hinges);
}

LoadBodies Mechanism::load_bodies() const {
  LoadBodies b;
  for (int k = 0; k < link_count(); ++k) b.bodies.push_back({links_[k].name, k, links_[k].length, true});
  return b;
}

bool Mechanism::evaluate_loads(RigidState& out) const {
  if (!loads_) {
    out.applied = AppliedLoads{};
    return false;
  }
  loads_->evaluate(out.body, out.drive_angle, out.t, out.applied);
  return true;
}

void Mechanism::couple_loads(RigidState& out) const {
  if (!loads_) return;
  for (const StationLoad& s : out.applied.stations) {
    const Eigen::Vector2d ex = unit(out.motion[s.link].theta), ey = perp(ex);
    out.coupling[s.link].station_forces.push_back({s.station, s.force.dot(ex), s.force.dot(ey), s.carried});
  }
  for (std::size_t k = 0; k < out.applied.link_torque.size(); ++k) out.coupling[k].start_moment -= out.applied.link_torque[k];
}

InertiaResultant inertia_resultant(const LinkInertia& link, const LinkMotion& m) {
  const Eigen::Vector2d ex = unit(m.theta), ey(-ex.y(), ex.x());
  const double S1 = link.first_moment, S2 = link.second_moment;
  const Eigen::Vector2d a0 = m.origin_acc - m.gravity;  // the weight m_j g as a frame acceleration -g
  // sum_j -m_j (a_j - g) with a_j = R'' + x_j (alpha e_y - omega^2 e_x)
  const Eigen::Vector2d force = -(link.mass * a0 + S1 * (m.alpha * ey - m.omega * m.omega * ex));
  // sum_j (x_j e_x) x (-m_j (a_j - g))
  const double moment = -(S1 * cross(ex, a0) + S2 * m.alpha);
  return {force, moment};
}

}  // namespace flexlink
