#include "elements/LumpedFdLink.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/LinkLayout.hpp"

namespace flexlink {

// ---------------------------------------------------------------- output mapping

unsigned LumpedFdGeometry::output_fields_of() const {
  const bool c = fibres_, a = areas_;
  return kDeflection | kSlope | kMoment | kAxialForce | (c ? kStress : 0u) | (a ? kAxialStress : 0u) |
         (c && a ? kCombinedStress : 0u);
}

void LumpedFdGeometry::output_of(const LinkElement& e, Eigen::Ref<const Eigen::VectorXd> v, unsigned fields,
                                 StationOutput& out) const {
  fields &= output_fields_of();
  if (fields & kDeflection) out.deflection = v;
  if (fields & kSlope) {
    out.slope.resize(n_);
    for (int p = 0; p < n_; ++p) {  // neighbours x_{p-1}, x_{p+1}, or the hinges (v = 0)
      const double hl = h(p + 1), hr = h(p + 2);
      const double left = p > 0 ? v[p - 1] : 0.0, right = p + 1 < n_ ? v[p + 1] : 0.0;
      out.slope[p] = (hl * hl * (right - v[p]) + hr * hr * (v[p] - left)) / (hl * hr * (hl + hr));
    }
  }
  const bool need_moment = fields & (kMoment | kStress | kCombinedStress);
  if (need_moment) {
    out.moment.resize(n_);
    e.moment(v, out.moment);
  }
  const bool need_axial = fields & (kAxialForce | kAxialStress | kCombinedStress);
  if (need_axial) {
    out.axial_force.resize(n_);
    for (int p = 0; p < n_; ++p) out.axial_force[p] = -0.5 * (axial_[p] + axial_[p + 1]);
  }
  if (fields & kStress) out.stress = out.moment.cwiseProduct(stress_factor_);
  if (fields & kAxialStress) out.axial_stress = out.axial_force.cwiseQuotient(area_);
  if (fields & kCombinedStress) combined_stress(out.moment, out.axial_force, area_, stress_factor_, out);
}

// ---------------------------------------------------------------- shared grid and rigid loads

namespace {
// First and second moments of N equal masses at (2j-1) l about the start hinge.
double lumped_first_moment(double m, double L) { return m * L / 2; }
double lumped_second_moment(double m, double L, int n) {
  return m * L * L * (4.0 * n * n - 1.0) / (12.0 * n * n);
}
// Integral over [a, b] of the unit hat that rises from xl to xi and falls to xr.
double hat_integral(double xl, double xi, double xr, double a, double b) {
  double sum = 0;
  const double la = std::max(a, xl), lb = std::min(b, xi);
  if (lb > la) sum += ((lb - xl) * (lb - xl) - (la - xl) * (la - xl)) / (2 * (xi - xl));
  const double ra = std::max(a, xi), rb = std::min(b, xr);
  if (rb > ra) sum += ((xr - ra) * (xr - ra) - (xr - rb) * (xr - rb)) / (2 * (xr - xi));
  return sum;
}
}  // namespace

LumpedFdGeometry::LumpedFdGeometry(const LinkSpec& spec)
    : name_(spec.name), n_(0), length_(spec.length), mass_(spec.mass) {
  const LinkLayout layout(spec);
  const std::vector<LinkSection>& sec = layout.sections();
  const std::vector<int> cells = layout.distribute(spec.mass_points);
  // Stations piece by piece: equal cells, a point at each centre; a payload at the break after a
  // piece is a point of its own. `pending`: distance from the last grid point to the piece's start.
  std::vector<double> x, hs{0.0}, m;
  std::vector<int> section;
  double pending = 0;
  for (int p = 0; p < layout.pieces(); ++p) {
    const double a = layout.breaks()[p], b = layout.breaks()[p + 1];
    const int k = cells[p], s = layout.piece_section(p);
    const double half = (b - a) / (2 * k);
    const double piece_mass = (a == sec[s].x0 && b == sec[s].x1) ? sec[s].mass : sec[s].rhoA * (b - a);
    const double cell_mass = piece_mass / k;
    for (int j = 0; j < k; ++j) {
      x.push_back(a + (2 * j + 1) * half);
      hs.push_back(j == 0 ? pending + half : 2 * half);
      m.push_back(cell_mass);
      section.push_back(s);
    }
    pending = half;
    const int payload = layout.payload_at_break(p + 1);
    if (p + 1 < layout.pieces() && payload >= 0) {
      x.push_back(b);
      hs.push_back(pending);
      m.push_back(layout.payloads()[payload].mass);
      section.push_back(layout.governing(s, layout.piece_section(p + 1)));
      pending = 0;
    }
  }
  hs.push_back(pending);
  n_ = static_cast<int>(x.size());
  x_ = Eigen::Map<const Eigen::VectorXd>(x.data(), n_);
  h_ = Eigen::Map<const Eigen::VectorXd>(hs.data(), n_ + 2);
  m_ = Eigen::Map<const Eigen::VectorXd>(m.data(), n_);
  EI_.resize(n_), stress_factor_.resize(n_), area_.resize(n_);
  for (int p = 0; p < n_; ++p) {
    const LinkSection& own = sec[section[p]];
    stress_factor_[p] = own.stress_factor;
    area_[p] = own.area;
    // EI: the section's, unless a section boundary lies inside the point's hat (x_{p-1}, x_{p+1}):
    // then 1/EI_p = w_p * integral of hat / EI (docs/model.md, "Stepped links").
    const double xl = p > 0 ? x_[p - 1] : 0.0, xr = p + 1 < n_ ? x_[p + 1] : length_;
    bool inside = false;
    for (std::size_t s = 0; s + 1 < sec.size(); ++s) inside = inside || (sec[s].x1 > xl && sec[s].x1 < xr);
    if (!inside) {
      EI_[p] = own.EI;
      continue;
    }
    double flexibility = 0;
    for (const LinkSection& s : sec) flexibility += hat_integral(xl, x_[p], xr, s.x0, s.x1) / s.EI;
    EI_[p] = 1.0 / (w(p + 1) * flexibility);
  }
  fibres_ = layout.all_fibre_distances();
  areas_ = layout.all_areas();
  max_stress_factor_ = layout.max_stress_factor();
  // Rigid inertia: the points' own moments, the payloads on the hinges and every payload's J.
  if (layout.uniform()) {
    rigid_mass_ = mass_;
    rigid_first_ = lumped_first_moment(mass_, length_);
    rigid_second_ = lumped_second_moment(mass_, length_, n_);
  } else {
    rigid_mass_ = 0, rigid_first_ = 0, rigid_second_ = 0;
    for (int p = 0; p < n_; ++p) rigid_mass_ += m_[p], rigid_first_ += m_[p] * x_[p], rigid_second_ += m_[p] * x_[p] * x_[p];
    for (const PointMass& q : layout.payloads()) {
      rigid_second_ += q.inertia;
      if (q.x == 0 || q.x == length_) {  // not a point of the grid
        rigid_mass_ += q.mass, rigid_first_ += q.mass * q.x, rigid_second_ += q.mass * q.x * q.x;
        if (q.x == 0) start_payload_mass_ += q.mass;
      }
    }
  }
  // The couple -J theta'' of a payload at a: station moments g(x) = x/L - [x > a] per unit couple
  // (the pinned beam; -1/2 at a station on a itself, the mean of both sides), the load form B g.
  couple_moment_.setZero(n_);
  for (const PointMass& q : layout.payloads()) {
    if (q.inertia == 0) continue;
    couples_ = true;
    for (int p = 0; p < n_; ++p)
      couple_moment_[p] += q.inertia * (x_[p] / length_ - (x_[p] > q.x ? 1.0 : x_[p] == q.x ? 0.5 : 0.0));
  }
  couple_load_.setZero(n_);
  for (int p = 0; p < n_; ++p) {  // B with v = 0 on the hinges
    const double left = p > 0 ? couple_moment_[p - 1] : 0.0, right = p + 1 < n_ ? couple_moment_[p + 1] : 0.0;
    couple_load_[p] = (right - couple_moment_[p]) / h(p + 2) - (couple_moment_[p] - left) / h(p + 1);
  }
  ay_.setZero(n_);
  dx_.setZero(n_);
  axial_.setZero(n_ + 1);  // the output mapping may run before the first update()
}

void LumpedFdGeometry::rigid_loads(const LinkMotion& motion, const LinkCoupling& coupling) {
  const double c = std::cos(motion.theta), s = std::sin(motion.theta);
  const Eigen::Vector2d a0 = motion.origin_acc - motion.gravity;  // gravity as a frame acceleration -g
  const double acc_x = a0.x() * c + a0.y() * s;   // (R'' - g).e_x
  const double acc_y = -a0.x() * s + a0.y() * c;  // (R'' - g).e_y
  omega2_ = motion.omega * motion.omega;
  alpha_ = motion.alpha;
  start_moment_ = coupling.start_moment;
  point_force_ = coupling.point_force;
  point_station_ = std::clamp(coupling.point_station, 0.0, length_);
  axial_[0] = coupling.axial_start;
  if (start_payload_mass_ > 0) axial_[0] -= start_payload_mass_ * acc_x;  // its D_x, at x = 0
  for (int p = 0; p < n_; ++p) {
    ay_[p] = acc_y + x_[p] * motion.alpha;
    dx_[p] = -m_[p] * (acc_x - x_[p] * omega2_);
  }
  station_forces_ = coupling.station_forces;
  // An applied force's chord-x part at station a acts on every segment right of it: it joins the
  // chord force of the last mass point at or left of a (or the start's Q_O before x_1), so that
  // N_k, k >= the number of mass points at or left of a, carries it in both forms (a force at the
  // far hinge: none; on a slider or block at an end: the hinge force has it already).
  for (const LinkCoupling::StationForce& f : station_forces_) {
    if (!(f.station >= 0 && f.station < length_) || f.axial == 0 || f.carried) continue;
    const int k = static_cast<int>(std::upper_bound(x_.data(), x_.data() + n_, f.station) - x_.data());
    if (k == 0) axial_[0] += f.axial;
    else dx_[k - 1] += f.axial;
  }
  for (int p = 0; p < n_; ++p) axial_[p + 1] = axial_[p] + dx_[p];
}

LumpedFdGeometry::PointShare LumpedFdGeometry::point_share() const { return share(point_station_, point_force_); }

LumpedFdGeometry::PointShare LumpedFdGeometry::share(double station, double force) const {
  PointShare s;
  s.right = n_;  // the far hinge: a -1 here would pass load()'s `right < n_` and write f[-1]
  if (force == 0) return s;
  station = std::clamp(station, 0.0, length_);
  // k: number of stations at or left of the point; the point lies in [grid k, grid k+1] of the grid
  // 0, x_1..x_N, L (grid index 0 = start hinge, N+1 = far hinge).
  const int k = static_cast<int>(std::upper_bound(x_.data(), x_.data() + n_, station) - x_.data());
  const double left_x = k == 0 ? 0.0 : x_[k - 1];
  const double right_x = k == n_ ? length_ : x_[k];
  const double lambda = (right_x - station) / (right_x - left_x);
  s.left = k - 1;  // -1: the start hinge takes it
  s.right = k;     // n_: the far hinge takes it
  s.left_force = lambda * force;
  s.right_force = (1.0 - lambda) * force;
  return s;
}

// ---------------------------------------------------------------- load form (production)

LumpedFdLink::LumpedFdLink(const LinkSpec& spec)
    : LumpedFdGeometry(spec), kt_diag_(n_), kt_upper_(n_), ke_(n_, 5) {
  // B (difference of slopes, symmetric tridiagonal) at row p: lower, diagonal, upper.
  auto B = [&](int p, int q) -> double {
    if (q == p) return -(1.0 / h(p + 1) + 1.0 / h(p + 2));
    if (q == p + 1) return 1.0 / h(p + 2);
    if (q == p - 1) return 1.0 / h(p + 1);
    return 0.0;
  };
  ke_.setZero();
  for (int k = 0; k < n_; ++k) {  // K_e = EI sum_k B(:,k) w_k B(k,:)
    const double wk = EI_[k] * w(k + 1);
    for (int p = std::max(0, k - 1); p <= std::min(n_ - 1, k + 1); ++p)
      for (int q = std::max(0, k - 1); q <= std::min(n_ - 1, k + 1); ++q)
        ke_(p, q - p + 2) += B(p, k) * wk * B(k, q);
  }
  for (int p = 0; p < n_; ++p)
    for (int q = std::max(0, p - 2); q <= std::min(n_ - 1, p + 2); ++q)
      pattern_.emplace_back(q, p);  // column p, rows ascending; H is symmetric, so values() may run by rows
  kt_diag_.setZero();
  kt_upper_.setZero();
  ay_.setZero();
}


bool LumpedFdLink::update(const LinkMotion& motion, const LinkCoupling& coupling) {
  rigid_loads(motion, coupling);
  bool changed = std::exchange(first_update_, false);
  if (!geometric_) return changed;
  // Axial-force (P-delta) stiffness G(N) and centrifugal softening -m omega^2. Row p's left
  // coupling N_p / h_{p+1} is row p-1's right one: one division per row.
  double left = axial_[0] / h(1);
  for (int p = 0; p < n_; ++p) {
    const double right = axial_[p + 1] / h(p + 2);
    const double diag = -right - left - m_[p] * omega2_;
    left = right;
    changed = changed || diag != kt_diag_[p] || right != kt_upper_[p];
    kt_diag_[p] = diag;
    kt_upper_[p] = right;  // (p, p+1); unused for the last row
  }
  return changed;
}

// H is symmetric, so writing row p's band gives column p's entries in pattern order. Rows 2..n-3
// have all five entries: that loop is straight-line; the two rows at each end take the general one.
void LumpedFdLink::values(double cM, double cC, double cK, double* out) const {
  const double cmass = cM + cC * damp_a_;
  const double ce = cC * damp_b_ + cK;
  auto row = [&](int p, double* o) {
    for (int q = std::max(0, p - 2); q <= std::min(n_ - 1, p + 2); ++q) {
      double v = ce * ke_(p, q - p + 2);
      if (q == p) v += cmass * m_[p] + cK * kt_diag_[p];
      if (q == p + 1) v += cK * kt_upper_[p];
      if (q == p - 1) v += cK * kt_upper_[q];
      *o++ = v;
    }
    return o;
  };
  double* o = out;
  const int interior_end = n_ - 2;
  for (int p = 0; p < std::min(2, n_); ++p) o = row(p, o);
  for (int p = 2; p < interior_end; ++p, o += 5) {
    const double* k = &ke_(p, 0);
    o[0] = ce * k[0];
    o[1] = ce * k[1] + cK * kt_upper_[p - 1];
    o[2] = ce * k[2] + cmass * m_[p] + cK * kt_diag_[p];
    o[3] = ce * k[3] + cK * kt_upper_[p];
    o[4] = ce * k[4];
  }
  for (int p = std::max(2, interior_end); p < n_; ++p) o = row(p, o);
}

void LumpedFdLink::apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
                         Eigen::Ref<Eigen::VectorXd> y) const {
  const double cmass = cM + cC * damp_a_;
  const double ce = cC * damp_b_ + cK;
  if (ce == 0 && cK == 0) {  // mass only: diagonal
    for (int p = 0; p < n_; ++p) y[p] = (cmass * m_[p]) * x[p];
    return;
  }
  auto row = [&](int p) {
    double e = 0;
    for (int q = std::max(0, p - 2); q <= std::min(n_ - 1, p + 2); ++q) e += ke_(p, q - p + 2) * x[q];
    double t = kt_diag_[p] * x[p];
    if (p + 1 < n_) t += kt_upper_[p] * x[p + 1];
    if (p > 0) t += kt_upper_[p - 1] * x[p - 1];
    y[p] = (cmass * m_[p]) * x[p] + ce * e + cK * t;
  };
  const int interior_end = n_ - 2;
  for (int p = 0; p < std::min(2, n_); ++p) row(p);
  for (int p = 2; p < interior_end; ++p) {
    const double* k = &ke_(p, 0);
    const double e = k[0] * x[p - 2] + k[1] * x[p - 1] + k[2] * x[p] + k[3] * x[p + 1] + k[4] * x[p + 2];
    const double t = kt_upper_[p - 1] * x[p - 1] + kt_diag_[p] * x[p] + kt_upper_[p] * x[p + 1];
    y[p] = (cmass * m_[p]) * x[p] + ce * e + cK * t;
  }
  for (int p = std::max(2, interior_end); p < n_; ++p) row(p);
}

