#include "elements/HermiteFeBeam.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace flexlink {

namespace {

// 4-point Gauss-Legendre on [0, 1]: exact to degree 7.
constexpr std::array<double, 4> kGaussX = {0.0694318442029737, 0.3300094782075719,
                                           0.6699905217924281, 0.9305681557970263};
constexpr std::array<double, 4> kGaussW = {0.1739274225687269, 0.3260725774312731,
                                           0.3260725774312731, 0.1739274225687269};

// Cubic Hermite shape functions on [0, h] at xi = s / h, for (v1, phi1, v2, phi2), and their
// first derivatives d/ds.
Eigen::Vector4d hermite(double xi, double h) {
  return {1 - 3 * xi * xi + 2 * xi * xi * xi, h * (xi - 2 * xi * xi + xi * xi * xi),
          3 * xi * xi - 2 * xi * xi * xi, h * (xi * xi * xi - xi * xi)};
}
Eigen::Vector4d hermite_slope(double xi, double h) {
  return {(-6 * xi + 6 * xi * xi) / h, 1 - 4 * xi + 3 * xi * xi, (6 * xi - 6 * xi * xi) / h,
          -2 * xi + 3 * xi * xi};
}
Eigen::Vector4d hermite_curvature(double xi, double h) {
  return {(-6 + 12 * xi) / (h * h), (-4 + 6 * xi) / h, (6 - 12 * xi) / (h * h), (-2 + 6 * xi) / h};
}

// Element DOF positions of the transverse (Hermite) shape functions (the axial ones are 0 and 3).
constexpr std::array<int, 4> kBend = {1, 2, 4, 5};

// Rotation of a node's translations from its DOF frame (angle beta from the chord) to the chord:
// (u, v) = R(beta) (a, b).
Eigen::Matrix2d turn(double beta) {
  const double c = std::cos(beta), s = std::sin(beta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

}  // namespace

HermiteFeBeam::HermiteFeBeam(const HermiteFeProperties& p)
    : p_(p),
      ne_(p.elements),
      L_(p.length),
      h_(p.length / p.elements),
      m_(p.mass),
      rhoA_(p.mass / p.length),
      EI_(p.E * p.I),
      EA_(p.E * p.area),
      x_(p.elements + 1) {
  for (int i = 0; i <= ne_; ++i) x_[i] = i * h_;
  const double h = h_;

  // Mass: consistent (axial rho A h/6 [2 1; 1 2], Hermite rho A h/420 [...]) or HRZ-lumped.
  me_.setZero();
  if (p.lumped_mass) {
    me_.diagonal() << rhoA_ * h / 2, rhoA_ * h / 2, rhoA_ * h * h * h / 78, rhoA_ * h / 2,
        rhoA_ * h / 2, rhoA_ * h * h * h / 78;
  } else {
    Eigen::Matrix4d mb;
    mb << 156, 22 * h, 54, -13 * h,  //
        22 * h, 4 * h * h, 13 * h, -3 * h * h,  //
        54, 13 * h, 156, -22 * h,  //
        -13 * h, -3 * h * h, -22 * h, 4 * h * h;
    mb *= rhoA_ * h / 420;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) me_(kBend[i], kBend[j]) = mb(i, j);
    me_(0, 0) = me_(3, 3) = rhoA_ * h / 3;
    me_(0, 3) = me_(3, 0) = rhoA_ * h / 6;
  }
  // Centrifugal softening acts on the translational mass only (the HRZ rotary entries are a
  // lumping device, not a physical inertia of the Euler-Bernoulli beam).
  mc_ = me_;
  if (p.lumped_mass) mc_(2, 2) = mc_(5, 5) = 0;

  // Elastic stiffness: EA/h [1 -1; -1 1] and EI/h^3 [12 6h -12 6h; ...].
  ke_.setZero();
  Eigen::Matrix4d kb;
  kb << 12, 6 * h, -12, 6 * h,  //
      6 * h, 4 * h * h, -6 * h, 2 * h * h,  //
      -12, -6 * h, 12, -6 * h,  //
      6 * h, 2 * h * h, -6 * h, 4 * h * h;
  kb *= EI_ / (h * h * h);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) ke_(kBend[i], kBend[j]) = kb(i, j);
  ke_(0, 0) = ke_(3, 3) = EA_ / h;
  ke_(0, 3) = ke_(3, 0) = -EA_ / h;

