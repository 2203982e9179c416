#include "loads/LoadSet.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/Error.hpp"
#include "core/Geometry.hpp"

namespace flexlink {

namespace {

std::vector<double> read_list(const SceneNode& n, const char* what) {
  if (!n.is_sequence()) n.fail(fmt::format("expected a list of {}", what));
  std::vector<double> out;
  for (const SceneNode& x : n.items()) out.push_back(x.number());
  return out;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t k = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - x.begin(), 1, static_cast<std::ptrdiff_t>(x.size()) - 1));
  const double w = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + w * (y[k] - y[k - 1]);
}

}  // namespace

LoadFunction LoadFunction::read(const SceneNode& n) {
  LoadFunction f;
  f.node = n;
  if (!n.is_map()) {
    f.value_ = n.number();
    return f;
  }
  n.allow({"angle_deg", "time", "values"});
  const bool angle = n.has("angle_deg");
  if (angle == n.has("time"))
    n.fail("a table gives either angle_deg (crank angle, deg) or time (s), with values");
  const SceneNode xs = n.at(angle ? "angle_deg" : "time");
  f.kind_ = angle ? Kind::angle : Kind::time;
  f.x_ = read_list(xs, angle ? "crank angles (deg)" : "times (s)");
  f.y_ = read_list(n.at("values"), "values");
  if (f.x_.size() < 2) xs.fail(fmt::format("a table needs at least 2 rows, found {}", f.x_.size()));
  if (f.y_.size() != f.x_.size())
    n.at("values").fail(fmt::format("{} values for {} {}", f.y_.size(), f.x_.size(), angle ? "angles" : "times"));
  for (std::size_t i = 1; i < f.x_.size(); ++i)
    if (!(f.x_[i] > f.x_[i - 1]))
      xs.items()[i].fail(fmt::format("the {} must increase: {:g} follows {:g}", angle ? "angles" : "times", f.x_[i],
                                     f.x_[i - 1]));
  if (angle) {
    const double span = f.x_.back() - f.x_.front();
    if (span > 360) xs.fail(fmt::format("the angles span {:g} deg; a table over the crank angle repeats every 360 deg", span));
    if (span == 360 && f.y_.back() != f.y_.front())
      n.at("values").fail(fmt::format("the first and last angles are the same crank position ({:g} and {:g} deg) but "
                                      "the values differ ({:g} and {:g})",
                                      f.x_.front(), f.x_.back(), f.y_.front(), f.y_.back()));
  }
  return f;
}

double LoadFunction::at(double theta, double t) const {
  switch (kind_) {
    case Kind::constant:
      return value_;
    case Kind::time:
      if (t <= x_.front()) return y_.front();
      if (t >= x_.back()) return y_.back();
      return interpolate(x_, y_, t);
    case Kind::angle: {
      const double x0 = x_.front();
      double u = std::fmod(theta * 180.0 / std::numbers::pi - x0, 360.0);
      if (u < 0) u += 360.0;
      const double a = x0 + u;
      if (a <= x_.back()) return interpolate(x_, y_, a);
      // Between the last row and the first one a turn later.
      const double w = (a - x_.back()) / (x0 + 360.0 - x_.back());
      return y_.back() + w * (y_.front() - y_.back());
    }
  }
  return value_;
}

LoadSet::LoadSet(LoadBodies bodies, std::vector<ProcessLoad> loads, std::vector<SpringDamper> springs)
    : bodies_(std::move(bodies)), loads_(std::move(loads)), springs_(std::move(springs)) {
  for (const auto& b : bodies_.bodies) link_count_ = std::max(link_count_, b.link + 1);
}

const LoadFunction* LoadSet::time_function() const {
  for (const ProcessLoad& l : loads_)
    for (const LoadFunction* f : {&l.x, &l.y, &l.moment})
      if (f->kind() == LoadFunction::Kind::time) return f;
  return nullptr;
}

Eigen::Vector2d LoadSet::position(const LoadPoint& p, const std::vector<BodyMotion>& motion) {
  if (p.body < 0) return p.local;
  const BodyMotion& m = motion[p.body];
  return m.origin + rotation(m.theta) * p.local;
}

Eigen::Vector2d LoadSet::velocity(const LoadPoint& p, const std::vector<BodyMotion>& motion) {
  if (p.body < 0) return Eigen::Vector2d::Zero();
  const BodyMotion& m = motion[p.body];
  return m.velocity + m.omega * perp(rotation(m.theta) * p.local);
}

