#pragma once
// Couples finite-element links through their hinges (docs/model.md, "Finite-element links"): at a
// revolute joint between two hermite_fe links the two ends share their translations (global frame),
// each keeps its own rotation; ground pivots and joints to a rigid link hold the translations; a
// slider end keeps only its translation along the guide and carries the slider's mass; the driven
// link is clamped to its shaft in rotation (crank_root clamped) or pinned, the drive torque then
// acting on its root rotation and the joint at its far end expressed in its chord frame with the
// transverse translation held (the drive prescribes the chord angle, as in lumped_fd).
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
};

// True when any element is a HermiteFeLink.
bool has_finite_element_links(const std::vector<std::unique_ptr<LinkElement>>& elements);

DofMap couple_hinges(std::vector<std::unique_ptr<LinkElement>>& elements, const MechanismTopology& topology,
                     const HingeCouplingOptions& options);

}  // namespace flexlink
