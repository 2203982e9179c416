#include "mechanisms/Linkage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "core/Error.hpp"
#include "elements/ElementRegistry.hpp"

namespace flexlink {

namespace {

Eigen::Vector2d read_xy(const SceneNode& n) {
  const std::vector<SceneNode> xy = n.items();
  if (xy.size() != 2) n.fail(fmt::format("expected [x, y] in metres, found a list of {}", xy.size()));
  return {xy[0].number(), xy[1].number()};
}

std::vector<std::string> read_names(const SceneNode& n, std::size_t want_min, std::size_t want_max, const char* what) {
  std::vector<std::string> out;
  for (const SceneNode& x : n.items()) out.push_back(x.text());
  if (out.size() < want_min || out.size() > want_max)
    n.fail(want_min == want_max ? fmt::format("expected {} {}, found {}", want_min, what, out.size())
                                : fmt::format("expected {} or more {}, found {}", want_min, what, out.size()));
  return out;
}

// The scene node a LinkageSpecError's item names ("joints.B" -> mechanism.joints.B).
SceneNode item_node(const SceneNode& mechanism, const std::string& item) {
  if (item.empty()) return mechanism.has("joints") ? mechanism.at("joints") : mechanism;
  const auto dot = item.find('.');
  if (dot == std::string::npos) return mechanism.has(item) ? mechanism.at(item) : mechanism;
  const std::string group = item.substr(0, dot), key = item.substr(dot + 1);
  if (!mechanism.has(group)) return mechanism;
  const SceneNode g = mechanism.at(group);
  return g.has(key) ? g.at(key) : g;
}

// The linkage of a `type: linkage` map: the solver's spec, and per link (binary body, in the
// spec's body order) the element data of parse_link.
struct LinkageScene {
  LinkageSpec spec;
  std::vector<LinkSpec> links;  // the binary links, in body order
};

LinkageScene read_scene(const SceneNode& node, const std::string& form) {
  node.allow({"type", "material", "section", "points", "links", "blocks", "joints", "driven_joint", "drive", "loads",
              "springs"});
  LinkageScene out;
  LinkageSpec& spec = out.spec;
  std::map<std::string, Eigen::Vector2d> at;
  const SceneNode points = node.at("points");
  points.allow(points.keys());  // refuses a name given twice
  for (const std::string& name : points.keys()) {
    const Eigen::Vector2d p = read_xy(points.at(name));
    spec.points.push_back({name, p});
    at[name] = p;
  }
  const SceneNode links = node.at("links");
  links.allow(links.keys());
  for (const std::string& name : links.keys()) {
    const SceneNode l = links.at(name);
    if (!l.is_map()) l.fail("expected a map with the link's points");
    const std::vector<std::string> pts = read_names(l.at("points"), 2, 1000, "point names");
    LinkageBody b;
    b.name = name;
    b.points = pts;
    if (pts.size() == 2) {
      const LinkSpec ls = parse_link(node, name, form, {"points"});
      b.kind = LinkageBodyKind::link;
      b.length = ls.length;
      b.flexible = !ls.rigid;
      out.links.push_back(ls);
    } else {
      // A rigid body: mass, centroid as drawn (default: the mean of its points), own inertia.
      l.allow({"points", "mass", "centroid", "inertia"});
      b.kind = LinkageBodyKind::body;
      for (const auto& p : pts)
        if (!at.count(p)) l.at("points").fail("unknown point '" + p + "'");
      const Eigen::Vector2d o = at[pts[0]], x = at[pts[1]] - o;
      if (!(x.norm() > 0)) l.at("points").fail("its first two points coincide: they define its frame");
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (const auto& p : pts) c += at[p] / static_cast<double>(pts.size());
      if (auto cn = l.find("centroid")) c = read_xy(*cn);
      const double phi = std::atan2(x.y(), x.x());
      const Eigen::Vector2d d = c - o;
      const Eigen::Vector2d local(std::cos(phi) * d.x() + std::sin(phi) * d.y(), -std::sin(phi) * d.x() + std::cos(phi) * d.y());
      b.mass = l.at("mass").non_negative();
      b.first_moment = b.mass * local;
      b.second_moment = l.non_negative("inertia", 0.0) + b.mass * local.squaredNorm();
    }
    spec.bodies.push_back(b);
  }
  if (auto blocks = node.find("blocks")) {
    blocks->allow(blocks->keys());
    for (const std::string& name : blocks->keys()) {
      const SceneNode k = blocks->at(name);
      k.allow({"at", "mass"});
      LinkageBody b;
      b.name = name;
      b.kind = LinkageBodyKind::block;
      b.points = {k.at("at").text()};
      b.mass = k.at("mass").non_negative();
      spec.bodies.push_back(b);
    }
  }
  const SceneNode joints = node.at("joints");
  joints.allow(joints.keys());
  for (const std::string& name : joints.keys()) {
    const SceneNode j = joints.at(name);
    LinkageJoint jt;
    jt.name = name;
    const std::string type = j.at("type").choice({"revolute", "prismatic"});
    const std::vector<std::string> pair = read_names(j.at("links"), 2, 2, "link names ([first, second])");
    jt.first = pair[0], jt.second = pair[1];
    if (type == "revolute") {
      j.allow({"type", "links", "at"});
      jt.kind = LinkageJointKind::revolute;
      jt.point = j.has("at") ? j.at("at").text() : name;
      if (!at.count(jt.point)) (j.has("at") ? j.at("at") : j).fail("unknown point '" + jt.point + "': name a point with 'at'");
    } else {
      j.allow({"type", "links", "line"});
      jt.kind = LinkageJointKind::prismatic;
      if (jt.first == "ground") {
        const SceneNode line = j.at("line");
        const std::vector<std::string> ends = read_names(line, 2, 2, "point names ([from, to])");
        for (const auto& p : ends)
          if (!at.count(p)) line.fail("unknown point '" + p + "'");
        jt.guide_from = ends[0], jt.guide_to = ends[1];
      } else if (j.has("line")) {
        j.at("line").fail("a block sliding on a link follows the link's chord: 'line' is for a guide on ground");
      }
    }
    spec.joints.push_back(jt);
  }
  spec.driven_joint = node.at("driven_joint").text();
  return out;
}

}  // namespace

MechanismParts read_linkage(const SceneNode& node, const std::string& form) {
  LinkageScene scene = read_scene(node, form);
  MechanismParts parts;
  for (const LinkSpec& l : scene.links) parts.elements.push_back(make_link_element(l, form));
  auto drive = make_drive_law(node.at("drive"));
  std::unique_ptr<Linkage> linkage;
  try {
    linkage = std::make_unique<Linkage>(std::move(scene.spec), link_inertias(parts.elements), std::move(drive));
  } catch (const LinkageSpecError& e) {
    item_node(node, e.item()).fail(e.what());
  } catch (const KinematicsError& e) {
    node.fail(e.what());
  }
  if (form == "hermite_fe")
    for (const auto& [item, message] : linkage->finite_element_problems()) item_node(node, item).fail(message);
  parts.mechanism = std::move(linkage);
  return parts;
}

namespace {

// Mirrors the drawn guess of point `name` across the line through the far ends of the two links
// that meet there (the other branch of their dyad).
void flip_point(LinkageSpec& spec, const std::string& name) {
  const std::string where = "--flip " + printable(name);
  auto at = [&](const std::string& p) -> Eigen::Vector2d& {
    for (LinkagePoint& q : spec.points)
      if (q.name == p) return q.at;
    throw InputError(where, "no point of that name in mechanism.points");
  };
  Eigen::Vector2d& p = at(name);
  std::vector<std::string> far;
  for (const LinkageBody& b : spec.bodies) {
    if (std::find(b.points.begin(), b.points.end(), name) == b.points.end()) continue;
    if (b.kind != LinkageBodyKind::link)
      throw InputError(where, fmt::format("the point is on the {} '{}': only a point that joins exactly two links "
                                          "(a dyad) can be flipped; move its drawing to the other side instead",
                                          b.kind == LinkageBodyKind::block ? "block" : "rigid body", b.name));
    far.push_back(b.points[0] == name ? b.points[1] : b.points[0]);
  }
  if (far.size() != 2)
    throw InputError(where, fmt::format("the point joins {} links: only a point that joins exactly two links (a dyad) "
                                        "can be flipped",
                                        far.size()));
  const Eigen::Vector2d x = at(far[0]), y = at(far[1]);
  if (!((y - x).norm() > 0))
    throw InputError(where, fmt::format("the far ends '{}' and '{}' of its links coincide in the drawing: no line to "
                                        "mirror across", far[0], far[1]));
  const Eigen::Vector2d u = (y - x).normalized(), v = p - x;
  p = x + 2 * v.dot(u) * u - v;
}

}  // namespace

LinkageAssembly assemble_linkage(const SceneNode& node, const std::string& form, std::optional<double> theta,
                                 const std::vector<std::string>& flip) {
  LinkageScene scene = read_scene(node, form);
  for (const std::string& name : flip) flip_point(scene.spec, name);
  const auto drive = make_drive_law(node.at("drive"));
  DriveValue start = drive->at(0.0);
  if (theta) start = DriveValue{0.0, *theta, 0.0, 0.0};
  std::unique_ptr<LinkageKinematics> kin;
  try {
    kin = std::make_unique<LinkageKinematics>(scene.spec, start, 0.0);
  } catch (const LinkageSpecError& e) {
    item_node(node, e.item()).fail(e.what());
  } catch (const KinematicsError& e) {
    node.fail(e.what());
  }
  LinkageAssembly out;
  out.theta = start.theta;
  out.driven_joint = scene.spec.driven_joint;
  out.points = kin->points_at(kin->pose(start, 0.0));
  out.shifts = kin->drawing_shifts();
  out.longest = kin->longest_member();
  return out;
}

std::unique_ptr<LinkageKinematics> unassembled_linkage(const SceneNode& node, const std::string& form) {
  LinkageScene scene = read_scene(node, form);
  try {
    return std::make_unique<LinkageKinematics>(std::move(scene.spec), LinkageKinematics::Unassembled{});
  } catch (const LinkageSpecError& e) {
    item_node(node, e.item()).fail(e.what());
  }
}

std::vector<PointShift> moved_points(const LinkageKinematics& kin, double fraction) {
  std::vector<PointShift> out;
  const double limit = fraction * kin.longest_member();
  for (const PointShift& s : kin.drawing_shifts())
    if (s.distance > limit) out.push_back(s);
  std::stable_sort(out.begin(), out.end(), [](const PointShift& a, const PointShift& b) { return a.distance > b.distance; });
  return out;
}

namespace {
std::vector<int> link_bodies(const LinkageSpec& spec) {
  std::vector<int> out;
  for (std::size_t i = 0; i < spec.bodies.size(); ++i)
    if (spec.bodies[i].kind == LinkageBodyKind::link) out.push_back(static_cast<int>(i));
  return out;
}
}  // namespace

Linkage::Linkage(LinkageSpec spec, std::vector<LinkInertia> links, std::unique_ptr<DriveLaw> drive)
    : Mechanism(std::move(links), std::move(drive)), link_body_(link_bodies(spec)) {
  if (static_cast<int>(link_body_.size()) != link_count())
    throw LinkageSpecError("", fmt::format("{} link inertias for {} links", link_count(), link_body_.size()));
  for (int k = 0; k < link_count(); ++k) {
    LinkageBody& b = spec.bodies[link_body_[k]];
    b.mass = link(k).mass;
    b.first_moment = Eigen::Vector2d(link(k).first_moment, 0.0);
    b.second_moment = link(k).second_moment;
  }
  kin_ = std::make_unique<LinkageKinematics>(std::move(spec), drive_->at(0.0), 0.0);
  const LinkageSpec& s = kin_->spec();
  for (std::size_t j = 0; j < s.joints.size(); ++j)
    if (s.joints[j].name == s.driven_joint) drive_joint_ = static_cast<int>(j);
  start_joints_.resize(link_count());
  slot_joints_.resize(link_count());
  for (int k = 0; k < link_count(); ++k) {
    const LinkageBody& b = s.bodies[link_body_[k]];
    for (std::size_t j = 0; j < s.joints.size(); ++j) {  // in joint order, as the sums were taken
      const LinkageJoint& jt = s.joints[j];
      if (jt.kind == LinkageJointKind::revolute && jt.point == b.points[0]) {
        if (jt.second == b.name) start_joints_[k].emplace_back(static_cast<int>(j), 1.0);
        if (jt.first == b.name) start_joints_[k].emplace_back(static_cast<int>(j), -1.0);
      }
      if (jt.kind == LinkageJointKind::prismatic && jt.first == b.name)
        slot_joints_[k].emplace_back(static_cast<int>(j), kin_->body_index(jt.second));
    }
  }
}

std::string Linkage::describe() const {
  const LinkageSpec& s = kin_->spec();
  int links = 0, bodies = 0, blocks = 0;
  for (const auto& b : s.bodies) (b.kind == LinkageBodyKind::link ? links : b.kind == LinkageBodyKind::body ? bodies : blocks)++;
  return fmt::format("linkage, {} links, {} rigid bodies, {} blocks, {} joints, {} loop{}, mobility {}, driven joint {}, drive {}",
                     links, bodies, blocks, s.joints.size(), kin_->loop_count(), kin_->loop_count() == 1 ? "" : "s",
                     kin_->mobility(), s.driven_joint, drive_->describe());
}

std::vector<std::string> Linkage::hinge_names() const {
  std::vector<std::string> out;
  for (const auto& j : kin_->spec().joints) out.push_back(j.name);
  return out;
}

double Linkage::toggle_measure(const DriveValue& d) const { return kin_->toggle_measure(kin_->pose(d, d.t)); }

LoadBodies Linkage::load_bodies() const {
  const LinkageSpec& s = kin_->spec();
  LoadBodies out;
  std::vector<int> element(s.bodies.size(), -1);
  for (int k = 0; k < link_count(); ++k) element[link_body_[k]] = k;
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    const LinkageBody& b = s.bodies[i];
    LoadBodies::Body lb{b.name, element[i], b.kind == LinkageBodyKind::link ? b.length : 0.0,
                        b.kind != LinkageBodyKind::block};
    if (b.kind == LinkageBodyKind::block)  // its forces reach the first link that ends at its point
      for (int k = 0; k < link_count() && lb.carrier_link < 0; ++k) {
        const LinkageBody& l = s.bodies[link_body_[k]];
        if (l.points[0] == b.points[0]) lb.carrier_link = k, lb.carrier_station = 0.0;
        if (l.points[1] == b.points[0]) lb.carrier_link = k, lb.carrier_station = l.length;
      }
    out.bodies.push_back(lb);
  }
  // A named point on the first body (in the scene's order: links and rigid bodies, then blocks) that
  // has it; a point of no body is on the ground (a guide's point). A block is a point by its name.
  for (const LinkagePoint& p : s.points) {
    LoadPoint lp{-1, p.at};
    for (std::size_t i = 0; i < s.bodies.size() && lp.body < 0; ++i)
      for (const std::string& name : s.bodies[i].points)
        if (name == p.name) lp = {static_cast<int>(i), kin_->local_point(static_cast<int>(i), name)};
    out.points.emplace_back(p.name, lp);
  }
  for (std::size_t i = 0; i < s.bodies.size(); ++i)
    if (s.bodies[i].kind == LinkageBodyKind::block) out.points.emplace_back(s.bodies[i].name, LoadPoint{static_cast<int>(i), {0.0, 0.0}});
  return out;
}

