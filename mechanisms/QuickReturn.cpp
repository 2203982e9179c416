#include "mechanisms/QuickReturn.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/Error.hpp"
#include "core/Geometry.hpp"
#include "core/Scene.hpp"
#include "elements/ElementRegistry.hpp"

namespace flexlink {

namespace {
double point_mass(const SceneNode& node, const char* key) {
  const SceneNode n = node.at(key);
  n.allow({"mass"});
  return n.at("mass").non_negative();
}
}  // namespace

QuickReturn::QuickReturn(const QuickReturnGeometry& g, std::vector<LinkInertia> links, std::unique_ptr<DriveLaw> drive)
    : Mechanism(std::move(links), std::move(drive)), d_(g.pivot_distance), r_(g.crank), rocker_(g.rocker),
      dyad_(g.link, g.ram_height, g.side), block_mass_(g.block_mass), ram_mass_(g.ram_mass) {
  if (link_count() != 3) throw Error("quick_return: needs 3 links (crank, rocker, link)");
}

MechanismParts read_quick_return(const SceneNode& node, const std::string& form) {
  node.allow({"type", "pivot_distance", "ram_height", "branch", "material", "section", "links", "block", "ram",
              "drive", "loads", "springs"});
  node.at("links").allow({"crank", "rocker", "link"});
  QuickReturnGeometry g;
  g.side = node.choice("branch", "right", {"right", "left"}) == "right" ? 1 : -1;
  g.link = parse_link(node, "link", form).length;
  g.ram_height = node.at("ram_height").number();
  g.pivot_distance = node.at("pivot_distance").positive();
  const LinkSpec crank = parse_link(node, "crank", form), rocker = parse_link(node, "rocker", form);
  g.crank = crank.length;
  g.rocker = rocker.length;
  if (!(g.crank < g.pivot_distance))
    node.at("pivot_distance").fail(fmt::format(
        "must exceed the crank length {:g} m: otherwise the rocker turns fully (a Whitworth drive), not a "
        "crank-shaper",
        g.crank));
  if (!(g.pivot_distance + g.crank < g.rocker))
    node.at("links").at("rocker").at("length").fail(fmt::format(
        "the block reaches {:g} m from O1 (pivot_distance + crank length): the rocker must be longer",
        g.pivot_distance + g.crank));
  MechanismParts parts;
  parts.elements.push_back(make_link_element(crank, form));
  parts.elements.push_back(make_link_element(rocker, form));
  parts.elements.push_back(make_link_element(parse_link(node, "link", form), form));
  g.block_mass = point_mass(node, "block");
  g.ram_mass = point_mass(node, "ram");
  auto drive = make_drive_law(node.at("drive"));
  parts.mechanism = std::make_unique<QuickReturn>(g, link_inertias(parts.elements), std::move(drive));
  return parts;
}

double QuickReturn::time_ratio() const {
  const double beta = std::asin(r_ / d_);
  return (std::numbers::pi + 2 * beta) / (std::numbers::pi - 2 * beta);
}

std::string QuickReturn::describe() const {
  return fmt::format(
      "quick_return, crank-shaper (crank {:.6g} m, pivots {:.6g} m apart, rocker {:.6g} m, link {:.6g} m, ram at y = {:.6g} m, "
      "time ratio {:.4g}), ram {} of the rocker, drive {}",
      r_, d_, rocker_, dyad_.rod_length(), dyad_.offset(), time_ratio(), dyad_.side() > 0 ? "right" : "left",
      drive_->describe());
}

QuickReturnKinematics QuickReturn::kinematics(double th, double w, double a, double t) const {
  QuickReturnKinematics k{};
  const Eigen::Vector2d e1 = unit(th), n1(-e1.y(), e1.x());
  k.A.p = Eigen::Vector2d(0.0, d_) + r_ * e1;
  k.A.v = r_ * w * n1;
  k.A.a = r_ * (a * n1 - w * w * e1);
  // Rocker through O1 and A: p = A - O1 = s e_phi, p' = s' e + s phi' n, p'' = (s'' - s phi'^2) e
  // + (2 s' phi' + s phi'') n.
  const Eigen::Vector2d& p = k.A.p;
  const double s = p.norm();  // >= d - r > 0
  const double phi = std::atan2(p.y(), p.x());
  const double s_rate = p.dot(k.A.v) / s;
  const double phi_rate = cross(p, k.A.v) / (s * s);
  const double phi_acc = (cross(p, k.A.a) - 2 * s * s_rate * phi_rate) / (s * s);
  k.s = s, k.s_rate = s_rate;
  const Eigen::Vector2d e2 = unit(phi), n2(-e2.y(), e2.x());
  k.C.p = rocker_ * e2;
  k.C.v = rocker_ * phi_rate * n2;
  k.C.a = rocker_ * (phi_acc * n2 - phi_rate * phi_rate * e2);
  const SliderDyadKinematics link =
      dyad_.kinematics(k.C, th, t);
  k.D = link.slider;
  k.theta[0] = th, k.omega[0] = w, k.alpha[0] = a;
  k.theta[1] = phi, k.omega[1] = phi_rate, k.alpha[1] = phi_acc;
  k.theta[2] = link.phi, k.omega[2] = link.omega, k.alpha[2] = link.alpha;
  return k;
}

double QuickReturn::toggle_measure(const DriveValue& d) const {
  const QuickReturnKinematics k = kinematics(d.theta, 0.0, 0.0, d.t);
  SliderDyadKinematics link;
  link.phi = k.theta[2];
  return SliderDyad::toggle_measure(link);
}

LoadBodies QuickReturn::load_bodies() const {
  LoadBodies b = Mechanism::load_bodies();
  b.bodies.push_back({"block", -1, 0.0, false, 0, r_});                // on the crank pin A
  b.bodies.push_back({"ram", -1, 0.0, false, 2, dyad_.rod_length()});  // on the link's end D
  b.points = {{"O2", {0, {0.0, 0.0}}}, {"A", {0, {r_, 0.0}}},      {"block", {3, {0.0, 0.0}}},
              {"O1", {1, {0.0, 0.0}}}, {"C", {1, {rocker_, 0.0}}}, {"D", {2, {dyad_.rod_length(), 0.0}}},
              {"ram", {4, {0.0, 0.0}}}};
  return b;
}

void QuickReturn::evaluate(const DriveValue& dv, RigidState& out) const {
  begin_state(dv, out, 7);
  const double t = dv.t;
  const QuickReturnKinematics k = kinematics(dv.theta, dv.omega, dv.alpha, t);
  const Eigen::Vector2d& g = gravity();
  out.motion[0] = {k.theta[0], k.omega[0], k.alpha[0], Eigen::Vector2d(0.0, d_), Eigen::Vector2d::Zero(), g};
  out.motion[1] = {k.theta[1], k.omega[1], k.alpha[1], Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), g};
  out.motion[2] = {k.theta[2], k.omega[2], k.alpha[2], k.C.p, k.C.a, g};
  out.body = {{k.theta[0], k.omega[0], Eigen::Vector2d(0.0, d_), Eigen::Vector2d::Zero()},
              {k.theta[1], k.omega[1], Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()},
              {k.theta[2], k.omega[2], k.C.p, k.C.v},
              {k.theta[1], k.omega[1], k.A.p, k.A.v},
              {0.0, 0.0, k.D.p, k.D.v}};
  InertiaResultant D[3];
  for (int i = 0; i < 3; ++i) D[i] = inertia_resultant(link(i), out.motion[i]);
  const Eigen::Vector2d e1 = unit(k.theta[0]), e2 = unit(k.theta[1]), n2(-e2.y(), e2.x());
  const Eigen::Vector2d e3 = unit(k.theta[2]);
  SliderDyadKinematics link;
  link.phi = k.theta[2], link.omega = k.omega[2], link.alpha = k.alpha[2], link.slider = k.D;
  struct Reactions {
    SliderDyadReactions ram;
    double P;
    Eigen::Vector2d FO1, FA, FO2;
    double T;
  };
  // The reactions of the loads D on the links, `block` and `ram` on the block and the ram, with the
  // block's and ram's masses `mb`, `mr` (0: applied loads alone) under gravity `gv`.
  auto solve = [&](const InertiaResultant* D, const Eigen::Vector2d& block, const Eigen::Vector2d& ram, double mb,
                   double mr, const Eigen::Vector2d& gv) {
    Reactions r;
    // Link and ram.
    r.ram = dyad_.reactions(link, D[2], mr, gv, ram);
    const Eigen::Vector2d FC = r.ram.pin;  // on the link by the rocker
    // Rocker about O1: (L e2) x (-F_C) + (s e2) x (-P n2) + D.moment = 0, with P n2 the force on the
    // block by the rocker (normal to the slot).
    r.P = (D[1].moment_about_start - rocker_ * cross(e2, FC)) / k.s;
    r.FO1 = FC + r.P * n2 - D[1].force;  // rocker: F_O1 - F_C - P n2 + D = 0
    // Block (point mass at A): F_A + P n2 + F_applied - m_b (a_A - g) = 0.
    r.FA = mb * (k.A.a - gv) - r.P * n2 - block;
    // Crank about O2: T - r e1 x F_A + D.moment = 0; forces F_O2 - F_A + D = 0.
    r.FO2 = r.FA - D[0].force;
    r.T = r_ * cross(e1, r.FA) - D[0].moment_about_start;
    return r;
  };
  Eigen::Vector2d block = Eigen::Vector2d::Zero(), ram = Eigen::Vector2d::Zero();
  if (evaluate_loads(out)) {
    AppliedLoads& a = out.applied;
    const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
    const InertiaResultant L[3] = {as_resultant(a.loads[0]), as_resultant(a.loads[1]), as_resultant(a.loads[2])};
    const InertiaResultant S[3] = {as_resultant(a.springs[0]), as_resultant(a.springs[1]), as_resultant(a.springs[2])};
    a.torque_inertia = solve(D, zero, zero, block_mass_, ram_mass_, g).T;
    a.torque_loads = solve(L, a.loads[3].force, a.loads[4].force, 0.0, 0.0, zero).T;
    a.torque_springs = solve(S, a.springs[3].force, a.springs[4].force, 0.0, 0.0, zero).T;
    for (int i = 0; i < 3; ++i) D[i] = D[i] + a.total(i);
    block = a.total(3).force, ram = a.total(4).force;
  }
  const Reactions r = solve(D, block, ram, block_mass_, ram_mass_, g);
  const double T = r.T, P = r.P;
  out.drive_torque = T;
  out.hinge_force[0] = r.FO2, out.hinge_force[1] = r.FA, out.hinge_force[2] = P * n2, out.hinge_force[3] = r.FO1;
  out.hinge_force[4] = r.ram.pin, out.hinge_force[5] = r.ram.slider, out.hinge_force[6] = Eigen::Vector2d(0.0, r.ram.guide);
  out.coupling[0] = {r.FO2.dot(e1), -T};
  out.coupling[1] = {r.FO1.dot(e2), 0.0, -P, k.s};  // the block pushes on the rocker with -P n2 at s
  out.coupling[2] = {r.ram.pin.dot(e3), 0.0};
  couple_loads(out);
}

}  // namespace flexlink
