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

LinkSpec spec_of(const HermiteFeProperties& p) {
  LinkSpec s;
  s.length = p.length, s.E = p.E, s.I = p.I, s.area = p.area, s.fibre_distance = p.fibre_distance, s.mass = p.mass;
  s.segments = p.segments;
  s.payloads = p.payloads;
  return s;
}

}  // namespace

HermiteFeBeam::HermiteFeBeam(const HermiteFeProperties& p)
    : p_(p),
      layout_(spec_of(p)),
      uniform_(layout_.uniform()),
      ne_(0),
      L_(p.length),
      h_(0),
      m_(p.mass),
      rhoA_(p.mass / p.length),
      EI_(p.E * p.I),
      EA_(p.E * p.area) {
  // Nodes: each piece's elements of equal length; a node on every break.
  const std::vector<int> counts = layout_.distribute(p.elements);
  for (int k : counts) ne_ += k;
  x_.resize(ne_ + 1);
  int node = 0;
  for (int q = 0; q < layout_.pieces(); ++q) {
    const double a = layout_.breaks()[q], b = layout_.breaks()[q + 1];
    const LinkSection& sec = layout_.sections()[layout_.piece_section(q)];
    Piece piece;
    piece.section = layout_.piece_section(q);
    piece.h = (b - a) / counts[q];
    piece.rhoA = uniform_ ? rhoA_ : sec.rhoA;
    piece.EI = uniform_ ? EI_ : sec.EI;
    piece.EA = uniform_ ? EA_ : sec.EA;
    for (int j = 0; j < counts[q]; ++j) {
      x_[node++] = a + j * piece.h;
      element_piece_.push_back(q);
    }
    if (q + 1 == layout_.pieces()) x_[ne_] = a + counts[q] * piece.h;
    piece_.push_back(piece);
  }
  h_ = piece_[0].h;
  EI_ = piece_[0].EI;
  EA_ = piece_[0].EA;

  for (Piece& pc : piece_) {
    const double h = pc.h, rhoA = pc.rhoA, EI = pc.EI, EA = pc.EA;
    Matrix6& me = pc.me;
    // Mass: consistent (axial rho A h/6 [2 1; 1 2], Hermite rho A h/420 [...]) or HRZ-lumped.
    me.setZero();
    if (p.lumped_mass) {
      me.diagonal() << rhoA * h / 2, rhoA * h / 2, rhoA * h * h * h / 78, rhoA * h / 2, rhoA * h / 2, rhoA * h * h * h / 78;
    } else {
      Eigen::Matrix4d mb;
      mb << 156, 22 * h, 54, -13 * h,  //
          22 * h, 4 * h * h, 13 * h, -3 * h * h,  //
          54, 13 * h, 156, -22 * h,  //
          -13 * h, -3 * h * h, -22 * h, 4 * h * h;
      mb *= rhoA * h / 420;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) me(kBend[i], kBend[j]) = mb(i, j);
      me(0, 0) = me(3, 3) = rhoA * h / 3;
      me(0, 3) = me(3, 0) = rhoA * h / 6;
    }
    // Centrifugal softening acts on the translational mass only (the HRZ rotary entries are a
    // lumping device, not a physical inertia of the Euler-Bernoulli beam).
    pc.mc = me;
    if (p.lumped_mass) pc.mc(2, 2) = pc.mc(5, 5) = 0;

    // Elastic stiffness: EA/h [1 -1; -1 1] and EI/h^3 [12 6h -12 6h; ...].
    Matrix6& ke = pc.ke;
    ke.setZero();
    Eigen::Matrix4d kb;
    kb << 12, 6 * h, -12, 6 * h,  //
        6 * h, 4 * h * h, -6 * h, 2 * h * h,  //
        -12, -6 * h, 12, -6 * h,  //
        6 * h, 2 * h * h, -6 * h, 4 * h * h;
    kb *= EI / (h * h * h);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) ke(kBend[i], kBend[j]) = kb(i, j);
    ke(0, 0) = ke(3, 3) = EA / h;
    ke(0, 3) = ke(3, 0) = -EA / h;

    // Geometric-stiffness moments and load integrals by 4-point Gauss (exact: degrees <= 6).
    for (auto& g : pc.g) g.setZero();
    pc.pu0.setZero(), pc.pu1.setZero(), pc.pv0.setZero(), pc.pv1.setZero();
    for (int q = 0; q < 4; ++q) {
      const double xi = kGaussX[q], w = kGaussW[q] * h, s = xi * h;
      const Eigen::Vector4d d = hermite_slope(xi, h), n = hermite(xi, h);
      const Eigen::Matrix4d dd = d * d.transpose();
      pc.g[0] += w * dd;
      pc.g[1] += w * s * dd;
      pc.g[2] += w * s * s * dd;
      for (int i = 0; i < 4; ++i) {
        pc.pv0[kBend[i]] += w * n[i];
        pc.pv1[kBend[i]] += w * s * n[i];
      }
      pc.pu0[0] += w * (1 - xi), pc.pu0[3] += w * xi;
      pc.pu1[0] += w * s * (1 - xi), pc.pu1[3] += w * s * xi;
    }
  }

  // Rigid inertia, and for a non-uniform link the mass left of each element's start.
  if (uniform_) {
    rigid_mass_ = m_;
    rigid_first_ = m_ * L_ / 2;
    rigid_second_ = m_ * L_ * L_ / 3;
  } else {
    rigid_mass_ = layout_.distributed_mass() + layout_.payload_mass();
    rigid_first_ = layout_.distributed_first_moment() + layout_.payload_first_moment();
    rigid_second_ = layout_.distributed_second_moment() + layout_.payload_second_moment();
    mass_left_.resize(ne_), moment_left_.resize(ne_);
    double mass = 0, moment = 0;
    std::size_t next = 0;  // payloads in ascending x
    const auto& pl = layout_.payloads();
    for (int e = 0; e < ne_; ++e) {
      if (e > 0) {  // the element before: its stretch [x_{e-1}, x_e]
        const Piece& pc = piece_[element_piece_[e - 1]];
        mass += pc.rhoA * (x_[e] - x_[e - 1]);
        moment += pc.rhoA * (x_[e] * x_[e] - x_[e - 1] * x_[e - 1]) / 2;
      }
      // Payloads on the element's start node or left of it (at the breaks, so on nodes).
      while (next < pl.size() && pl[next].x <= x_[e] + LinkLayout::kSamePoint * L_) {
        mass += pl[next].mass, moment += pl[next].mass * pl[next].x;
        ++next;
      }
      mass_left_[e] = mass, moment_left_[e] = moment;
    }
  }
  // Payloads on their nodes (every payload is on a break, every break on a node).
  for (const PointMass& pm : layout_.payloads()) {
    NodeMass nm;
    nm.node = static_cast<int>(std::min<Eigen::Index>(
        std::lower_bound(x_.data(), x_.data() + ne_ + 1, pm.x - LinkLayout::kSamePoint * L_) - x_.data(), ne_));
    nm.x = pm.x, nm.mass = pm.mass, nm.inertia = pm.inertia;
    node_mass_.push_back(nm);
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
  for (NodeMass& nm : node_mass_)
    for (int k = 0; k < 3; ++k) {
      const int d = 3 * nm.node + k, first = 3 * std::max(nm.node - 1, 0);
      nm.entry[k] = column_start[d] + (d - first);
    }
  // The interior elements assembled once (see the header).
  // M_c is M for the consistent mass (no array of its own then).
  for (auto* v : {&interior_m_, &interior_ke_, &interior_a0_, &interior_a1_, &interior_a2_}) v->assign(pattern_.size(), 0.0);
  if (p.lumped_mass) interior_mc_.assign(pattern_.size(), 0.0);
  if (!uniform_) interior_ca_.assign(pattern_.size(), 0.0), interior_cb_.assign(pattern_.size(), 0.0);
  for (int e = 1; e + 1 < ne_; ++e) {
    const Piece& pc = piece_[element_piece_[e]];
    const auto& g = pc.g;
    const double xe = x_[e];
    const Eigen::Matrix4d a0 = g[0], a1 = xe * g[0] + g[1], a2 = xe * xe * g[0] + 2 * xe * g[1] + g[2];
    Matrix6 A0 = Matrix6::Zero(), A1 = Matrix6::Zero(), A2 = Matrix6::Zero();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        A0(kBend[i], kBend[j]) = a0(i, j), A1(kBend[i], kBend[j]) = a1(i, j), A2(kBend[i], kBend[j]) = a2(i, j);
    const auto& pos = position_[e];
    for (int k = 0; k < 36; ++k) {
      interior_m_[pos[k]] += pc.me.data()[k];
      interior_ke_[pos[k]] += pc.ke.data()[k];
      if (p.lumped_mass) interior_mc_[pos[k]] += pc.mc.data()[k];
      interior_a0_[pos[k]] += A0.data()[k];
      interior_a1_[pos[k]] += A1.data()[k];
      interior_a2_[pos[k]] += A2.data()[k];
    }
    if (!uniform_) {  // T's correction acc_x da(s) - omega^2 db(s) (tension_correction())
      const double d = pc.rhoA - rhoA_;
      const double da0 = mass_left_[e] - rhoA_ * xe, da1 = d;
      const double db0 = moment_left_[e] - rhoA_ * xe * xe / 2, db1 = d * xe, db2 = d / 2;
      const Eigen::Matrix4d ca = da0 * g[0] + da1 * g[1], cb = db0 * g[0] + db1 * g[1] + db2 * g[2];
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          interior_ca_[pos[kBend[i] + 6 * kBend[j]]] += ca(i, j);
          interior_cb_[pos[kBend[i] + 6 * kBend[j]]] += cb(i, j);
        }
    }
  }
}

