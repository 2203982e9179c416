#include "mechanisms/SliderCrank.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/Error.hpp"
#include "core/Geometry.hpp"
#include "core/Scene.hpp"
#include "elements/ElementRegistry.hpp"

namespace flexlink {

SliderCrank::SliderCrank(const SliderCrankGeometry& g, std::vector<LinkInertia> links,
                         std::unique_ptr<DriveLaw> drive)
    : Mechanism(std::move(links), std::move(drive)), crank_(g.crank), dyad_(g.rod, g.offset, g.side),
      slider_mass_(g.slider_mass) {
  if (link_count() != 2) throw Error("slider_crank: needs 2 links (crank, rod)");
}

MechanismParts read_slider_crank(const SceneNode& node, const std::string& form) {
  node.allow({"type", "offset", "branch", "material", "section", "links", "slider", "drive", "loads", "springs"});
  node.at("links").allow({"crank", "rod"});
  SliderCrankGeometry g;
  g.rod = parse_link(node, "rod", form).length;
  g.side = node.choice("branch", "right", {"right", "left"}) == "right" ? 1 : -1;
  g.offset = node.number("offset", 0.0);
  g.crank = parse_link(node, "crank", form).length;
  MechanismParts parts;
  parts.elements.push_back(make_link_element(parse_link(node, "crank", form), form));
  parts.elements.push_back(make_link_element(parse_link(node, "rod", form), form));
  const SceneNode slider = node.at("slider");
  slider.allow({"mass"});
  g.slider_mass = slider.at("mass").non_negative();
  auto drive = make_drive_law(node.at("drive"));
  parts.mechanism = std::make_unique<SliderCrank>(g, link_inertias(parts.elements), std::move(drive));
  return parts;
}

std::string SliderCrank::describe() const {
  const double r = crank_, l = dyad_.rod_length(), e = std::abs(dyad_.offset());
  const char* turns = r + e < l ? "full-turning crank" : "crank cannot turn fully";
  return fmt::format("slider_crank, {} (crank {:.6g} m, rod {:.6g} m, offset {:.6g} m, slider {:.6g} kg), slider {} of the crank, drive {}",
                     turns, r, l, dyad_.offset(), slider_mass_, dyad_.side() > 0 ? "right" : "left", drive_->describe());
}

SliderCrankKinematics SliderCrank::kinematics(double th, double w, double a, double t) const {
  SliderCrankKinematics k{};
  const Eigen::Vector2d e1 = unit(th), n1(-e1.y(), e1.x());
  k.A.p = crank_ * e1;
  k.A.v = crank_ * w * n1;
  k.A.a = crank_ * (a * n1 - w * w * e1);
  const SliderDyadKinematics rod =
      dyad_.kinematics(k.A, th, t);
  k.theta[0] = th, k.omega[0] = w, k.alpha[0] = a;
  k.theta[1] = rod.phi, k.omega[1] = rod.omega, k.alpha[1] = rod.alpha;
  k.B = rod.slider;
  return k;
}

double SliderCrank::toggle_measure(const DriveValue& d) const {
  const SliderCrankKinematics k = kinematics(d.theta, 0.0, 0.0, d.t);
  SliderDyadKinematics rod;
  rod.phi = k.theta[1];
  return SliderDyad::toggle_measure(rod);
}

LoadBodies SliderCrank::load_bodies() const {
  LoadBodies b = Mechanism::load_bodies();
  b.bodies.push_back({"slider", -1, 0.0, false, 1, dyad_.rod_length()});  // on the rod's end B
  b.points = {{"O", {0, {0.0, 0.0}}}, {"A", {0, {crank_, 0.0}}}, {"B", {1, {dyad_.rod_length(), 0.0}}}, {"slider", {2, {0.0, 0.0}}}};
  return b;
}

void SliderCrank::evaluate(const DriveValue& d, RigidState& out) const {
  begin_state(d, out, 4);
  const double t = d.t;
  const SliderCrankKinematics k = kinematics(d.theta, d.omega, d.alpha, t);
  out.motion[0] = {k.theta[0], k.omega[0], k.alpha[0], Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), gravity()};
  out.motion[1] = {k.theta[1], k.omega[1], k.alpha[1], k.A.p, k.A.a, gravity()};
  out.body = {{k.theta[0], k.omega[0], Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()},
              {k.theta[1], k.omega[1], k.A.p, k.A.v},
              {0.0, 0.0, k.B.p, k.B.v}};
  InertiaResultant D0 = inertia_resultant(link(0), out.motion[0]);
  InertiaResultant D1 = inertia_resultant(link(1), out.motion[1]);
  SliderDyadKinematics rod;
  rod.phi = k.theta[1], rod.omega = k.omega[1], rod.alpha = k.alpha[1], rod.slider = k.B;
  const Eigen::Vector2d e1 = unit(k.theta[0]), e2 = unit(k.theta[1]);
  // The drive torque of loads on the crank, the rod and the slider (no mass: applied loads alone).
  auto torque_of = [&](const InertiaResultant& c, const InertiaResultant& r, const Eigen::Vector2d& slider) {
    return crank_ * cross(e1, dyad_.reactions(rod, r, 0.0, Eigen::Vector2d::Zero(), slider).pin) - c.moment_about_start;
  };
  Eigen::Vector2d slider_load = Eigen::Vector2d::Zero();
  if (evaluate_loads(out)) {
    AppliedLoads& a = out.applied;
    a.torque_loads = torque_of(as_resultant(a.loads[0]), as_resultant(a.loads[1]), a.loads[2].force);
    a.torque_springs = torque_of(as_resultant(a.springs[0]), as_resultant(a.springs[1]), a.springs[2].force);
    a.torque_inertia = crank_ * cross(e1, dyad_.reactions(rod, D1, slider_mass_, gravity()).pin) - D0.moment_about_start;
    D0 = D0 + a.total(0), D1 = D1 + a.total(1);
    slider_load = a.total(2).force;
  }
  const SliderDyadReactions r = dyad_.reactions(rod, D1, slider_mass_, gravity(), slider_load);
  const Eigen::Vector2d FA = r.pin;              // on the rod by the crank
  const Eigen::Vector2d FO = FA - D0.force;       // crank: F_O - F_A + D1 = 0
  const double T = crank_ * cross(e1, FA) - D0.moment_about_start;  // crank about O
  out.drive_torque = T;
  out.hinge_force[0] = FO, out.hinge_force[1] = FA, out.hinge_force[2] = r.slider;
  out.hinge_force[3] = Eigen::Vector2d(0.0, r.guide);
  out.coupling[0] = {FO.dot(e1), -T};
  out.coupling[1] = {FA.dot(e2), 0.0};
  couple_loads(out);
}

}  // namespace flexlink