  // Geometric-stiffness moments and load integrals by 4-point Gauss (exact: degrees <= 6).
  for (auto& g : g_) g.setZero();
  pu0_.setZero(), pu1_.setZero(), pv0_.setZero(), pv1_.setZero();
  for (int q = 0; q < 4; ++q) {
    const double xi = kGaussX[q], w = kGaussW[q] * h, s = xi * h;
    const Eigen::Vector4d d = hermite_slope(xi, h), n = hermite(xi, h);
    const Eigen::Matrix4d dd = d * d.transpose();
    g_[0] += w * dd;
    g_[1] += w * s * dd;
    g_[2] += w * s * s * dd;
    for (int i = 0; i < 4; ++i) {
      pv0_[kBend[i]] += w * n[i];
      pv1_[kBend[i]] += w * s * n[i];
    }
    pu0_[0] += w * (1 - xi), pu0_[3] += w * xi;
    pu1_[0] += w * s * (1 - xi), pu1_[3] += w * s * xi;
  }

  // Pattern: node blocks (i, i-1..i+1), column-major with rows ascending.
  const int n = dofs();
  std::vector<int> column_start(n + 1, 0);
  for (int c = 0; c < n; ++c) {
    const int node = c / 3;
    const int first = 3 * std::max(node - 1, 0), last = 3 * std::min(node + 1, ne_) + 2;
    column_start[c + 1] = column_start[c] + (last - first + 1);
    for (int r = first; r <= last; ++r) pattern_.emplace_back(r, c);
  }
  position_.resize(ne_);
  for (int e = 0; e < ne_; ++e) {
    for (int c = 0; c < 6; ++c) {
      const int gc = 3 * e + c;  // element DOFs are consecutive: 3e .. 3e+5
      const int first = 3 * std::max(gc / 3 - 1, 0);
      for (int r = 0; r < 6; ++r) position_[e][r + 6 * c] = column_start[gc] + (3 * e + r - first);
    }
  }
  // The interior elements assembled once (see the header).
  // M_c is M for the consistent mass (no array of its own then).
  for (auto* v : {&interior_m_, &interior_ke_, &interior_a0_, &interior_a1_, &interior_a2_}) v->assign(pattern_.size(), 0.0);
  if (p.lumped_mass) interior_mc_.assign(pattern_.size(), 0.0);
  for (int e = 1; e + 1 < ne_; ++e) {
    const double xe = x_[e];
    const Eigen::Matrix4d a0 = g_[0], a1 = xe * g_[0] + g_[1], a2 = xe * xe * g_[0] + 2 * xe * g_[1] + g_[2];
    Matrix6 A0 = Matrix6::Zero(), A1 = Matrix6::Zero(), A2 = Matrix6::Zero();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        A0(kBend[i], kBend[j]) = a0(i, j), A1(kBend[i], kBend[j]) = a1(i, j), A2(kBend[i], kBend[j]) = a2(i, j);
    const auto& pos = position_[e];
    for (int k = 0; k < 36; ++k) {
      interior_m_[pos[k]] += me_.data()[k];
      interior_ke_[pos[k]] += ke_.data()[k];
      if (p.lumped_mass) interior_mc_[pos[k]] += mc_.data()[k];
      interior_a0_[pos[k]] += A0.data()[k];
      interior_a1_[pos[k]] += A1.data()[k];
      interior_a2_[pos[k]] += A2.data()[k];
    }
  }
}

void HermiteFeBeam::set_end_frames(double start, double end) {
  beta_start_ = start;
  beta_end_ = end;
}

