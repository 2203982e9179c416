#include "model/HingeCoupling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "core/Error.hpp"
#include "elements/HermiteFeLink.hpp"
#include "mechanisms/Linkage.hpp"
#include "mechanisms/QuickReturn.hpp"

namespace flexlink {

bool has_finite_element_links(const std::vector<std::unique_ptr<LinkElement>>& elements) {
  for (const auto& e : elements)
    if (dynamic_cast<const HermiteFeLink*>(e.get())) return true;
  return false;
}

std::vector<int> slotted_links(const Mechanism& mechanism) {
  if (dynamic_cast<const QuickReturn*>(&mechanism)) return {1};  // its rocker (link 1)
  if (const auto* linkage = dynamic_cast<const Linkage*>(&mechanism)) return linkage->slotted_links();
  return {};
}

DofMap couple_hinges(std::vector<std::unique_ptr<LinkElement>>& elements, const MechanismTopology& topology,
                     const HingeCouplingOptions& options) {
  const int n = static_cast<int>(elements.size());
  auto fe = [&](const LinkEnd& at) -> HermiteFeLink* {
    if (at.link < 0 || at.link >= n || at.end < 0 || at.end > 1)
      throw Error(fmt::format("mechanism topology: no link end ({}, {})", at.link, at.end));
    return dynamic_cast<HermiteFeLink*>(elements[at.link].get());
  };
  using T = HermiteFeEnd::Translation;
  std::vector<std::array<HermiteFeEnd, 2>> ends(n);  // default: translations held, rotations free
  for (const LinkEnd& g : topology.ground)
    if (fe(g) && g.link == topology.driven_link && g.end == 0) ends[g.link][0].rotation_fixed = options.crank_clamped;
  for (const auto& s : topology.slides) {
    if (!fe(s.at)) continue;
    HermiteFeEnd& e = ends[s.at.link][s.at.end];
    e.translation = T::slide;
    e.guide_angle = s.guide_angle;
    e.slide_mass = s.mass;
  }
  // Revolute joints: shared translations between two finite-element ends; held next to a rigid link.
  struct Pair {
    LinkEnd a, b;
    bool along_crank;  // pinned crank: only the translation along the crank's chord is shared
  };
  std::vector<Pair> shared;
  for (const auto& [a, b] : topology.revolute) {
    HermiteFeLink *ea = fe(a), *eb = fe(b);
    if (!ea || !eb) continue;
    const bool crank_joint = !options.crank_clamped && (a.link == topology.driven_link || b.link == topology.driven_link);
    if (crank_joint) {
      const LinkEnd crank = a.link == topology.driven_link ? a : b, other = a.link == topology.driven_link ? b : a;
      if (other.link < crank.link)
        throw Error("crank_root: pinned needs the driven link before its neighbours in the link order");
      for (const LinkEnd& at : {crank, other}) {
        HermiteFeEnd& e = ends[at.link][at.end];
        e.translation = T::slide;
        e.guide_link = dynamic_cast<const HermiteFeLink*>(elements[crank.link].get());
      }
    } else {
      ends[a.link][a.end].translation = T::shared;
      ends[b.link][b.end].translation = T::shared;
    }
    shared.push_back({a, b, crank_joint});
  }
  for (int k = 0; k < n; ++k)
    if (auto* e = dynamic_cast<HermiteFeLink*>(elements[k].get())) {
      e->set_lumped_mass(options.lumped_mass);
      e->set_ends(ends[k][0], ends[k][1]);
      e->set_slot_support(std::find(options.slots.begin(), options.slots.end(), k) != options.slots.end());
    }
  DofMap map;
  for (const auto& e : elements) map.add_element(e->dofs());
  for (const Pair& p : shared) {
    const HermiteFeLink *ea = fe(p.a), *eb = fe(p.b);
    for (int axis = 0; axis < (p.along_crank ? 1 : 2); ++axis)
      map.share(p.a.link, ea->translation_dof(p.a.end, axis), p.b.link, eb->translation_dof(p.b.end, axis));
  }
  return map;
}

}  // namespace flexlink
