#pragma once
// Couples finite-element links through their hinges (docs/model.md, "Finite-element links"): at a
// revolute joint between two hermite_fe links the two ends share their translations (global frame),
// each keeps its own rotation; ground pivots hold the translations; a joint to a rigid member
// frees them as far as the rest holds the link (below) and loads them with its rigid hinge force; a
// slider end keeps only its translation along the guide and carries the slider's mass; the driven
// link is clamped to its shaft in rotation (crank_root clamped) or pinned, the drive torque then
// acting on its root rotation and the joint at its far end expressed in its chord frame with the
// transverse translation held (the drive prescribes the chord angle, as in lumped_fd). A link listed
// in options.slots (slotted_links()) is supported transversely at its block's moving station
// (HermiteFeLink::set_slot_support); the scenes pass none (docs/model.md, "Joints": with Newmark's
// average acceleration the stiff moving support is unstable), the block stays a point load.
//
// A link end that meets a rigid member (a rigid link, a rigid body, a block in a slot; listed in
// options.end_forces) keeps as DOFs the translations that the rest of its cluster of
// finite-element links does not need held: transverse to its chord is held before along it, and a
// translation is held only when it removes a rigid-body mode of the cluster (a rank test on the
// start's chord frames). A kept translation carries the rigid member's hinge force.
//
// Contract: couple_hinges() sets every HermiteFeLink's ends and mass model, then numbers the DOFs:
// elements in link order, shared translations merged. Other elements keep their own blocks.
// Throws Error when a joint names a link or end that does not exist.
#include <memory>
#include <string>
#include <vector>

#include "core/DofMap.hpp"
#include "elements/LinkElement.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

// Where the rigid hinge force on a link end is, for the link ends pinned to another member than the
// ground or a slider on a ground guide (another link, a rigid body, a block in a slot): the force on
// that link by the member is sign * RigidState::hinge_force[hinge]; `other` is the member's link
// index when it is a link of the mechanism, -1 for a rigid body or a block.
struct EndForce {
  LinkEnd at;
  int hinge = -1;
  double sign = 1;
  int other = -1;
};
// Those of the four-bar, slider-crank, quick-return and linkage (empty for another mechanism: its
// finite-element ends that meet a rigid member then stay held).
std::vector<EndForce> rigid_end_forces(const Mechanism& mechanism);

struct HingeCouplingOptions {
  bool crank_clamped = true;  // crank_root: clamped | pinned
  bool lumped_mass = false;   // mass: consistent | lumped
  std::vector<int> slots;     // links with a block in their slot (slotted_links())
  // The rigid state at the start: its chord frames decide which translations of the link ends that
  // meet a rigid member stay held (the fewest that leave K non-singular, docs/model.md "Load
  // path"); the others are DOFs loaded by the rigid hinge force (options.end_forces).
  // Null: such ends stay held in both directions and unloaded.
  const RigidState* start = nullptr;
  std::vector<EndForce> end_forces;  // rigid_end_forces(mechanism)
};

// The links of the mechanism with a block sliding in their slot, the block held by its other member
// (the crank's pin): the quick-return's rocker, a linkage's links that guide a block. Empty for
// the other mechanisms.
std::vector<int> slotted_links(const Mechanism& mechanism);

// True when any element is a HermiteFeLink.
bool has_finite_element_links(const std::vector<std::unique_ptr<LinkElement>>& elements);

DofMap couple_hinges(std::vector<std::unique_ptr<LinkElement>>& elements, const MechanismTopology& topology,
                     const HingeCouplingOptions& options);

}  // namespace flexlink