bool HermiteFeBeam::update(const LinkMotion& motion, const LinkCoupling& coupling) {
  const double c = std::cos(motion.theta), s = std::sin(motion.theta);
  const Eigen::Vector2d a0 = motion.origin_acc - motion.gravity;  // gravity as a frame acceleration -g
  acc_x_ = a0.x() * c + a0.y() * s;   // (R'' - g).e_x
  acc_y_ = -a0.x() * s + a0.y() * c;  // (R'' - g).e_y
  alpha_ = motion.alpha;
  start_moment_ = coupling.start_moment;
  point_force_ = coupling.point_force;
  point_station_ = std::clamp(coupling.point_station, 0.0, L_);
  omega_load2_ = motion.omega * motion.omega;
  bool changed = std::exchange(first_update_, false);
  if (support_k_ > 0) {  // the support at the block's station carries its force (no point load)
    point_force_ = 0;
    const int e = std::min(static_cast<int>(point_station_ / h_), ne_ - 1);
    const Eigen::Vector4d n = hermite((point_station_ - x_[e]) / h_, h_);
    Vector6 c = Vector6::Zero();
    for (int i = 0; i < 4; ++i) c[kBend[i]] = n[i];
    changed = changed || e != support_element_ || c != support_c_;
    support_element_ = e;
    support_c_ = c;
  }
  // Applied station forces: a change of a chord-x part changes K_g.
  bool steps = false, steps_changed = coupling.station_forces.size() != station_forces_.size();
  for (std::size_t i = 0; i < coupling.station_forces.size(); ++i) {
    const LinkCoupling::StationForce& f = coupling.station_forces[i];
    steps = steps || (f.axial != 0 && f.station < L_ && !f.carried);
    steps_changed = steps_changed || (i < station_forces_.size() && (f.axial != station_forces_[i].axial ||
                                                                     f.station != station_forces_[i].station));
  }
  const bool had_steps = axial_steps_;
  station_forces_ = coupling.station_forces;
  axial_steps_ = geometric_ && steps;
  changed = changed || ((axial_steps_ || had_steps) && steps_changed);
  // Tension of the rigid motion: T(x) = -Q_O - int_0^x d_x, d_x = -rho A (R''.e_x - omega^2 x).
  const double omega2 = geometric_ ? motion.omega * motion.omega : 0.0;
  const double t0 = geometric_ ? -coupling.axial_start : 0.0;
  const double t1 = geometric_ ? rhoA_ * acc_x_ : 0.0;
  const double t2 = -rhoA_ * omega2 / 2;
  changed = changed || t0 != t0_ || t1 != t1_ || t2 != t2_ || omega2 != omega2_;
  t0_ = t0, t1_ = t1, t2_ = t2, omega2_ = omega2;
  return changed;
}

Eigen::Matrix4d HermiteFeBeam::step_stiffness(int e) const {
  Eigen::Matrix4d g = Eigen::Matrix4d::Zero();
  const double xe = x_[e], xf = x_[e + 1];
  for (const LinkCoupling::StationForce& f : station_forces_) {
    const double a = std::clamp(f.station, 0.0, L_);
    if (f.axial == 0 || f.carried || a >= xf) continue;
    if (a <= xe) {  // the whole element lies beyond the force: its tension is lower by f
      g -= f.axial * g_[0];
      continue;
    }
    // The part [a, x_{e+1}] of the element: 4-point Gauss on it (the integrand has degree 4).
    const double s0 = a - xe, len = xf - a;
    for (int q = 0; q < 4; ++q) {
      const double xi = (s0 + kGaussX[q] * len) / h_;
      const Eigen::Vector4d d = hermite_slope(xi, h_);
      g -= f.axial * kGaussW[q] * len * (d * d.transpose());
    }
  }
  return g;
}

HermiteFeBeam::Matrix6 HermiteFeBeam::element_varying_stiffness(int e) const {
  Matrix6 k = -omega2_ * mc_;
  // T on the element as a0 + a1 s + a2 s^2, s from its start x_e.
  const double xe = x_[e];
  const double a0 = rigid_tension(xe), a1 = t1_ + 2 * t2_ * xe, a2 = t2_;
  Eigen::Matrix4d g = a0 * g_[0] + a1 * g_[1] + a2 * g_[2];
  if (axial_steps_) g += step_stiffness(e);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) k(kBend[i], kBend[j]) += g(i, j);
  return k;
}

