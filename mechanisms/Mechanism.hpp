#pragma once
// A mechanism: rigid kinematics of its links, their rigid-body hinge reactions and drive torque,
// and the link elements it owns. It numbers the DOFs: element k's block starts at offset(k).
//
// Contract of evaluate(t): fills `out` with the rigid state at time t (kinematics of every link's
// chord frame, rigid hinge loads acting on every link, drive torque, hinge forces) from the
// lumped mass distribution of the elements. Throws KinematicsError, naming the crank angle and t,
// when the linkage cannot assemble or is at a toggle position.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "core/Scene.hpp"
#include "core/SceneReader.hpp"
#include "elements/LinkElement.hpp"
#include "mechanisms/DriveLaw.hpp"

namespace flexlink {

struct RigidState {
  double t = 0;
  double drive_angle = 0, drive_speed = 0, drive_acceleration = 0;  // the input link's
  std::vector<LinkMotion> motion;      // per link
  std::vector<LinkCoupling> coupling;  // per link
  double drive_torque = 0;             // N m, acting on the input link, counter-clockwise positive
  std::vector<Eigen::Vector2d> hinge_force;  // global frame, see hinge_names()
};

class Mechanism {
 public:
  virtual ~Mechanism() = default;

  virtual std::string type() const = 0;
  // One line: e.g. "four_bar, crank-rocker (Grashof), open branch".
  virtual std::string describe() const = 0;
  // Names of the hinge forces in RigidState::hinge_force, each "X" meaning "force on ... by ...";
  // documented per mechanism in docs/.
  virtual std::vector<std::string> hinge_names() const = 0;
  virtual void evaluate(double t, RigidState& out) const = 0;

  int link_count() const { return static_cast<int>(elements_.size()); }
  LinkElement& element(int k) { return *elements_[k]; }
  const LinkElement& element(int k) const { return *elements_[k]; }
  int offset(int k) const { return offsets_[k]; }
  int dofs() const { return offsets_.empty() ? 0 : offsets_.back(); }

 const DriveLaw& drive() const { return *drive_; }

 protected:
  // Reads the input link's law from the mechanism's `drive` map.
  void read_drive(const SceneNode& mechanism) { drive_ = make_drive_law(mechanism.at("drive")); }
  // Evaluates the rigid state at t = 0: a linkage that cannot start is an error in the file, at `node`.
  void check_start(const SceneNode& node) const;
  // Starts filling `out` at time t: the drive's values and the sizes of its arrays.
  DriveValue begin_state(double t, RigidState& out, int hinges) const;

  std::unique_ptr<DriveLaw> drive_;

  void add_element(std::unique_ptr<LinkElement> e) {
    if (offsets_.empty()) offsets_.push_back(0);
    offsets_.push_back(offsets_.back() + e->dofs());
    elements_.push_back(std::move(e));
  }

 private:
  std::vector<std::unique_ptr<LinkElement>> elements_;
  std::vector<int> offsets_;  // size link_count()+1
};

// Rigid-body d'Alembert resultant of a link's lumped masses: force (global) and moment about the
// link's start hinge, from the element's mass, first and second moments.
struct InertiaResultant {
  Eigen::Vector2d force;
  double moment_about_start;
};
InertiaResultant inertia_resultant(const LinkElement& e, const LinkMotion& m);

// The element a link spec asks for: RigidLink when spec.rigid, else the lumped_fd link in the
// model form ("load" -> LumpedFdLink, "moment" -> LumpedFdMomentLink). Every mechanism builds its
// links through this, so `rigid: true` works everywhere.
std::unique_ptr<LinkElement> make_link_element(const LinkSpec& spec, const std::string& form);

}  // namespace flexlink
