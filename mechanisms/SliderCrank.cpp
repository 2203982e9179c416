#include "mechanisms/SliderCrank.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/Error.hpp"

namespace flexlink {

namespace {
Eigen::Vector2d unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

SliderDyad read_dyad(const SceneNode& node) {
  node.allow({"type", "offset", "branch", "material", "section", "links", "slider", "drive"});
  node.at("links").allow({"crank", "rod"});
  const double rod = parse_link(node, "rod").length;
  const int side = node.choice("branch", "right", {"right", "left"}) == "right" ? 1 : -1;
  return SliderDyad(rod, node.number("offset", 0.0), side);
}
}  // namespace

SliderCrank::SliderCrank(const SceneNode& node, const std::string& form)
    : crank_(parse_link(node, "crank").length), dyad_(read_dyad(node)) {
  add_element(make_link_element(parse_link(node, "crank", form), form));
  add_element(make_link_element(parse_link(node, "rod", form), form));
  const SceneNode slider = node.at("slider");
  slider.allow({"mass"});
  slider_mass_ = slider.at("mass").non_negative();
  read_drive(node);
  check_start(node);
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

void SliderCrank::evaluate(double t, RigidState& out) const {
  const DriveValue d = begin_state(t, out, 4);
  const SliderCrankKinematics k = kinematics(d.theta, d.omega, d.alpha, t);
  out.motion[0] = {k.theta[0], k.omega[0], k.alpha[0], Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  out.motion[1] = {k.theta[1], k.omega[1], k.alpha[1], k.A.p, k.A.a};
  const InertiaResultant D0 = inertia_resultant(element(0), out.motion[0]);
  const InertiaResultant D1 = inertia_resultant(element(1), out.motion[1]);
  SliderDyadKinematics rod;
  rod.phi = k.theta[1], rod.omega = k.omega[1], rod.alpha = k.alpha[1], rod.slider = k.B;
  const SliderDyadReactions r = dyad_.reactions(rod, D1, slider_mass_);
  const Eigen::Vector2d e1 = unit(k.theta[0]), e2 = unit(k.theta[1]);
  const Eigen::Vector2d FA = r.pin;              // on the rod by the crank
  const Eigen::Vector2d FO = FA - D0.force;       // crank: F_O - F_A + D1 = 0
  const double T = crank_ * cross(e1, FA) - D0.moment_about_start;  // crank about O
  out.drive_torque = T;
  out.hinge_force[0] = FO, out.hinge_force[1] = FA, out.hinge_force[2] = r.slider;
  out.hinge_force[3] = Eigen::Vector2d(0.0, r.guide);
  out.coupling[0] = {FO.dot(e1), -T};
  out.coupling[1] = {FA.dot(e2), 0.0};
}

}  // namespace flexlink
