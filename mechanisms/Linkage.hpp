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
#include <string>
#include <vector>

#include "core/Scene.hpp"
#include "core/SceneReader.hpp"
#include "mechanisms/LinkageKinematics.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

// The linkage of a `type: linkage` map: the solver's spec, and per link (binary body, in the
// spec's body order) the element data of parse_link. Every key is checked; every mistake in the
// topology is reported at its entry (file:line:col).
struct LinkageScene {
  LinkageSpec spec;
  std::vector<LinkSpec> links;   // the binary links, in body order
  std::vector<int> link_body;    // per entry of `links`: its body index in spec.bodies
};
LinkageScene read_linkage(const SceneNode& mechanism, const std::string& form);

class Linkage final : public Mechanism {
 public:
  Linkage(const SceneNode& node, const std::string& form);

  std::string type() const override { return "linkage"; }
  std::string describe() const override;
  std::vector<std::string> hinge_names() const override;
  void evaluate(double t, RigidState& out) const override;

  const LinkageKinematics& kinematics() const { return *kin_; }
  int link_body(int element) const { return link_body_[element]; }
  // Several lines for `info`: bodies, joints, mobility, loops, four-bar loops.
  std::string topology_text() const { return kin_->topology_text(); }

 private:
  std::unique_ptr<LinkageKinematics> kin_;
  std::vector<int> link_body_;  // element -> body
  int drive_joint_ = 0;         // index of the driven joint in the spec's joints
};

}  // namespace flexlink