int HermiteFeBeam::node_section(int i) const {
  const int left = element_section(std::max(i - 1, 0)), right = element_section(std::min(i, ne_ - 1));
  return layout_.governing(left, right);
}

int HermiteFeBeam::element_at(double s) const {
  if (uniform_) return std::min(static_cast<int>(s / h_), ne_ - 1);
  const auto it = std::upper_bound(x_.data(), x_.data() + ne_ + 1, s);
  return std::clamp(static_cast<int>(it - x_.data()) - 1, 0, ne_ - 1);
}

Eigen::Vector3d HermiteFeBeam::tension_correction(int e) const {
  if (uniform_) return Eigen::Vector3d::Zero();
  // m(x_e + s) - rhoA_ x and S(x_e + s) - rhoA_ x^2 / 2 on the element, times acc_x and -omega^2.
  const double xe = x_[e], d = piece_[element_piece_[e]].rhoA - rhoA_;
  const double da0 = mass_left_[e] - rhoA_ * xe, da1 = d;
  const double db0 = moment_left_[e] - rhoA_ * xe * xe / 2, db1 = d * xe, db2 = d / 2;
  return {acc_geo_ * da0 - omega2_ * db0, acc_geo_ * da1 - omega2_ * db1, -omega2_ * db2};
}

double HermiteFeBeam::rigid_tension(double x) const {
  const double uniform_part = t0_ + x * (t1_ + x * t2_);
  if (uniform_) return uniform_part;
  const int e = element_at(x);
  const Eigen::Vector3d c = tension_correction(e);
  const double s = x - x_[e];
  return uniform_part + c[0] + s * (c[1] + s * c[2]);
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
    const int e = element_at(point_station_);
    const double he = element_length(e);
    const Eigen::Vector4d n = hermite((point_station_ - x_[e]) / he, he);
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
  const double acc_geo = geometric_ ? acc_x_ : 0.0;
  changed = changed || t0 != t0_ || t1 != t1_ || t2 != t2_ || omega2 != omega2_ || (!uniform_ && acc_geo != acc_geo_);
  t0_ = t0, t1_ = t1, t2_ = t2, omega2_ = omega2, acc_geo_ = acc_geo;
  return changed;
}