HermiteFeBeam::Matrix6 HermiteFeBeam::end_transform(int e) const {
  Matrix6 q = Matrix6::Identity();
  if (e == 0) q.block<2, 2>(0, 0) = turn(beta_start_);
  if (e == ne_ - 1) q.block<2, 2>(3, 3) = turn(beta_end_);
  return q;
}

HermiteFeBeam::Matrix6 HermiteFeBeam::element_matrix(int e, double cM, double cC, double cK) const {
  Matrix6 h = (cM + cC * damp_a_) * me_ + (cC * damp_b_ + cK) * ke_;
  if (cK != 0) h += cK * element_varying_stiffness(e);
  if (cK != 0 && e == support_element_) h += (cK * support_k_) * support_c_ * support_c_.transpose();
  if ((e == 0 && beta_start_ != 0) || (e == ne_ - 1 && beta_end_ != 0)) {
    const Matrix6 q = end_transform(e);
    return q.transpose() * h * q;
  }
  return h;
}

HermiteFeBeam::Vector6 HermiteFeBeam::element_load(int e) const {
  const double xe = x_[e];
  // p_x = -rho A (R''.e_x - omega^2 x), p_y = -rho A (R''.e_y + alpha x), x = x_e + s. The
  // centrifugal load uses omega^2 even with the geometric stiffness off (it is a rigid load).
  const double px0 = -rhoA_ * (acc_x_ - omega_load2_ * xe), px1 = rhoA_ * omega_load2_;
  const double py0 = -rhoA_ * (acc_y_ + alpha_ * xe), py1 = -rhoA_ * alpha_;
  return px0 * pu0_ + px1 * pu1_ + py0 * pv0_ + py1 * pv1_;
}

void HermiteFeBeam::values(double cM, double cC, double cK, double* out) const {
  // Interior elements: the assembled arrays (the same sums as element_matrix, reassociated).
  const double wm = cM + cC * damp_a_, wk = cC * damp_b_ + cK;
  const double wc = cK != 0 ? -omega2_ * cK : 0.0, w0 = cK != 0 ? cK * t0_ : 0.0, w1 = cK != 0 ? cK * t1_ : 0.0,
               w2 = cK != 0 ? cK * t2_ : 0.0;
  const std::size_t n = pattern_.size();
  const double *m = interior_m_.data(), *ke = interior_ke_.data(), *mc = interior_mc_.data(), *a0 = interior_a0_.data(),
               *a1 = interior_a1_.data(), *a2 = interior_a2_.data();
  if (interior_mc_.empty()) {  // consistent mass: M_c = M
    const double w = wm + wc;
    for (std::size_t k = 0; k < n; ++k) out[k] = w * m[k] + wk * ke[k] + w0 * a0[k] + w1 * a1[k] + w2 * a2[k];
  } else {
    for (std::size_t k = 0; k < n; ++k)
      out[k] = wm * m[k] + wk * ke[k] + wc * mc[k] + w0 * a0[k] + w1 * a1[k] + w2 * a2[k];
  }
  // The end elements (their end frames) and the moving support's element, built.
  auto add = [&](int e, const Matrix6& h) {
    const auto& pos = position_[e];
    for (int k = 0; k < 36; ++k) out[pos[k]] += h.data()[k];  // both column-major
  };
  add(0, element_matrix(0, cM, cC, cK));
  if (ne_ > 1) add(ne_ - 1, element_matrix(ne_ - 1, cM, cC, cK));
  if (cK != 0 && support_element_ > 0 && support_element_ < ne_ - 1)
    add(support_element_, (cK * support_k_) * support_c_ * support_c_.transpose());
  if (cK != 0 && axial_steps_)  // the interior elements' tension steps (the end ones are built above)
    for (int e = 1; e + 1 < ne_; ++e) {
      const Eigen::Matrix4d g = cK * step_stiffness(e);
      Matrix6 k = Matrix6::Zero();
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) k(kBend[i], kBend[j]) = g(i, j);
      add(e, k);
    }
}

