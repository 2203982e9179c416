#pragma once
// The seed's four-bar: crank O1->A (link 1), coupler A->B (link 2), rocker O2->B (link 3),
// ground O1 = (0,0), O2 = (L4, 0). Rigid kinematics by circle intersection on the chosen branch,
// rigid hinge reactions from the three free bodies (seed 8-29, corrected), drive torque T.
// Links, in order: 0 crank, 1 coupler, 2 rocker. Hinges: O1, A, B, O2 (see hinge_names()).
#include <Eigen/Core>

#include <memory>

#include "core/Scene.hpp"
#include "mechanisms/DriveLaw.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

enum class Branch { open, crossed };

// Grashof classification of a four-bar with the given crank (input), coupler, rocker (output)
// and ground lengths: "crank-rocker", "double-crank", "double-rocker", "rocker-crank" (Grashof),
// "change-point" (s + l = p + q) or "triple-rocker" (non-Grashof).
std::string grashof_class(double crank, double coupler, double rocker, double ground);

struct FourBarKinematics {
  double theta[3], omega[3], alpha[3];  // crank, coupler, rocker
  Eigen::Vector2d A, B, A_acc;
};

struct FourBarGeometry {
  double crank = 0, coupler = 0, rocker = 0, ground = 0;  // m
  Branch branch = Branch::open;
};

class FourBar final : public Mechanism {
 public:
  // links: crank, coupler, rocker (their lengths must equal the geometry's).
  FourBar(const FourBarGeometry& geometry, std::vector<LinkInertia> links, std::unique_ptr<DriveLaw> drive);

  std::string type() const override { return "four_bar"; }
  std::string describe() const override;
  std::vector<std::string> hinge_names() const override { return {"O1", "A", "B", "O2"}; }
  // O1: crank start (driven); A: crank end - coupler start; B: coupler end - rocker end; O2: rocker start.
  MechanismTopology topology() const override {
    MechanismTopology t;
    t.ground = {{0, 0}, {2, 0}};
    t.revolute = {{{0, 1}, {1, 0}}, {{1, 1}, {2, 1}}};
    t.revolute_names = {"A", "B"};
    return t;
  }
  using Mechanism::evaluate;
  void evaluate(const DriveValue& drive, RigidState& out) const override;
  // sin(theta3 - theta2): coupler and rocker aligned at 0 (a change point or a dead point of the rocker).
  double toggle_measure(const DriveValue& d) const override;
  // Bodies: crank, coupler, rocker; points O1, A (crank), B (coupler), O2.
  LoadBodies load_bodies() const override;

  // Kinematics at crank angle/speed/acceleration; throws KinematicsError on failure.
  FourBarKinematics kinematics(double theta1, double omega1, double alpha1, double t) const;

  double ground() const { return ground_; }
  Branch branch() const { return branch_; }

 private:
  double L_[3];  // crank, coupler, rocker
  double ground_;
  Branch branch_;
};

// The YAML adapter: reads a `mechanism:` map of type four_bar, builds the link elements in the model
// form ("load" | "moment") and the mechanism. build_model() checks that it can start (check_start);
// `flexlink info` describes one that cannot.
MechanismParts read_four_bar(const SceneNode& node, const std::string& form);

}  // namespace flexlink