void Linkage::evaluate(const DriveValue& d, RigidState& out) const {
  const LinkageSpec& s = kin_->spec();
  const double t = d.t;
  begin_state(d, out, static_cast<int>(s.joints.size()));
  const LinkagePose pose = kin_->pose(d, t);
  const int bodies = kin_->body_count();
  out.body.resize(bodies);
  for (int i = 0; i < bodies; ++i)
    out.body[i] = {pose.q[3 * i + 2], pose.qd[3 * i + 2], pose.q.segment<2>(3 * i), pose.qd.segment<2>(3 * i)};
  const LinkageJoint& dj = s.joints[drive_joint_];
  // The torque on the input link: the driven joint's second body, or its first when the joint
  // lists ground second (theta = -phi_first; r.drive_torque is then the ground's).
  const double input = dj.second == "ground" ? -1.0 : 1.0;
  Eigen::VectorXd applied;
  if (evaluate_loads(out)) {  // the loads as generalized forces, and the drive torque's parts
    AppliedLoads& a = out.applied;
    Eigen::VectorXd L(3 * bodies), S(3 * bodies);
    for (int i = 0; i < bodies; ++i) {
      L.segment<3>(3 * i) << a.loads[i].force, a.loads[i].moment;
      S.segment<3>(3 * i) << a.springs[i].force, a.springs[i].moment;
    }
    a.torque_loads = input * kin_->drive_torque_of(pose, L);
    a.torque_springs = input * kin_->drive_torque_of(pose, S);
    a.torque_inertia = input * kin_->reactions(pose, gravity()).drive_torque;
    applied = L + S;
  }
  const LinkageReactions r = kin_->reactions(pose, gravity(), applied.size() ? &applied : nullptr);
  out.drive_torque = input * r.drive_torque;
  out.hinge_force = r.joint;
  for (int k = 0; k < link_count(); ++k) {
    const int bi = link_body_[k];
    const LinkageBody& b = s.bodies[bi];
    LinkMotion& m = out.motion[k];
    m.theta = pose.q[3 * bi + 2], m.omega = pose.qd[3 * bi + 2], m.alpha = pose.qdd[3 * bi + 2];
    m.origin = pose.q.segment<2>(3 * bi);
    m.origin_acc = pose.qdd.segment<2>(3 * bi);
    m.gravity = gravity();
    const Eigen::Vector2d ex(std::cos(m.theta), std::sin(m.theta)), ey(-ex.y(), ex.x());
    LinkCoupling c;
    // Joint forces on the link at its start point.
    Eigen::Vector2d start = Eigen::Vector2d::Zero();
    for (const auto& [j, sign] : start_joints_[k]) {
      if (sign > 0) start += r.joint[j];
      else start -= r.joint[j];
    }
    for (const auto& [j, blk] : slot_joints_[k]) {
      // The block bears on the link: minus the force on the block by its guide, at its station.
      const double station = ex.dot(pose.q.segment<2>(3 * blk) - m.origin);
      if (!(station >= 0 && station <= b.length))
        throw KinematicsError(fmt::format(
            "the block '{}' leaves the link '{}' at crank angle {:.6g} deg (t = {:.6g} s): station {:.6g} m, "
            "the link is {:.6g} m long",
            s.joints[j].second, b.name, d.theta * 180 / std::numbers::pi, t, station, b.length));
      c.point_force = -r.joint[j].dot(ey);
      c.point_station = station;
    }
    c.axial_start = start.dot(ex);
    // The drive torque enters the start of the driven link: M(0) = -T (-(-T) on its frame member).
    if (dj.point == b.points[0]) {
      if (dj.second == b.name) c.start_moment = -r.drive_torque;
      if (dj.first == b.name) c.start_moment = r.drive_torque;
    }
    out.coupling[k] = c;
  }
  couple_loads(out);
}

