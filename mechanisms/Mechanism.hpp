#pragma once
// A mechanism: a rigid-kinematics provider. Given the drive state of its input link (or a time,
// through its drive law) it returns every link's chord frame and rigid accelerations, the rigid
// hinge loads acting on every link, the hinge forces and the drive torque. It owns no elements:
// it is built from each link's rigid inertia as plain values (LinkInertia), so it can be evaluated
// at any crank angle without a model or a run (modal analysis, steady state).
//
// Contract of evaluate(drive, out): fills `out` with the rigid state for the drive value (kinematics
// of every link's chord frame, rigid hinge loads acting on every link, drive torque, hinge forces),
// out.t = drive.t. Throws KinematicsError, naming the crank angle and drive.t, when the linkage
// cannot assemble or is at a toggle position. evaluate(t, out) is evaluate(drive().at(t), out).
//
// Building from YAML is a separate adapter per mechanism (read_four_bar() etc.) that also builds
// the link elements; the registry (MechanismRegistry.hpp) calls the adapters.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/SceneReader.hpp"
#include "elements/LinkElement.hpp"
#include "loads/LoadSet.hpp"
#include "mechanisms/DriveLaw.hpp"

namespace flexlink {

struct RigidState {
  double t = 0;
  double drive_angle = 0, drive_speed = 0, drive_acceleration = 0;  // the input link's
  std::vector<LinkMotion> motion;      // per link
  std::vector<LinkCoupling> coupling;  // per link
  double drive_torque = 0;             // N m, acting on the input link, counter-clockwise positive
  std::vector<Eigen::Vector2d> hinge_force;  // global frame, see hinge_names()
  // Every body of load_bodies() (links, then sliders, blocks, rigid bodies): its frame's motion.
  std::vector<BodyMotion> body;
  // The process loads, springs and dampers at this state, with the drive torque's parts (empty
  // without loads; loads/LoadSet.hpp).
  AppliedLoads applied;
};

// A link's rigid inertia along its chord, about its start hinge: what the rigid reactions need.
struct LinkInertia {
  std::string name;
  double length = 0;         // m, hinge to hinge
  double mass = 0;           // kg
  double first_moment = 0;   // kg m, sum m_j x_j
  double second_moment = 0;  // kg m^2, sum m_j x_j^2
};
// The inertia of an element's mass distribution.
LinkInertia link_inertia(const LinkElement& e);

// Which link ends meet at which joint: what finite-element links need to share their hinge
// translations (model/HingeCoupling.hpp). Ends: 0 = a link's start hinge, 1 = its far hinge.
struct LinkEnd {
  int link = 0, end = 0;
};
struct MechanismTopology {
  std::vector<std::pair<LinkEnd, LinkEnd>> revolute;  // pins between two links
  std::vector<std::string> revolute_names;            // their hinge names (hinges.csv), or empty
  std::vector<LinkEnd> ground;                        // pins to the ground
  struct Slide {
    LinkEnd at;
    double guide_angle = 0;  // global angle of the straight, frictionless guide (rad)
    double mass = 0;         // the slider's mass (kg)
    std::string name;        // the hinge's name (hinges.csv), or empty
  };
  std::vector<Slide> slides;  // ends on a slider
  int driven_link = 0;        // its start hinge is the driven shaft
};

class Mechanism {
 public:
  // links: one per link in the mechanism's link order (documented per mechanism).
  Mechanism(std::vector<LinkInertia> links, std::unique_ptr<DriveLaw> drive);
  virtual ~Mechanism() = default;

  virtual std::string type() const = 0;
  // One line: e.g. "four_bar, crank-rocker (Grashof), open branch".
  virtual std::string describe() const = 0;
  // Names of the hinge forces in RigidState::hinge_force, each "X" meaning "force on ... by ...";
  // documented per mechanism in docs/.
  virtual std::vector<std::string> hinge_names() const = 0;
  // See the contract above.
  virtual void evaluate(const DriveValue& drive, RigidState& out) const = 0;
  void evaluate(double t, RigidState& out) const { evaluate(drive_->at(t), out); }

