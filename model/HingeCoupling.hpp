#pragma once
// Couples finite-element links through their hinges (docs/model.md, "Finite-element links"): at a
// revolute joint between two hermite_fe links the two ends share their translations (global frame),
// each keeps its own rotation; ground pivots and joints to a rigid link hold the translations; a
// slider end keeps only its translation along the guide and carries the slider's mass; the driven
// link is clamped to its shaft in rotation (crank_root clamped) or pinned, the drive torque then
// acting on its root rotation and the joint at its far end expressed in its chord frame with the
// transverse translation held (the drive prescribes the chord angle, as in lumped_fd). A link listed
// in options.slots (slotted_links()) is supported transversely at its block's moving station
// (HermiteFeLink::set_slot_support); the scenes pass none (docs/model.md, "Joints": with Newmark's
// average acceleration the stiff moving support is unstable), the block stays a point load.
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

struct HingeCouplingOptions {
  bool crank_clamped = true;  // crank_root: clamped | pinned
  bool lumped_mass = false;   // mass: consistent | lumped
  std::vector<int> slots;     // links with a block in their slot (slotted_links())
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