Eigen::Matrix4d HermiteFeBeam::step_stiffness(int e) const {
  Eigen::Matrix4d g = Eigen::Matrix4d::Zero();
  const double xe = x_[e], xf = x_[e + 1];
  for (const LinkCoupling::StationForce& f : station_forces_) {
    const double a = std::clamp(f.station, 0.0, L_);
    if (f.axial == 0 || f.carried || a >= xf) continue;
    if (a <= xe) {  // the whole element lies beyond the force: its tension is lower by f
      g -= f.axial * piece_[element_piece_[e]].g[0];
      continue;
    }
    // The part [a, x_{e+1}] of the element: 4-point Gauss on it (the integrand has degree 4).
    const double s0 = a - xe, len = xf - a, he = element_length(e);
    for (int q = 0; q < 4; ++q) {
      const double xi = (s0 + kGaussX[q] * len) / he;
      const Eigen::Vector4d d = hermite_slope(xi, he);
      g -= f.axial * kGaussW[q] * len * (d * d.transpose());
    }
  }
  return g;
}

HermiteFeBeam::Matrix6 HermiteFeBeam::element_varying_stiffness(int e) const {
  const Piece& pc = piece_[element_piece_[e]];
  Matrix6 k = -omega2_ * pc.mc;
  // T on the element as a0 + a1 s + a2 s^2, s from its start x_e.
  const double xe = x_[e];
  double a0 = t0_ + xe * (t1_ + xe * t2_), a1 = t1_ + 2 * t2_ * xe, a2 = t2_;
  if (!uniform_) {
    const Eigen::Vector3d c = tension_correction(e);
    a0 += c[0], a1 += c[1], a2 += c[2];
  }
  Eigen::Matrix4d g = a0 * pc.g[0] + a1 * pc.g[1] + a2 * pc.g[2];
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
  const Piece& pc = piece_[element_piece_[e]];
  Matrix6 h = (cM + cC * damp_a_) * pc.me + (cC * damp_b_ + cK) * pc.ke;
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
  const Piece& pc = piece_[element_piece_[e]];
  const double rhoA = pc.rhoA;
  // p_x = -rho A (R''.e_x - omega^2 x), p_y = -rho A (R''.e_y + alpha x), x = x_e + s. The
  // centrifugal load uses omega^2 even with the geometric stiffness off (it is a rigid load).
  const double px0 = -rhoA * (acc_x_ - omega_load2_ * xe), px1 = rhoA * omega_load2_;
  const double py0 = -rhoA * (acc_y_ + alpha_ * xe), py1 = -rhoA * alpha_;
  return px0 * pc.pu0 + px1 * pc.pu1 + py0 * pc.pv0 + py1 * pc.pv1;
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
  if (!uniform_ && cK != 0) {  // the stepped link's and payloads' tension
    const double wa = cK * acc_geo_, wb = -cK * omega2_;
    for (std::size_t k = 0; k < n; ++k) out[k] += wa * interior_ca_[k] + wb * interior_cb_[k];
  }
  for (const NodeMass& nm : node_mass_) {  // payloads: m on u and v (M and M_c), J on phi
    out[nm.entry[0]] += (wm + wc) * nm.mass;
    out[nm.entry[1]] += (wm + wc) * nm.mass;
    out[nm.entry[2]] += wm * nm.inertia;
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
  // Payloads: m I on the node's translations in any frame (rotation-invariant), J on its rotation.
  const double wm = cM + cC * damp_a_, wc = cK != 0 ? -omega2_ * cK : 0.0;
  for (const NodeMass& nm : node_mass_) {
    const int d = 3 * nm.node;
    y[d] += (wm + wc) * nm.mass * x[d];
    y[d + 1] += (wm + wc) * nm.mass * x[d + 1];
    y[d + 2] += wm * nm.inertia * x[d + 2];
  }
}

void HermiteFeBeam::load(Eigen::Ref<Eigen::VectorXd> f) const {
  f.setZero();
  for (int e = 0; e < ne_; ++e) f.segment<6>(3 * e) += element_load(e);  // chord frame
  if (point_force_ != 0) {
    const int e = element_at(point_station_);
    const double he = element_length(e);
    const Eigen::Vector4d n = hermite((point_station_ - x_[e]) / he, he);
    for (int i = 0; i < 4; ++i) f[3 * e + kBend[i]] += point_force_ * n[i];
  }
  for (const NodeMass& nm : node_mass_) {  // payloads' rigid d'Alembert loads, chord frame
    f[u_dof(nm.node)] -= nm.mass * (acc_x_ - omega_load2_ * nm.x);
    f[v_dof(nm.node)] -= nm.mass * (acc_y_ + alpha_ * nm.x);
    f[phi_dof(nm.node)] -= nm.inertia * alpha_;
  }
  for (const LinkCoupling::StationForce& sf : station_forces_) {  // applied loads: N_u(a), N_v(a)
    const double a = std::clamp(sf.station, 0.0, L_);
    const int e = element_at(a);
    const double he = element_length(e);
    const double xi = (a - x_[e]) / he;
    const Eigen::Vector4d n = hermite(xi, he);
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
  for (int e = 0; e < ne_; ++e) {
    const Piece& pc = piece_[element_piece_[e]];
    const double h = pc.h, EI = pc.EI;
    const Eigen::Vector4d k0 = hermite_curvature(0, h), k1 = hermite_curvature(1, h);
    const Eigen::Vector4d ve(c[v_dof(e)], c[phi_dof(e)], c[v_dof(e + 1)], c[phi_dof(e + 1)]);
    const double axial = pc.EA * (c[u_dof(e + 1)] - c[u_dof(e)]) / h;
    const double w_left = e == 0 ? 1.0 : 0.5, w_right = e == ne_ - 1 ? 1.0 : 0.5;
    out.moment[e] += w_left * EI * k0.dot(ve);
    out.moment[e + 1] += w_right * EI * k1.dot(ve);
    out.axial[e] += w_left * axial;
    out.axial[e + 1] += w_right * axial;
  }
}

}  // namespace flexlink
