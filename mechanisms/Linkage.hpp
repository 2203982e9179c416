#pragma once
// `type: linkage`: any planar linkage read from the scene (points, links, rigid bodies, blocks,
// revolute and prismatic joints, one driven joint), solved by LinkageKinematics. Every link
// (binary: two joints) becomes a link element like in the dedicated mechanisms, flexible
// (lumped_fd) or `rigid: true`; rigid bodies with three or more joints and blocks (sliders and
// sliding blocks, point masses) only load the rigid reactions. docs/mechanisms.md, chapter
// "Writing a linkage scene", documents the keys and the formulation; docs/yaml.md lists every key.
//
// RigidState per link element: its chord frame's motion; coupling = the chord-x part of the sum of
// the joint forces on it at its start point, the drive torque there (M(0) = -T on the driven link),
// and the transverse force of a block sliding on it at the block's station. Hinge forces: one per
// joint, in the scene's order: on the joint's second member by its first (prismatic: on the block
// by its guide).
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/Scene.hpp"
#include "core/SceneReader.hpp"
#include "mechanisms/LinkageKinematics.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

class Linkage final : public Mechanism {
 public:
  // links: the inertia of every link (binary body of the spec), in the spec's body order; the
  // spec's inertia of those bodies is replaced by it. Throws LinkageSpecError for a wrong spec and
  // KinematicsError when the linkage cannot assemble at the drive's start.
  Linkage(LinkageSpec spec, std::vector<LinkInertia> links, std::unique_ptr<DriveLaw> drive);

  std::string type() const override { return "linkage"; }
  std::string describe() const override;
  std::vector<std::string> hinge_names() const override;
  using Mechanism::evaluate;
  void evaluate(const DriveValue& drive, RigidState& out) const override;
  // LinkageKinematics::toggle_measure of the pose at d: the Hadamard-normalised determinant of the
  // constraint Jacobian, 0 at a toggle or lock-up of any loop.
  double toggle_measure(const DriveValue& d) const override;
  // Bodies: every body of the scene in its order (links, rigid bodies, blocks); points: the scene's
  // points, each on the first body that has it (ground when none), and the blocks by name.
  LoadBodies load_bodies() const override;
  // The joints between link elements, for finite-element links (model/HingeCoupling.hpp): a
  // revolute joint between two links is a shared hinge, one between a link and the ground a ground
  // pivot; a link pinned to a block that slides on a ground guide slides with the block's mass
  // along the guide; a link pinned to a rigid body, or to a block sliding on a link (the slot's
  // point load), is held. The driven link is the link whose start is the driven joint on the
  // ground (-1 when the driven joint is not of that kind). Names: the joints' names.
  MechanismTopology topology() const override;
  // What the finite-element links cannot represent in this linkage, as (scene item, message),
  // empty when nothing: the driven joint on a flexible link elsewhere than at its start on the
  // ground, a block that joins two or more links on a ground guide, or that joins a link without
  // any guide (a free point mass on a link's end).
  std::vector<std::pair<std::string, std::string>> finite_element_problems() const;
  // The links with a block sliding in them (prismatic joints whose guide is a link), in link order.
  std::vector<int> slotted_links() const;

  const LinkageKinematics& kinematics() const { return *kin_; }
  int link_body(int element) const { return link_body_[element]; }
  // Several lines for `info`: bodies, joints, mobility, loops, four-bar loops.
  std::string topology_text() const { return kin_->topology_text(); }

 private:
  std::unique_ptr<LinkageKinematics> kin_;
  std::vector<int> link_body_;  // element -> body
  int drive_joint_ = 0;         // index of the driven joint in the spec's joints
  // Per link, found once: the revolute joints at its start point with the sign of their force on
  // it (+1: the link is their second body), and the prismatic joints it guides with their block's
  // body; evaluate() then costs O(joints) per pose, not O(links x joints).
  std::vector<std::vector<std::pair<int, double>>> start_joints_;
  std::vector<std::vector<std::pair<int, int>>> slot_joints_;
};

// The YAML adapter: reads a `mechanism:` map of type linkage (every key checked, every topology
// mistake reported at its entry, file:line:col), builds the link elements in the model form and the
// mechanism. build_model() checks that it can start (check_start).
MechanismParts read_linkage(const SceneNode& node, const std::string& form);

// `flexlink assemble` (docs/cli.md): the linkage of a `type: linkage` map assembled from its link
// lengths at drive angle `theta` (rad; none: the drive's angle at t = 0), on the branch nearest the
// drawing (Newton from the drawn points at the drawing's own crank angle, continued to theta). Each
// point named in `flip` joins exactly two links; its drawn guess is mirrored across the line through
// their other ends first, which picks the dyad's other branch. Errors as read_linkage's (InputError
// at the entry), a wrong `flip` as InputError("--flip <point>", ...).
struct LinkageAssembly {
  double theta = 0;  // rad
  std::string driven_joint;
  std::vector<std::pair<std::string, Eigen::Vector2d>> points;  // every point, in the scene's order
  std::vector<PointShift> shifts;  // how far the drawing (flips applied) moved when assembled
  double longest = 0;              // LinkageKinematics::longest_member
};
LinkageAssembly assemble_linkage(const SceneNode& node, const std::string& form, std::optional<double> theta,
                                 const std::vector<std::string>& flip);

// `flexlink info` on a linkage that cannot assemble: its topology checked (its mistakes thrown as
// read_linkage throws them), not assembled (LinkageKinematics::Unassembled).
std::unique_ptr<LinkageKinematics> unassembled_linkage(const SceneNode& node, const std::string& form);

// The drawing check (LinkageKinematics::drawing_shifts): the points the assembly moved farther than
// `fraction` of the longest member, farthest first.
std::vector<PointShift> moved_points(const LinkageKinematics& kin, double fraction = 0.05);

}  // namespace flexlink