void HermiteFeBeam::apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
                          Eigen::Ref<Eigen::VectorXd> y) const {
  y.setZero();
  for (int e = 0; e < ne_; ++e) y.segment<6>(3 * e) += element_matrix(e, cM, cC, cK) * x.segment<6>(3 * e);
}

void HermiteFeBeam::load(Eigen::Ref<Eigen::VectorXd> f) const {
  f.setZero();
  for (int e = 0; e < ne_; ++e) f.segment<6>(3 * e) += element_load(e);  // chord frame
  if (point_force_ != 0) {
    const int e = std::min(static_cast<int>(point_station_ / h_), ne_ - 1);
    const Eigen::Vector4d n = hermite((point_station_ - x_[e]) / h_, h_);
    for (int i = 0; i < 4; ++i) f[3 * e + kBend[i]] += point_force_ * n[i];
  }
  for (const LinkCoupling::StationForce& sf : station_forces_) {  // applied loads: N_u(a), N_v(a)
    const double a = std::clamp(sf.station, 0.0, L_);
    const int e = std::min(static_cast<int>(a / h_), ne_ - 1);
    const double xi = (a - x_[e]) / h_;
    const Eigen::Vector4d n = hermite(xi, h_);
    for (int i = 0; i < 4; ++i) f[3 * e + kBend[i]] += sf.transverse * n[i];
    f[3 * e] += sf.axial * (1 - xi);
    f[3 * e + 3] += sf.axial * xi;
  }
  f[phi_dof(0)] -= start_moment_;  // external moment -M(0) (the drive torque T on a pinned crank)
  // To the end nodes' DOF frames: f_dof = R(beta)^T f_chord.
  f.segment<2>(u_dof(0)) = turn(beta_start_).transpose() * f.segment<2>(u_dof(0)).eval();
  f.segment<2>(u_dof(ne_)) = turn(beta_end_).transpose() * f.segment<2>(u_dof(ne_)).eval();
}

double HermiteFeBeam::support_force(Eigen::Ref<const Eigen::VectorXd> q) const {
  if (support_element_ < 0) return 0;
  const Eigen::VectorXd c = to_chord_frame(q);
  return -support_k_ * support_c_.dot(c.segment<6>(3 * support_element_));
}

Eigen::VectorXd HermiteFeBeam::to_chord_frame(Eigen::Ref<const Eigen::VectorXd> q) const {
  Eigen::VectorXd c = q;
  c.segment<2>(u_dof(0)) = turn(beta_start_) * q.segment<2>(u_dof(0));
  c.segment<2>(u_dof(ne_)) = turn(beta_end_) * q.segment<2>(u_dof(ne_));
  return c;
}

void HermiteFeBeam::nodal_output(Eigen::Ref<const Eigen::VectorXd> q, NodalOutput& out) const {
  const Eigen::VectorXd c = to_chord_frame(q);
  const int n = nodes();
  out.deflection.resize(n), out.slope.resize(n), out.moment.setZero(n), out.axial.setZero(n);
  const double v0 = c[v_dof(0)], chord_slope = (c[v_dof(ne_)] - v0) / L_;
  for (int i = 0; i < n; ++i) {
    out.deflection[i] = c[v_dof(i)] - v0 - chord_slope * x_[i];
    out.slope[i] = c[phi_dof(i)] - chord_slope;
  }
  const Eigen::Vector4d k0 = hermite_curvature(0, h_), k1 = hermite_curvature(1, h_);
  for (int e = 0; e < ne_; ++e) {
    const Eigen::Vector4d ve(c[v_dof(e)], c[phi_dof(e)], c[v_dof(e + 1)], c[phi_dof(e + 1)]);
    const double axial = EA_ * (c[u_dof(e + 1)] - c[u_dof(e)]) / h_;
    const double w_left = e == 0 ? 1.0 : 0.5, w_right = e == ne_ - 1 ? 1.0 : 0.5;
    out.moment[e] += w_left * EI_ * k0.dot(ve);
    out.moment[e + 1] += w_right * EI_ * k1.dot(ve);
    out.axial[e] += w_left * axial;
    out.axial[e + 1] += w_right * axial;
  }
}

}  // namespace flexlink
