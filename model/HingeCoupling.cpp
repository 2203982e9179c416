#include "model/HingeCoupling.hpp"

#include <fmt/format.h>

#include <Eigen/QR>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/Error.hpp"
#include "elements/HermiteFeLink.hpp"
#include "mechanisms/FourBar.hpp"
#include "mechanisms/Linkage.hpp"
#include "mechanisms/QuickReturn.hpp"
#include "mechanisms/SliderCrank.hpp"

namespace flexlink {

bool has_finite_element_links(const std::vector<std::unique_ptr<LinkElement>>& elements) {
  for (const auto& e : elements)
    if (dynamic_cast<const HermiteFeLink*>(e.get())) return true;
  return false;
}

std::vector<EndForce> rigid_end_forces(const Mechanism& mechanism) {
  // The dedicated mechanisms' hinge forces (their hinge_names()): the four-bar's FA (1) on the
  // coupler by the crank and FB (2) on the rocker by the coupler; the slider-crank's FA (1) on the
  // rod by the crank; the quick-return's A (1) on the block by the crank's tip and C (4) on the
  // link by the rocker.
  if (dynamic_cast<const FourBar*>(&mechanism)) return {{{0, 1}, 1, -1.0, 1}, {{1, 0}, 1, 1.0, 0}, {{1, 1}, 2, -1.0, 2}, {{2, 1}, 2, 1.0, 1}};
  if (dynamic_cast<const SliderCrank*>(&mechanism)) return {{{0, 1}, 1, -1.0, 1}, {{1, 0}, 1, 1.0, 0}};
  if (dynamic_cast<const QuickReturn*>(&mechanism)) return {{{0, 1}, 1, -1.0, -1}, {{1, 1}, 4, -1.0, 2}, {{2, 0}, 4, 1.0, 1}};
  const auto* linkage = dynamic_cast<const Linkage*>(&mechanism);
  if (!linkage) return {};
  // A joint's force acts on its second member by its first: + on a link that is second, - on one
  // that is first. Not at the ground, nor at a block on a ground guide (the link's end slides with
  // the block's mass and inertia load, HermiteFeEnd::slide_mass).
  const LinkageSpec& s = linkage->kinematics().spec();
  std::map<std::string, int> link_of;
  for (int k = 0; k < linkage->link_count(); ++k) link_of[s.bodies[linkage->link_body(k)].name] = k;
  auto on_ground_guide = [&](const std::string& name) {
    for (const LinkageBody& b : s.bodies)
      if (b.name == name && b.kind == LinkageBodyKind::block)
        for (const LinkageJoint& g : s.joints)
          if (g.kind == LinkageJointKind::prismatic && g.second == name && g.first == "ground") return true;
    return false;
  };
  std::vector<EndForce> out;
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    const LinkageJoint& jt = s.joints[j];
    if (jt.kind != LinkageJointKind::revolute || jt.first == "ground" || jt.second == "ground") continue;
    if (on_ground_guide(jt.first) || on_ground_guide(jt.second)) continue;
    const auto a = link_of.find(jt.first), b = link_of.find(jt.second);
    const int la = a != link_of.end() ? a->second : -1, lb = b != link_of.end() ? b->second : -1;
    auto end_at = [&](int k) { return LinkEnd{k, s.bodies[linkage->link_body(k)].points[0] == jt.point ? 0 : 1}; };
    if (la >= 0) out.push_back({end_at(la), static_cast<int>(j), -1.0, lb});
    if (lb >= 0) out.push_back({end_at(lb), static_cast<int>(j), 1.0, la});
  }
  return out;
}

std::vector<int> slotted_links(const Mechanism& mechanism) {
  if (dynamic_cast<const QuickReturn*>(&mechanism)) return {1};  // its rocker (link 1)
  if (const auto* linkage = dynamic_cast<const Linkage*>(&mechanism)) return linkage->slotted_links();
  return {};
}