void LoadSet::evaluate(const std::vector<BodyMotion>& motion, double theta, double t, AppliedLoads& out) const {
  const std::size_t n = bodies_.bodies.size();
  out.loads.assign(n, BodyLoad{});
  out.springs.assign(n, BodyLoad{});
  out.stations.clear();
  out.link_torque.assign(static_cast<std::size_t>(link_count_), 0.0);
  out.spring_length.resize(springs_.size());
  out.spring_rate.resize(springs_.size());
  out.spring_tension.resize(springs_.size());
  out.spring_energy = 0;
  out.load_values.clear();
  // A force F at point p: on the body through its origin with the moment (R p) x F.
  auto force_at = [&](const LoadPoint& p, const Eigen::Vector2d& F, std::vector<BodyLoad>& into) {
    if (p.body < 0) return;  // on the ground: no work, no reaction of the mechanism
    const BodyMotion& m = motion[p.body];
    const Eigen::Vector2d arm = rotation(m.theta) * p.local;
    into[p.body].force += F;
    into[p.body].moment += cross(arm, F);
    const LoadBodies::Body& b = bodies_.bodies[p.body];
    if (b.link >= 0) out.stations.push_back({b.link, p.local.x(), F});
    if (b.carrier_link >= 0) out.stations.push_back({b.carrier_link, b.carrier_station, F, true});
  };
  for (const ProcessLoad& l : loads_) {
    if (l.torque) {
      const double tau = l.moment.at(theta, t);
      out.loads[l.at.body].moment += tau;
      const int link = bodies_.bodies[l.at.body].link;
      if (link >= 0) out.link_torque[link] += tau;
      out.load_values.push_back(tau);
      continue;
    }
    Eigen::Vector2d F(l.x.at(theta, t), l.y.at(theta, t));
    if (l.body_frame) F = rotation(motion[l.at.body].theta) * F;
    out.load_values.push_back(F.x()), out.load_values.push_back(F.y());
    force_at(l.at, F, out.loads);
  }
  for (std::size_t s = 0; s < springs_.size(); ++s) {
    const SpringDamper& sp = springs_[s];
    const Eigen::Vector2d d = position(sp.b, motion) - position(sp.a, motion);
    const double l = d.norm();
    if (!(l > 0))
      throw KinematicsError(fmt::format("the spring '{}' has length 0 at crank angle {:.6g} deg (t = {:.6g} s): its "
                                        "force has no direction",
                                        sp.name, theta * 180 / std::numbers::pi, t));
    const Eigen::Vector2d e = d / l;
    const double rate = e.dot(velocity(sp.b, motion) - velocity(sp.a, motion));
    const double stretch = l - sp.free_length;
    const double tension = sp.stiffness * stretch + sp.preload + sp.damping * rate;
    out.spring_length[s] = l;
    out.spring_rate[s] = rate;
    out.spring_tension[s] = tension;
    out.spring_energy += 0.5 * sp.stiffness * stretch * stretch + sp.preload * stretch;
    force_at(sp.a, tension * e, out.springs);   // tension pulls a towards b
    force_at(sp.b, -tension * e, out.springs);  // and b towards a
  }
}