void LumpedFdLink::load(Eigen::Ref<Eigen::VectorXd> f) const {
  for (int p = 0; p < n_; ++p) f[p] = -m_[p] * ay_[p];
  if (couples_) f -= alpha_ * couple_load_;  // the payloads' couples -J theta
  f[0] -= start_moment_ / h(1);  // moment M(0) at the start hinge enters the first row only
  const PointShare ps = point_share();  // shares on the hinges go straight into the supports
  if (ps.left >= 0 && ps.left < n_) f[ps.left] += ps.left_force;
  if (ps.right >= 0 && ps.right < n_) f[ps.right] += ps.right_force;
  for (const LinkCoupling::StationForce& sf : station_forces_) {  // applied loads, shared alike
    const PointShare as = share(sf.station, sf.transverse);
    if (as.left >= 0 && as.left < n_) f[as.left] += as.left_force;
    if (as.right >= 0 && as.right < n_) f[as.right] += as.right_force;
  }
}

void LumpedFdLink::moment(Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> out) const {
  for (int p = 0; p < n_; ++p) {
    const double left = p > 0 ? v[p - 1] : 0.0;
    const double right = p + 1 < n_ ? v[p + 1] : 0.0;
    out[p] = EI_[p] * w(p + 1) * ((right - v[p]) / h(p + 2) - (v[p] - left) / h(p + 1));
  }
}