  // Which link ends meet at which joint (for links that share hinge DOFs); empty by default: the
  // links are then independent (rigid-reaction coupling only).
  virtual MechanismTopology topology() const { return {}; }

  // A signed, dimensionless toggle measure of the position at the drive value d (only d.theta
  // matters; d.t for messages): it passes through 0 where the linkage toggles or locks up (the
  // hinge forces are unbounded), keeps its sign between such positions, and its magnitude is at
  // most about 1 away from them. analyses/MotionWatch brackets a sign change or a local minimum of
  // |g| between two computed instants with it. NaN (the default): the mechanism gives none. Throws
  // the mechanism's KinematicsError where it cannot assemble or is at a toggle, as evaluate() does.
  virtual double toggle_measure(const DriveValue& d) const;

  // Gravity (global, m/s^2; the scene's `gravity: [gx, gy]`, default none): evaluate() writes it
  // into every LinkMotion and every rigid reaction carries the weight of the masses with it.
  void set_gravity(const Eigen::Vector2d& g) { gravity_ = g; }
  const Eigen::Vector2d& gravity() const { return gravity_; }

  // Process loads, springs and dampers (the scene's mechanism.loads and mechanism.springs; none by
  // default): evaluate() adds them to the rigid reactions and the drive torque, reports them in
  // RigidState::applied and passes the forces on links to the elements (LinkCoupling::station_forces).
  void set_loads(std::shared_ptr<const LoadSet> loads) { loads_ = std::move(loads); }
  const LoadSet* loads() const { return loads_.get(); }
  // The bodies and named points the loads may act on; documented per mechanism in docs/yaml.md.
  // Default: the links, no named point.
  virtual LoadBodies load_bodies() const;

  int link_count() const { return static_cast<int>(links_.size()); }
  const LinkInertia& link(int k) const { return links_[k]; }
  std::vector<std::string> link_names() const;
  const DriveLaw& drive() const { return *drive_; }

 protected:
  // Starts filling `out` for the drive value: its values and the sizes of the arrays.
  void begin_state(const DriveValue& d, RigidState& out, int hinges) const;
  // With loads: evaluates them at out.body into out.applied and returns true; without, clears
  // out.applied and returns false.
  bool evaluate_loads(RigidState& out) const;
  // After the couplings are set: the loads' forces on links as station forces in the chord frame
  // and the torques on links as start moments (a couple C at the start hinge: M(0) -= C).
  void couple_loads(RigidState& out) const;

  std::unique_ptr<DriveLaw> drive_;

 private:
  std::vector<LinkInertia> links_;
  Eigen::Vector2d gravity_ = Eigen::Vector2d::Zero();
  std::shared_ptr<const LoadSet> loads_;
};

// Rigid-body d'Alembert resultant of a link's mass distribution: force (global) and moment about
// the link's start hinge, from its mass, first and second moments; with m.gravity, the weight
// included (the origin's acceleration taken as origin_acc - gravity).
struct InertiaResultant {
  Eigen::Vector2d force;
  double moment_about_start;
};
InertiaResultant inertia_resultant(const LinkInertia& link, const LinkMotion& m);
// An applied load as a resultant (its force, its moment about the body's origin), and added to one.
inline InertiaResultant as_resultant(const BodyLoad& b) { return {b.force, b.moment}; }
inline InertiaResultant operator+(const InertiaResultant& d, const BodyLoad& b) {
  return {d.force + b.force, d.moment_about_start + b.moment};
}

// What a mechanism's YAML adapter builds: the mechanism and its link elements, in link order.
struct MechanismParts {
  std::unique_ptr<Mechanism> mechanism;
  std::vector<std::unique_ptr<LinkElement>> elements;
};

// Evaluates the rigid state at t = 0: a linkage that cannot start is an error in the file, at `node`.
void check_start(const Mechanism& m, const SceneNode& node);

// The inertias of a list of elements, in order.
std::vector<LinkInertia> link_inertias(const std::vector<std::unique_ptr<LinkElement>>& elements);

}  // namespace flexlink
