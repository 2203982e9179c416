#pragma once
// The finite-element link as the elastic model sees it (`element: hermite_fe`): HermiteFeBeam's
// frame elements, with the end conditions that join it to its neighbours (docs/model.md,
// "Finite-element links"). Its local DOFs are the beam's DOFs that are not held:
//  - an end whose translations are `fixed` (ground pivot, a rigid neighbour, or a link that is not
//    coupled) drops both; `shared` keeps both, in the global frame, for the elastic model to share
//    with the neighbour's; `slide` keeps only the component along a guide (a slider's line, or the
//    chord of a pinned crank), the transverse one is held;
//  - an end's rotation is free (pinned) unless `rotation_fixed` (a crank clamped to its shaft);
//  - an end that meets a rigid member carries that member's rigid hinge force on the translations
//    it keeps (`hinge_loads`, set_hinge_forces(); a slide along its own chord: guide_link = itself).
// Default ends: both translations fixed, rotations free: the link pinned at both hinges of its chord
// frame, as lumped_fd (links independent, rigid-reaction coupling).
//
// Contract: set_ends() is called before the model numbers the DOFs (dofs() changes with it) and
// never afterwards. A guide taken from another link (HermiteFeEnd::guide_link) needs that link
// updated first: the model updates the elements in link order, so it must have a lower index.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/LinkSpec.hpp"
#include "elements/HermiteFeBeam.hpp"
#include "elements/LinkElement.hpp"

namespace flexlink {

class HermiteFeLink;

struct HermiteFeEnd {
  enum class Translation { fixed, shared, slide };
  Translation translation = Translation::fixed;
  // slide: the guide's global angle (rad), or the chord of guide_link when that is set.
  double guide_angle = 0;
  const HermiteFeLink* guide_link = nullptr;
  double slide_mass = 0;  // slide: a point mass moving with the end along the guide (kg)
  bool rotation_fixed = false;
  // The rigid hinge forces on this end by rigid members (docs/model.md, "Load path"): the sum of
  // sign * hinge_force[index] (global, N) acts on the end's kept translations (shared: both, slide:
  // the component along the guide; nothing where they are held). Empty: none.
  std::vector<std::pair<int, double>> hinge_loads;
};

class HermiteFeLink final : public LinkElement {
 public:
  // spec.elements elements (>= 1), consistent mass unless spec.lumped_mass; spec.area > 0.
  explicit HermiteFeLink(const LinkSpec& spec);

  // Consistent (false, the default) or HRZ-lumped mass; before set_ends(), like it.
  void set_lumped_mass(bool lumped);
  // A block slides in this link's slot, held by its other member: a transverse support moving with
  // the block's station (HermiteFeBeam::set_moving_support) of stiffness kSupportFactor times the
  // pinned-pinned link's mid-span stiffness 48 EI / L^3, instead of the block's point force.
  // After set_lumped_mass(), like set_ends().
  static constexpr double kSupportFactor = 1e6;
  void set_slot_support(bool on);
  // The support's transverse force on the link (N, chord y) for the local DOF values (0 without).
  double slot_force(Eigen::Ref<const Eigen::VectorXd> dofs) const { return beam_.support_force(expand(dofs)); }
  // End conditions at the start (0) and far (1) hinge; see the contract above.
  void set_ends(const HermiteFeEnd& start, const HermiteFeEnd& end);
  const HermiteFeEnd& end(int which) const { return ends_[which]; }
  // Local index of the end's translation along global x (axis 0) or y (axis 1) when `shared`, or
  // along the guide (axis 0) when `slide`; -1 when that translation is held.
  int translation_dof(int which, int axis) const;
  // Chord angle of the last update() (rad): a guide for a neighbour's end.
  double chord_angle() const { return theta_; }
  const HermiteFeBeam& beam() const { return beam_; }
  // The beam DOF of each local DOF.
  const std::vector<int>& kept() const { return kept_; }

  const std::string& name() const override { return name_; }
  int dofs() const override { return static_cast<int>(kept_.size()); }
  double length() const override { return beam_.length(); }
  double mass() const override { return beam_.mass(); }
  double first_moment() const override { return beam_.first_moment(); }
  double second_moment() const override { return beam_.second_moment(); }
  const Eigen::VectorXd& stations() const override { return beam_.node_stations(); }
  unsigned output_fields() const override;
  void output(Eigen::Ref<const Eigen::VectorXd> dofs, unsigned fields, StationOutput& out) const override;
  // Shared ends: the global-frame translation; slide ends: the translation along the guide, turned
  // to the global frame (the guide of the last update()); held ends: false.
  bool hinge_displacement(Eigen::Ref<const Eigen::VectorXd> dofs, int which, Eigen::Vector2d& out) const override;
  void set_damping(double a, double b) override;
  bool is_symmetric() const override { return true; }
  bool mass_is_diagonal() const override { return beam_.properties().lumped_mass; }
  void set_geometric_stiffness(bool on) override { beam_.set_geometric_stiffness(on); }
  bool update(const LinkMotion& motion, const LinkCoupling& coupling) override;
  // The mechanism's rigid hinge forces at the instant of the next update() (RigidState::hinge_force,
  // global, N): each end takes the sum of its hinge_loads. The elastic model calls it every step.
  void set_hinge_forces(const std::vector<Eigen::Vector2d>& hinge_force) override;
  // The rigid hinge force on the end (global, N) of the last set_hinge_forces(): zero without.
  const Eigen::Vector2d& end_force(int which) const { return end_force_[which]; }
  const std::vector<std::pair<int, int>>& pattern() const override { return pattern_; }
  void values(double cM, double cC, double cK, double* out) const override;
  void apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
             Eigen::Ref<Eigen::VectorXd> y) const override;
  void load(Eigen::Ref<Eigen::VectorXd> f) const override;
  double stress_per_moment() const override { return stress_factor_; }
  void moment(Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> out) const override;

 private:
  void build_reduction();
  void build_sections();  // the stress factors and areas of the nodes
  double guide(int which) const;  // the end's guide angle (global, rad)
  Eigen::VectorXd expand(Eigen::Ref<const Eigen::VectorXd> local) const;

  std::string name_;
  HermiteFeBeam beam_;
  HermiteFeEnd ends_[2];
  double stress_factor_ = 0;  // the largest c/I (0: a section gives no c)
  Eigen::VectorXd node_stress_factor_, node_area_;  // c/I and A of each node's section
  double damp_a_ = 0;
  std::vector<int> kept_;                         // local -> beam DOF
  std::vector<std::pair<int, int>> pattern_;      // local pattern
  std::vector<int> from_beam_;                    // local pattern entry -> beam pattern entry
  int slide_dof_[2] = {-1, -1};                   // local DOF of a slide with mass, per end
  int slide_entry_[2] = {-1, -1};                 // its diagonal entry in pattern()
  double last_beta_[2] = {0, 0};                  // end frames of the previous update()
  double slide_load_[2] = {0, 0};                 // its d'Alembert load (N)
  Eigen::Vector2d end_force_[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  // rigid hinge loads
  double theta_ = 0;
  mutable std::vector<double> scratch_;
  mutable Eigen::VectorXd full_x_, full_y_;
};

}  // namespace flexlink