// ---------------------------------------------------------------- moment form (reference)

LumpedFdMomentLink::LumpedFdMomentLink(const LinkSpec& spec)
    : LumpedFdGeometry(spec),
      green_(n_, n_),
      M_(n_, n_),
      Ke_(n_, n_),
      Kt_(n_, n_),
      F_(n_) {
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j)
      green_(i, j) = x_[i] * (x_[j] / length_ - 1.0) + std::max(x_[i] - x_[j], 0.0);
  for (int j = 0; j < n_; ++j) M_.col(j) = green_.col(j) * m_[j];
  Ke_.setZero();  // EI D2: seed (35)-(37)
  for (int p = 0; p < n_; ++p) {
    Ke_(p, p) = -EI_[p] * w(p + 1) * (1.0 / h(p + 1) + 1.0 / h(p + 2));
    if (p + 1 < n_) Ke_(p, p + 1) = EI_[p] * w(p + 1) / h(p + 2);
    if (p > 0) Ke_(p, p - 1) = EI_[p] * w(p + 1) / h(p + 1);
  }
  for (int q = 0; q < n_; ++q)
    for (int p = 0; p < n_; ++p) pattern_.emplace_back(p, q);  // column-major
  Kt_.setZero();
  F_.setZero();
}


bool LumpedFdMomentLink::update(const LinkMotion& motion, const LinkCoupling& coupling) {
  rigid_loads(motion, coupling);
  bool changed = std::exchange(first_update_, false);
  // EI D2 v - M_i(v'', v) = 0 with M_i = x_i P_O - v_i Q_O + sum_{j<i} (x_i-x_j) D_yj
  //   - sum_{j<i} (v_i - v_j) D_xj + M(0) (1 - x_i/L)   (seed 38-40, P_O from seed 11 corrected).
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; geometric_ && j < n_; ++j) {
      double k = -omega2_ * green_(i, j) * m_[j] + x_[i] / length_ * dx_[j];
      if (j < i) k -= dx_[j];
      if (j == i) k += axial_[i];  // Q_O + sum_{j<i} D_xj
      changed = changed || k != Kt_(i, j);
      Kt_(i, j) = k;
    }
    F_[i] = start_moment_ * (1.0 - x_[i] / length_);
    // Point force W at a: its exact pinned-beam moment G(x_i, a) W.
    const double a = point_station_;
    F_[i] += point_force_ * (x_[i] * (a / length_ - 1.0) + std::max(x_[i] - a, 0.0));
    for (const LinkCoupling::StationForce& sf : station_forces_) {  // applied loads, likewise
      const double b = std::clamp(sf.station, 0.0, length_);
      F_[i] += sf.transverse * (x_[i] * (b / length_ - 1.0) + std::max(x_[i] - b, 0.0));
    }
  }
  F_.noalias() -= M_ * ay_;
  if (couples_) F_ -= alpha_ * couple_moment_;  // the payloads' couples -J theta
  return changed;
}

void LumpedFdMomentLink::values(double cM, double cC, double cK, double* out) const {
  const double cm = cM + cC * damp_a_;
  const double ce = cC * damp_b_ + cK;
  std::size_t k = 0;
  for (int q = 0; q < n_; ++q)
    for (int p = 0; p < n_; ++p) out[k++] = cm * M_(p, q) + ce * Ke_(p, q) + cK * Kt_(p, q);
}

void LumpedFdMomentLink::apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
                               Eigen::Ref<Eigen::VectorXd> y) const {
  y.noalias() = (cM + cC * damp_a_) * (M_ * x);
  y.noalias() += (cC * damp_b_ + cK) * (Ke_ * x);
  y.noalias() += cK * (Kt_ * x);
}

void LumpedFdMomentLink::load(Eigen::Ref<Eigen::VectorXd> f) const { f = F_; }

void LumpedFdMomentLink::moment(Eigen::Ref<const Eigen::VectorXd> v,
                                Eigen::Ref<Eigen::VectorXd> out) const {
  out.noalias() = Ke_ * v;
}

}  // namespace flexlink
