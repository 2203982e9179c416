#pragma once
// Crank-shaper quick-return (the Whitworth family's oscillating-slotted-lever form), written by
// following docs/extending.md. Topology (docs/mechanisms.md has the figure and every formula):
//   O1 = (0, 0)  rocker pivot;  O2 = (0, d)  crank pivot, d = pivot_distance > crank length r
//   crank   O2 -> A   (link 0), driven; its pin A carries a sliding block (point mass m_b)
//   rocker  O1 -> C   (link 1), slotted: the block slides in it at the moving station s = |A - O1|
//   link    C -> D    (link 2), to the ram
//   ram     D, a point mass m_r on the guide y = h (ram_height), frictionless
// The block bears on the rocker with a force normal to the slot (no friction), a transverse point
// load at the moving station s(t) (LinkCoupling::point_force); the rocker is pinned at O1 and C.
// Forward strokes take the longer part of the crank turn: time ratio (pi + 2 asin(r/d)) / (pi -
// 2 asin(r/d)).
#include <memory>

#include "core/Scene.hpp"
#include "mechanisms/DriveLaw.hpp"
#include "mechanisms/Mechanism.hpp"
#include "mechanisms/SliderDyad.hpp"

namespace flexlink {

struct QuickReturnKinematics {
  double theta[3], omega[3], alpha[3];  // crank, rocker, link
  double s = 0, s_rate = 0;             // block station on the rocker |A - O1| and its rate
  PointMotion A, C, D;                  // crank pin (block), rocker tip, ram
};

struct QuickReturnGeometry {
  double pivot_distance = 0;     // m, |O2 - O1| = d > crank
  double crank = 0, rocker = 0;  // m
  double link = 0;               // m, rocker tip C to ram D
  double ram_height = 0;         // m, the ram's guide y = h
  int side = 1;                  // +1: ram right of the rocker (branch right), -1: left
  double block_mass = 0, ram_mass = 0;  // kg
};

// Links, in order: 0 crank, 1 rocker, 2 link.
class QuickReturn final : public Mechanism {
 public:
  QuickReturn(const QuickReturnGeometry& geometry, std::vector<LinkInertia> links, std::unique_ptr<DriveLaw> drive);

  std::string type() const override { return "quick_return"; }
  std::string describe() const override;
  // O2: on the crank by the ground; A: on the block by the crank; block: on the block by the rocker
  // (normal to the slot); O1: on the rocker by the ground; C: on the link by the rocker; D: on the
  // ram by the link; guide: on the ram by its guide (x = 0).
  std::vector<std::string> hinge_names() const override { return {"O2", "A", "block", "O1", "C", "D", "guide"}; }
  // O2: crank start (driven); O1: rocker start; C: rocker end - link start; D: link end on the ram,
  // guide along +x. The block in the slot is no joint here: it stays the rocker's point load, and
  // the crank's tip A is held in its chord frame (the slot's moving station is not a node; the
  // moving support of HermiteFeLink::set_slot_support is not used, docs/model.md says why).
  MechanismTopology topology() const override {
    MechanismTopology t;
    t.ground = {{0, 0}, {1, 0}};
    t.revolute = {{{1, 1}, {2, 0}}};
    t.revolute_names = {"C"};
    t.slides = {{{2, 1}, 0.0, ram_mass_, "D"}};
    return t;
  }
  using Mechanism::evaluate;
  void evaluate(const DriveValue& drive, RigidState& out) const override;
  // cos(theta_link): the ram link perpendicular to the ram's guide at 0 (SliderDyad::toggle_measure).
  double toggle_measure(const DriveValue& d) const override;
  // Bodies: crank, rocker, link, block, ram; points O2, A (crank), block, O1, C (rocker), D (link), ram.
  LoadBodies load_bodies() const override;

  QuickReturnKinematics kinematics(double theta1, double omega1, double alpha1, double t) const;

  double pivot_distance() const { return d_; }
  double crank_length() const { return r_; }
  double rocker_length() const { return rocker_; }
  double block_mass() const { return block_mass_; }
  double ram_mass() const { return ram_mass_; }
  const SliderDyad& ram_dyad() const { return dyad_; }
  // Forward-stroke to return-stroke time ratio at constant crank speed.
  double time_ratio() const;

 private:
  double d_, r_, rocker_;
  SliderDyad dyad_;
  double block_mass_, ram_mass_;
};

// The YAML adapter (type quick_return): elements in the model form and the mechanism
// (build_model() checks that it can start).
MechanismParts read_quick_return(const SceneNode& node, const std::string& form);

}  // namespace flexlink
