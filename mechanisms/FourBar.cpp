#include "mechanisms/FourBar.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/Error.hpp"
#include "core/Geometry.hpp"
#include "core/Scene.hpp"
#include "elements/ElementRegistry.hpp"

namespace flexlink {

namespace {
double deg(double rad) { return rad * 180.0 / std::numbers::pi; }
// Below this |sin(theta3 - theta2)| the coupler and rocker are treated as aligned (toggle): the
// rigid hinge forces grow as 1/sin and the linearised model loses meaning long before.
constexpr double kToggleSine = 1e-6;
}  // namespace

std::string grashof_class(double crank, double coupler, double rocker, double ground) {
  std::array<double, 4> l{crank, coupler, rocker, ground};
  const double s = *std::min_element(l.begin(), l.end());
  const double lmax = *std::max_element(l.begin(), l.end());
  const double pq = crank + coupler + rocker + ground - s - lmax;
  const double tol = 1e-12 * lmax;
  if (std::abs(s + lmax - pq) <= tol) return "change-point";
  if (s + lmax > pq) return "triple-rocker";
  if (s == ground) return "double-crank";
  if (s == crank) return "crank-rocker";
  if (s == coupler) return "double-rocker";
  return "rocker-crank";
}

FourBar::FourBar(const FourBarGeometry& g, std::vector<LinkInertia> links, std::unique_ptr<DriveLaw> drive)
    : Mechanism(std::move(links), std::move(drive)), L_{g.crank, g.coupler, g.rocker}, ground_(g.ground),
      branch_(g.branch) {
  if (link_count() != 3) throw Error("four_bar: needs 3 links (crank, coupler, rocker)");
}

MechanismParts read_four_bar(const SceneNode& node, const std::string& form) {
  node.allow({"type", "ground_length", "branch", "material", "section", "links", "drive", "loads", "springs"});
  FourBarGeometry g;
  g.ground = node.at("ground_length").positive();
  g.branch = node.choice("branch", "open", {"open", "crossed"}) == "open" ? Branch::open : Branch::crossed;
  node.at("links").allow({"crank", "coupler", "rocker"});
  MechanismParts parts;
  const char* names[3] = {"crank", "coupler", "rocker"};
  double* lengths[3] = {&g.crank, &g.coupler, &g.rocker};
  for (int k = 0; k < 3; ++k) {
    const LinkSpec spec = parse_link(node, names[k], form);
    *lengths[k] = spec.length;
    parts.elements.push_back(make_link_element(spec, form));
  }
  auto drive = make_drive_law(node.at("drive"));
  parts.mechanism = std::make_unique<FourBar>(g, link_inertias(parts.elements), std::move(drive));
  return parts;
}

std::string FourBar::describe() const {
  return fmt::format("four_bar, {} (lengths crank {} m, coupler {} m, rocker {} m, ground {} m), {} branch",
                     grashof_class(L_[0], L_[1], L_[2], ground_), L_[0], L_[1], L_[2], ground_,
                     branch_ == Branch::open ? "open" : "crossed");
}

FourBarKinematics FourBar::kinematics(double th1, double w1, double a1, double t) const {
  const double L1 = L_[0], L2 = L_[1], L3 = L_[2];
  FourBarKinematics k{};
  const Eigen::Vector2d O2(ground_, 0.0);
  k.A = L1 * unit(th1);
  const Eigen::Vector2d d = O2 - k.A;
  const double dist = d.norm();
  const double cos_phi = (L2 * L2 + dist * dist - L3 * L3) / (2 * L2 * dist);
  if (!(std::abs(cos_phi) <= 1.0))
    throw KinematicsError(fmt::format(
        "the four-bar cannot assemble at crank angle {:.6g} deg (t = {:.6g} s): |A - O2| = {:.6g} m "
        "is outside [|coupler - rocker|, coupler + rocker] = [{:.6g}, {:.6g}] m",
        deg(th1), t, dist, std::abs(L2 - L3), L2 + L3));
  const double phi = std::acos(cos_phi);  // angle at A between A->O2 and A->B
  const double sign = branch_ == Branch::open ? 1.0 : -1.0;
  const double th2 = std::atan2(d.y(), d.x()) + sign * phi;
  k.B = k.A + L2 * unit(th2);
  const double th3 = std::atan2(k.B.y() - O2.y(), k.B.x() - O2.x());
  const double s32 = std::sin(th3 - th2);
  if (std::abs(s32) < kToggleSine)
    throw KinematicsError(fmt::format(
        "the four-bar is at a toggle position at crank angle {:.6g} deg (t = {:.6g} s): coupler "
        "and rocker are aligned (sin(theta3 - theta2) = {:.3g}), the hinge forces are unbounded",
        deg(th1), t, s32));
  const double s1 = std::sin(th1), c1 = std::cos(th1), s2 = std::sin(th2), c2 = std::cos(th2);
  const double s3 = std::sin(th3), c3 = std::cos(th3);
  // d/dt of L1 e1 + L2 e2 - L3 e3 = L4: [-L2 s2, L3 s3; L2 c2, -L3 c3] (w2, w3) = rhs
  Eigen::Matrix2d J;
  J << -L2 * s2, L3 * s3, L2 * c2, -L3 * c3;
  const Eigen::Matrix2d Jinv = J.inverse();
  const Eigen::Vector2d w = Jinv * Eigen::Vector2d(L1 * s1 * w1, -L1 * c1 * w1);
  const double w2 = w[0], w3 = w[1];
  const Eigen::Vector2d rhs(L1 * (a1 * s1 + w1 * w1 * c1) + L2 * w2 * w2 * c2 - L3 * w3 * w3 * c3,
                            -L1 * (a1 * c1 - w1 * w1 * s1) + L2 * w2 * w2 * s2 - L3 * w3 * w3 * s3);
  const Eigen::Vector2d a = Jinv * rhs;
  k.theta[0] = th1, k.theta[1] = th2, k.theta[2] = th3;
  k.omega[0] = w1, k.omega[1] = w2, k.omega[2] = w3;
  k.alpha[0] = a1, k.alpha[1] = a[0], k.alpha[2] = a[1];
  k.A_acc = L1 * (a1 * Eigen::Vector2d(-s1, c1) - w1 * w1 * Eigen::Vector2d(c1, s1));
  return k;
}

double FourBar::toggle_measure(const DriveValue& d) const {
  const FourBarKinematics k = kinematics(d.theta, 0.0, 0.0, d.t);
  return std::sin(k.theta[2] - k.theta[1]);
}

LoadBodies FourBar::load_bodies() const {
  LoadBodies b = Mechanism::load_bodies();
  // A hinge's point is taken on the first link of the link order that carries it.
  b.points = {{"O1", {0, {0.0, 0.0}}}, {"A", {0, {L_[0], 0.0}}}, {"B", {1, {L_[1], 0.0}}}, {"O2", {2, {0.0, 0.0}}}};
  return b;
}

void FourBar::evaluate(const DriveValue& d, RigidState& out) const {
  begin_state(d, out, 4);
  const double t = d.t;
  const double th1 = d.theta, w1 = d.omega;
  const FourBarKinematics k = kinematics(th1, w1, d.alpha, t);
  const Eigen::Vector2d origins[3] = {Eigen::Vector2d::Zero(), k.A, Eigen::Vector2d(ground_, 0)};
  const Eigen::Vector2d origin_acc[3] = {Eigen::Vector2d::Zero(), k.A_acc, Eigen::Vector2d::Zero()};
  const Eigen::Vector2d origin_vel[3] = {Eigen::Vector2d::Zero(), L_[0] * w1 * perp(unit(th1)), Eigen::Vector2d::Zero()};
  InertiaResultant D[3];
  out.body.resize(3);
  for (int i = 0; i < 3; ++i) {
    out.motion[i] = {k.theta[i], k.omega[i], k.alpha[i], origins[i], origin_acc[i], gravity()};
    out.body[i] = {k.theta[i], k.omega[i], origins[i], origin_vel[i]};
    D[i] = inertia_resultant(link(i), out.motion[i]);
  }
  const Eigen::Vector2d e1 = unit(k.theta[0]), e2 = unit(k.theta[1]), e3 = unit(k.theta[2]);
  struct Reactions {
    Eigen::Vector2d FA, FB, FO1, FO2;
    double T;
  };
  // The reactions of the loads D on the three links (d'Alembert resultants and applied loads).
  auto solve = [&](const InertiaResultant* D) {
    // F_A: force of the crank on the coupler at A; F_B: force of the coupler on the rocker at B.
    // Coupler about A: L2 e2 x F_B = D2.moment; rocker about O2: L3 e3 x F_B = -D3.moment.
    Eigen::Matrix2d E;
    E << -L_[1] * e2.y(), L_[1] * e2.x(), -L_[2] * e3.y(), L_[2] * e3.x();
    Reactions r;
    r.FB = E.inverse() * Eigen::Vector2d(D[1].moment_about_start, -D[2].moment_about_start);
    r.FA = r.FB - D[1].force;    // coupler: F_A - F_B + D2 = 0
    r.FO2 = -r.FB - D[2].force;  // rocker: F_O2 + F_B + D3 = 0
    r.FO1 = r.FA - D[0].force;   // crank: F_O1 - F_A + D1 = 0
    r.T = L_[0] * cross(e1, r.FA) - D[0].moment_about_start;  // crank about O1
    return r;
  };
  if (evaluate_loads(out)) {  // the drive torque's parts, then every load on its link
    AppliedLoads& a = out.applied;
    const InertiaResultant L[3] = {as_resultant(a.loads[0]), as_resultant(a.loads[1]), as_resultant(a.loads[2])};
    const InertiaResultant S[3] = {as_resultant(a.springs[0]), as_resultant(a.springs[1]), as_resultant(a.springs[2])};
    a.torque_inertia = solve(D).T, a.torque_loads = solve(L).T, a.torque_springs = solve(S).T;
    for (int i = 0; i < 3; ++i) D[i] = D[i] + a.total(i);
  }
  const Reactions r = solve(D);
  const double T = r.T;
  out.drive_torque = T;
  out.hinge_force[0] = r.FO1, out.hinge_force[1] = r.FA, out.hinge_force[2] = r.FB, out.hinge_force[3] = r.FO2;
  out.coupling[0] = {r.FO1.dot(e1), -T};
  out.coupling[1] = {r.FA.dot(e2), 0.0};
  out.coupling[2] = {r.FO2.dot(e3), 0.0};
  couple_loads(out);
}

}  // namespace flexlink
