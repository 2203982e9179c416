#pragma once
// Slider-crank: crank O -> A (link 0) turning about O = (0, 0), connecting rod A -> B (link 1),
// slider at B running on the line y = offset, its mass lumped at B. Closed-form rigid kinematics on
// either branch (slider right or left of the crank pin), rigid hinge, slider and guide reactions,
// drive torque. Both links are lumped_fd elements pinned at both ends of their chords (or rigid);
// the slider's mass enters the rod through the rigid hinge force at B (its axial force and the
// reaction at A). docs/mechanisms.md derives every formula.
#include <memory>

#include "core/Scene.hpp"
#include "mechanisms/DriveLaw.hpp"
#include "mechanisms/Mechanism.hpp"
#include "mechanisms/SliderDyad.hpp"

namespace flexlink {

struct SliderCrankKinematics {
  double theta[2], omega[2], alpha[2];  // crank, rod
  PointMotion A, B;                     // crank pin, slider
};

struct SliderCrankGeometry {
  double crank = 0, rod = 0;  // m
  double offset = 0;          // m, the guide's height y = offset
  int side = 1;               // +1: slider right of the crank pin (branch right), -1: left
  double slider_mass = 0;     // kg
};

// Links, in order: 0 crank, 1 rod.
class SliderCrank final : public Mechanism {
 public:
  SliderCrank(const SliderCrankGeometry& geometry, std::vector<LinkInertia> links, std::unique_ptr<DriveLaw> drive);

  std::string type() const override { return "slider_crank"; }
  std::string describe() const override;
  // O: on the crank by the ground; A: on the rod by the crank; B: on the slider by the rod;
  // guide: on the slider by its guide (x = 0).
  std::vector<std::string> hinge_names() const override { return {"O", "A", "B", "guide"}; }
  using Mechanism::evaluate;
  void evaluate(const DriveValue& drive, RigidState& out) const override;
  // cos(theta_rod): the rod perpendicular to the guide at 0 (SliderDyad::toggle_measure).
  double toggle_measure(const DriveValue& d) const override;
  // Bodies: crank, rod, slider; points O, A (crank), B (rod), slider.
  LoadBodies load_bodies() const override;

  // Kinematics at crank angle/speed/acceleration; throws KinematicsError on failure.
  SliderCrankKinematics kinematics(double theta1, double omega1, double alpha1, double t) const;

  double crank_length() const { return crank_; }
  double rod_length() const { return dyad_.rod_length(); }
  double offset() const { return dyad_.offset(); }
  double slider_mass() const { return slider_mass_; }

  // O: crank start (driven); A: crank end - rod start; B: rod end on the slider, guide along +x.
  MechanismTopology topology() const override {
    MechanismTopology t;
    t.ground = {{0, 0}};
    t.revolute = {{{0, 1}, {1, 0}}};
    t.revolute_names = {"A"};
    t.slides = {{{1, 1}, 0.0, slider_mass_, "B"}};
    return t;
  }

 private:
  double crank_;
  SliderDyad dyad_;
  double slider_mass_;
};

// The YAML adapter (type slider_crank): elements in the model form and the mechanism
// (build_model() checks that it can start).
MechanismParts read_slider_crank(const SceneNode& node, const std::string& form);

}  // namespace flexlink