namespace {

struct SharedHinge {
  LinkEnd a, b;
  bool along_crank;  // pinned crank: only the translation along the crank's chord is shared
};

// The ends of finite-element links that meet a rigid member (docs/model.md, "Load path"). The
// rigid-body modes of the finite-element links are the rigid displacements (dx, dy, dphi) of every
// finite-element link's chord frame (about its start, at the start's chord angles); each held
// translation direction or rotation is one row on them. Such an end's transverse and then axial
// translation is held only when its row raises the rank (it removes a mode the rest leaves free);
// the translations it keeps carry the rigid members' hinge forces. A shared or sliding end that
// also meets a rigid member takes its force on the translations it keeps.
void free_rigid_ends(const std::vector<std::unique_ptr<LinkElement>>& elements, const std::vector<EndForce>& end_forces,
                     const RigidState& start, const std::vector<SharedHinge>& shared,
                     const std::vector<std::array<char, 2>>& placed, std::vector<std::array<HermiteFeEnd, 2>>& ends) {
  using T = HermiteFeEnd::Translation;
  const int n = static_cast<int>(elements.size());
  auto fe = [&](int k) { return k >= 0 && k < n ? dynamic_cast<const HermiteFeLink*>(elements[k].get()) : nullptr; };
  if (static_cast<int>(start.motion.size()) != n) return;
  std::vector<std::array<std::vector<std::pair<int, double>>, 2>> loads(n);
  for (const EndForce& f : end_forces)  // another finite-element link's force is internal
    if (fe(f.at.link) && !fe(f.other) && f.hinge >= 0 && f.at.end >= 0 && f.at.end <= 1)
      loads[f.at.link][f.at.end].push_back({f.hinge, f.sign});
  std::vector<int> col(n, -1);
  int cols = 0;
  for (int k = 0; k < n; ++k)
    if (fe(k)) col[k] = 3 * cols++;
  if (cols == 0) return;
  auto index_of = [&](const HermiteFeLink* link) {
    for (int k = 0; k < n; ++k)
      if (elements[k].get() == link) return k;
    return -1;
  };
  auto chord = [&](int k) { return Eigen::Vector2d(std::cos(start.motion[k].theta), std::sin(start.motion[k].theta)); };
  auto normal = [](const Eigen::Vector2d& e) { return Eigen::Vector2d(-e.y(), e.x()); };
  // The row of the rigid displacement of link k's end w along d: d . (dr + dphi z x p).
  auto along = [&](int k, int w, const Eigen::Vector2d& d) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(3 * cols);
    const Eigen::Vector2d p = w == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(elements[k]->length() * chord(k));
    r[col[k]] = d.x(), r[col[k] + 1] = d.y(), r[col[k] + 2] = d.y() * p.x() - d.x() * p.y();
    return r;
  };
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<std::array<char, 2>> candidate(n, {0, 0});
  const Eigen::Vector2d ex(1, 0), ey(0, 1);
  for (int k = 0; k < n; ++k) {
    if (!fe(k)) continue;
    for (int w = 0; w < 2; ++w) {
      const HermiteFeEnd& e = ends[k][w];
      candidate[k][w] = !placed[k][w] && !loads[k][w].empty();
      if (e.translation == T::fixed && !candidate[k][w]) rows.push_back(along(k, w, ex)), rows.push_back(along(k, w, ey));
      if (e.translation == T::slide) {
        const int g = e.guide_link ? index_of(e.guide_link) : -1;
        const Eigen::Vector2d guide = g >= 0 ? chord(g) : Eigen::Vector2d(std::cos(e.guide_angle), std::sin(e.guide_angle));
        rows.push_back(along(k, w, normal(guide)));
      }
      if (e.rotation_fixed) {
        rows.push_back(Eigen::RowVectorXd::Zero(3 * cols));
        rows.back()[col[k] + 2] = 1;
      }
    }
  }
  for (const SharedHinge& h : shared) {
    if (h.along_crank) {
      const int c = index_of(ends[h.a.link][h.a.end].guide_link);
      const Eigen::Vector2d e = c >= 0 ? chord(c) : ex;
      rows.push_back(along(h.a.link, h.a.end, e) - along(h.b.link, h.b.end, e));
    } else {
      for (const Eigen::Vector2d& d : {ex, ey}) rows.push_back(along(h.a.link, h.a.end, d) - along(h.b.link, h.b.end, d));
    }
  }
  auto rank = [&] {
    if (rows.empty()) return 0;
    Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), 3 * cols);
    for (std::size_t i = 0; i < rows.size(); ++i) A.row(static_cast<Eigen::Index>(i)) = rows[i];
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    qr.setThreshold(1e-9);
    return static_cast<int>(qr.rank());
  };
  int r = rank();
  std::vector<std::array<std::array<char, 2>, 2>> held(n);  // [end][0: transverse, 1: axial]
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < n; ++k)
      for (int w = 0; w < 2; ++w) {
        if (!candidate[k][w]) continue;
        held[k][w][pass] = 0;
        rows.push_back(along(k, w, pass == 0 ? normal(chord(k)) : chord(k)));
        const int r2 = rank();
        if (r2 > r) r = r2, held[k][w][pass] = 1;
        else rows.pop_back();
      }
  for (int k = 0; k < n; ++k)
    for (int w = 0; w < 2; ++w) {
      HermiteFeEnd& e = ends[k][w];
      if (loads[k][w].empty()) continue;
      if (!candidate[k][w]) {
        if (e.translation != T::fixed) e.hinge_loads = loads[k][w];
        continue;
      }
      const bool transverse = held[k][w][0], axial = held[k][w][1];
      if (axial) continue;  // held (along the chord only has no end frame here: held in both)
      if (transverse) {     // held across its chord, free along it: its own chord is the guide
        e.translation = T::slide;
        e.guide_link = fe(k);
      } else {
        e.translation = T::shared;  // free: its global translations, shared with no one
      }
      e.hinge_loads = loads[k][w];
    }
}

}  // namespace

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
  std::vector<std::array<char, 2>> placed(n, {0, 0});  // on the ground, a slider, or shared with a link
  for (const LinkEnd& g : topology.ground) {
    if (fe(g) && g.link == topology.driven_link && g.end == 0) ends[g.link][0].rotation_fixed = options.crank_clamped;
    if (fe(g)) placed[g.link][g.end] = 1;
  }
  for (const auto& s : topology.slides) {
    if (!fe(s.at)) continue;
    placed[s.at.link][s.at.end] = 1;
    HermiteFeEnd& e = ends[s.at.link][s.at.end];
    e.translation = T::slide;
    e.guide_angle = s.guide_angle;
    e.slide_mass = s.mass;
  }
  // Revolute joints: shared translations between two finite-element ends; held next to a rigid link.
  using Pair = SharedHinge;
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
    placed[a.link][a.end] = placed[b.link][b.end] = 1;
    shared.push_back({a, b, crank_joint});
  }
  if (options.start) free_rigid_ends(elements, options.end_forces, *options.start, shared, placed, ends);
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