namespace {

LoadPoint read_point(const SceneNode& n, const LoadBodies& bodies, bool ground_ok) {
  std::vector<std::string> names;
  for (const auto& [name, p] : bodies.points) names.push_back(name);
  if (!n.is_map()) {
    const std::string name = n.text();
    for (const auto& [pn, p] : bodies.points) {
      if (pn != name) continue;
      if (p.body < 0 && !ground_ok)
        n.fail("the point '" + name + "' is on the ground: a force there does no work on the mechanism");
      return p;
    }
    std::string msg = "no point named '" + name + "'";
    const std::string near = closest_match(name, names);
    msg += near.empty() ? fmt::format(" (points: {})", fmt::join(names, ", ")) : " (did you mean '" + near + "'?)";
    n.fail(msg);
  }
  if (n.has("ground")) {
    n.allow({"ground"});
    if (!ground_ok) n.at("ground").fail("a force on the ground does no work on the mechanism: give a point of a link");
    const std::vector<SceneNode> xy = n.at("ground").items();
    if (xy.size() != 2) n.at("ground").fail(fmt::format("expected [x, y] in metres, found a list of {}", xy.size()));
    return {-1, Eigen::Vector2d(xy[0].number(), xy[1].number())};
  }
  n.allow({"link", "at"});
  const SceneNode ln = n.at("link");
  const std::string link = ln.text();
  std::vector<std::string> links;
  for (std::size_t b = 0; b < bodies.bodies.size(); ++b) {
    if (bodies.bodies[b].link < 0) continue;
    links.push_back(bodies.bodies[b].name);
    if (bodies.bodies[b].name != link) continue;
    const SceneNode at = n.at("at");
    const double s = at.number();
    const double L = bodies.bodies[b].length;
    if (!(s >= 0 && s <= L))
      at.fail(fmt::format("the station {:g} m is off the link '{}': it runs from 0 to {:g} m (its start hinge to its "
                          "far hinge)",
                          s, link, L));
    return {static_cast<int>(b), Eigen::Vector2d(s, 0.0)};
  }
  const std::string near = closest_match(link, links);
  ln.fail("no link named '" + link + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
}

}  // namespace

std::shared_ptr<const LoadSet> read_load_set(const SceneNode& mechanism, const LoadBodies& bodies,
                                             const std::vector<BodyMotion>& start) {
  std::vector<ProcessLoad> loads;
  std::vector<SpringDamper> springs;
  if (auto ln = mechanism.find("loads")) {
    if (!ln->is_map()) ln->fail("expected a map of named loads, each with 'at' and 'force', or 'link' and 'torque'");
    ln->allow(ln->keys());  // refuses a name given twice
    for (const std::string& name : ln->keys()) {
      const SceneNode n = ln->at(name);
      if (!n.is_map()) n.fail("expected a map: {at: point, force: [Fx, Fy]} or {link: name, torque: T}");
      ProcessLoad l;
      l.name = name;
      if (n.has("torque")) {
        n.allow({"link", "torque"});
        const SceneNode on = n.at("link");
        const std::string target = on.text();
        int found = -1;
        std::vector<std::string> names;
        for (std::size_t b = 0; b < bodies.bodies.size(); ++b) {
          if (!bodies.bodies[b].turns) continue;  // sliders and blocks: a torque needs a link or a rigid body
          names.push_back(bodies.bodies[b].name);
          if (bodies.bodies[b].name == target) found = static_cast<int>(b);
        }
        if (found < 0) {
          const std::string near = closest_match(target, names);
          on.fail("no link named '" + target + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                  ": a torque acts on a link or a rigid body");
        }
        l.torque = true;
        l.at.body = found;
        l.moment = LoadFunction::read(n.at("torque"));
      } else {
        n.allow({"at", "force", "frame"});
        l.at = read_point(n.at("at"), bodies, false);
        const SceneNode f = n.at("force");
        const std::vector<SceneNode> xy = f.is_sequence() ? f.items() : std::vector<SceneNode>{};
        if (xy.size() != 2) f.fail("expected [Fx, Fy] in N, each a number or a table {angle_deg | time, values}");
        l.x = LoadFunction::read(xy[0]);
        l.y = LoadFunction::read(xy[1]);
        l.body_frame = n.choice("frame", "global", {"global", "link"}) == "link";
      }
      loads.push_back(std::move(l));
    }
  }
  if (auto sn = mechanism.find("springs")) {
    if (!sn->is_map()) sn->fail("expected a map of named springs, each with 'between' and 'stiffness'");
    sn->allow(sn->keys());
    for (const std::string& name : sn->keys()) {
      const SceneNode n = sn->at(name);
      if (!n.is_map()) n.fail("expected a map: {between: [point, point], stiffness: k, ...}");
      n.allow({"between", "stiffness", "free_length", "preload", "damping"});
      SpringDamper s;
      s.name = name;
      const SceneNode between = n.at("between");
      const std::vector<SceneNode> ends = between.is_sequence() ? between.items() : std::vector<SceneNode>{};
      if (ends.size() != 2) between.fail("expected two points [a, b]: point names, {link: name, at: m} or {ground: [x, y]}");
      s.a = read_point(ends[0], bodies, true);
      s.b = read_point(ends[1], bodies, true);
      if (s.a.body < 0 && s.b.body < 0) between.fail("both ends on the ground: the spring does not act on the mechanism");
      s.stiffness = n.at("stiffness").non_negative();
      s.damping = n.non_negative("damping", 0.0);
      s.preload = n.number("preload", 0.0);
      const double l0 = (LoadSet::position(s.b, start) - LoadSet::position(s.a, start)).norm();
      if (n.has("free_length")) {
        s.free_length = n.at("free_length").non_negative();
      } else {
        s.free_length = l0;  // unstretched at the start, unless a preload says otherwise
      }
      if (!(l0 > 0)) between.fail("the two points coincide at the start: the spring's force has no direction");
      springs.push_back(std::move(s));
    }
  }
  if (loads.empty() && springs.empty()) return nullptr;
  return std::make_shared<const LoadSet>(bodies, std::move(loads), std::move(springs));
}

std::optional<SceneNode> time_table(const SceneNode& mechanism) {
  const auto ln = mechanism.is_map() ? mechanism.find("loads") : std::nullopt;
  if (!ln || !ln->is_map()) return std::nullopt;
  for (const std::string& name : ln->keys()) {
    const SceneNode n = ln->at(name);
    if (!n.is_map()) continue;
    std::vector<SceneNode> values;
    if (auto t = n.find("torque")) values.push_back(*t);
    if (auto f = n.find("force"); f && f->is_sequence())
      for (const SceneNode& c : f->items()) values.push_back(c);
    for (const SceneNode& v : values)
      if (v.is_map() && v.has("time")) return v.at("time");
  }
  return std::nullopt;
}

}  // namespace flexlink