namespace {

// A block's guide: the ground prismatic joint it slides on (-1: none), or a link's slot (-2).
int block_guide(const LinkageSpec& s, const std::string& block) {
  int guide = -1;
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    const LinkageJoint& jt = s.joints[j];
    if (jt.kind != LinkageJointKind::prismatic || jt.second != block) continue;
    guide = jt.first == "ground" ? static_cast<int>(j) : -2;
  }
  return guide;
}

const LinkageBody* body_named(const LinkageSpec& s, const std::string& name) {
  for (const LinkageBody& b : s.bodies)
    if (b.name == name) return &b;
  return nullptr;  // the ground
}

}  // namespace

MechanismTopology Linkage::topology() const {
  const LinkageSpec& s = kin_->spec();
  std::map<std::string, int> element;  // link body name -> element index
  for (int k = 0; k < link_count(); ++k) element[s.bodies[link_body_[k]].name] = k;
  auto end_at = [&](int k, const std::string& point) {
    return LinkEnd{k, s.bodies[link_body_[k]].points[0] == point ? 0 : 1};
  };
  std::map<std::string, Eigen::Vector2d> at;
  for (const LinkagePoint& p : s.points) at[p.name] = p.at;
  MechanismTopology t;
  t.driven_link = -1;
  for (const LinkageJoint& jt : s.joints) {
    if (jt.kind != LinkageJointKind::revolute) continue;
    const auto a = element.find(jt.first), b = element.find(jt.second);
    const bool la = a != element.end(), lb = b != element.end();
    if (la && lb) {
      t.revolute.push_back({end_at(a->second, jt.point), end_at(b->second, jt.point)});
      t.revolute_names.push_back(jt.name);
    } else if (la || lb) {
      const int k = la ? a->second : b->second;
      const std::string& other = la ? jt.second : jt.first;
      const LinkageBody* ob = body_named(s, other);
      if (!ob) {
        t.ground.push_back(end_at(k, jt.point));
        if (jt.name == s.driven_joint && end_at(k, jt.point).end == 0) t.driven_link = k;
      } else if (ob->kind == LinkageBodyKind::block) {
        const int g = block_guide(s, other);
        if (g >= 0) {
          const LinkageJoint& guide = s.joints[g];
          const Eigen::Vector2d d = at[guide.guide_to] - at[guide.guide_from];
          t.slides.push_back({end_at(k, jt.point), std::atan2(d.y(), d.x()), ob->mass, jt.name});
        }
      }
    }
  }
  return t;
}

std::vector<int> Linkage::slotted_links() const {
  const LinkageSpec& s = kin_->spec();
  std::vector<int> out;
  for (const LinkageJoint& jt : s.joints)
    if (jt.kind == LinkageJointKind::prismatic)
      for (int k = 0; k < link_count(); ++k)
        if (s.bodies[link_body_[k]].name == jt.first) out.push_back(k);
  return out;
}

std::vector<std::pair<std::string, std::string>> Linkage::finite_element_problems() const {
  const LinkageSpec& s = kin_->spec();
  std::vector<std::pair<std::string, std::string>> out;
  auto flexible_link = [&](const std::string& name) {
    const LinkageBody* b = body_named(s, name);
    return b && b->kind == LinkageBodyKind::link && b->flexible;
  };
  for (const LinkageJoint& jt : s.joints) {
    if (jt.name != s.driven_joint || jt.kind != LinkageJointKind::revolute) continue;
    for (const std::string* m : {&jt.first, &jt.second}) {
      if (!flexible_link(*m)) continue;
      const std::string& other = m == &jt.first ? jt.second : jt.first;
      if (other != "ground" || body_named(s, *m)->points[0] != jt.point)
        out.push_back({"joints." + jt.name,
                       fmt::format("element hermite_fe: the driven joint on the flexible link '{}' must be its ground "
                                   "pivot and its first point (the crank's root, clamped or pinned to the shaft)",
                                   *m)});
    }
  }
  for (const LinkageBody& b : s.bodies) {
    if (b.kind != LinkageBodyKind::block) continue;
    std::vector<std::string> links;
    for (const LinkageJoint& jt : s.joints)
      if (jt.kind == LinkageJointKind::revolute && (jt.first == b.name || jt.second == b.name))
        if (const std::string& o = jt.first == b.name ? jt.second : jt.first; flexible_link(o)) links.push_back(o);
    if (links.empty()) continue;
    const int g = block_guide(s, b.name);
    if (g >= 0 && links.size() > 1)
      out.push_back({"blocks." + b.name,
                     fmt::format("element hermite_fe: the block '{}' on a ground guide joins {} flexible links; a "
                                 "sliding hinge is modelled on one link end only",
                                 b.name, links.size())});
    if (g == -1)
      out.push_back({"blocks." + b.name,
                     fmt::format("element hermite_fe: the block '{}' joins the flexible link '{}' without a guide; "
                                 "a point mass on a link's end is not modelled by the finite-element links",
                                 b.name, links[0])});
  }
  return out;
}

}  // namespace flexlink
