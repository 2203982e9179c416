#include "elements/LumpedFdLink.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace flexlink {

// ---------------------------------------------------------------- output mapping

unsigned LumpedFdGeometry::output_fields_of() const {
  const bool c = stress_factor_ > 0, a = area_ > 0;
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
  if (fields & kStress) out.stress = out.moment * stress_factor_;
  if (fields & kAxialStress) out.axial_stress = out.axial_force / area_;
  if (fields & kCombinedStress) combined_stress(out.moment, out.axial_force, area_, stress_factor_, out);
}

// ---------------------------------------------------------------- shared grid and rigid loads

LumpedFdGeometry::LumpedFdGeometry(const LinkSpec& spec)
    : name_(spec.name),
      n_(spec.mass_points),
      length_(spec.length),
      mass_(spec.mass),
      half_spacing_(spec.length / (2.0 * spec.mass_points)),
      point_mass_(spec.mass / spec.mass_points),
      EI_(spec.E * spec.I),
      stress_factor_(spec.fibre_distance / spec.I),
      area_(spec.area),
      x_(spec.mass_points),
      ay_(spec.mass_points),
      axial_(spec.mass_points + 1),
      dx_(spec.mass_points) {
  for (int p = 0; p < n_; ++p) x_[p] = (2 * p + 1) * half_spacing_;
  axial_.setZero();  // the output mapping may run before the first update()
}

void LumpedFdGeometry::rigid_loads(const LinkMotion& motion, const LinkCoupling& coupling) {
  const double c = std::cos(motion.theta), s = std::sin(motion.theta);
  const Eigen::Vector2d a0 = motion.origin_acc - motion.gravity;  // gravity as a frame acceleration -g
  const double acc_x = a0.x() * c + a0.y() * s;   // (R'' - g).e_x
  const double acc_y = -a0.x() * s + a0.y() * c;  // (R'' - g).e_y
  omega2_ = motion.omega * motion.omega;
  start_moment_ = coupling.start_moment;
  point_force_ = coupling.point_force;
  point_station_ = std::clamp(coupling.point_station, 0.0, length_);
  axial_[0] = coupling.axial_start;
  for (int p = 0; p < n_; ++p) {
    ay_[p] = acc_y + x_[p] * motion.alpha;
    dx_[p] = -point_mass_ * (acc_x - x_[p] * omega2_);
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

namespace {
// First and second moments of N equal masses at (2j-1) l about the start hinge.
double lumped_first_moment(double m, double L) { return m * L / 2; }
double lumped_second_moment(double m, double L, int n) {
  return m * L * L * (4.0 * n * n - 1.0) / (12.0 * n * n);
}
}  // namespace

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
    const double wk = EI_ * w(k + 1);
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

double LumpedFdLink::first_moment() const { return lumped_first_moment(mass_, length_); }
double LumpedFdLink::second_moment() const { return lumped_second_moment(mass_, length_, n_); }

bool LumpedFdLink::update(const LinkMotion& motion, const LinkCoupling& coupling) {
  rigid_loads(motion, coupling);
  bool changed = std::exchange(first_update_, false);
  if (!geometric_) return changed;
  // Axial-force (P-delta) stiffness G(N) and centrifugal softening -m omega^2. Row p's left
  // coupling N_p / h_{p+1} is row p-1's right one: one division per row.
  double left = axial_[0] / h(1);
  for (int p = 0; p < n_; ++p) {
    const double right = axial_[p + 1] / h(p + 2);
    const double diag = -right - left - point_mass_ * omega2_;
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
  const double cm = (cM + cC * damp_a_) * point_mass_;
  const double ce = cC * damp_b_ + cK;
  auto row = [&](int p, double* o) {
    for (int q = std::max(0, p - 2); q <= std::min(n_ - 1, p + 2); ++q) {
      double v = ce * ke_(p, q - p + 2);
      if (q == p) v += cm + cK * kt_diag_[p];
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
    o[2] = ce * k[2] + cm + cK * kt_diag_[p];
    o[3] = ce * k[3] + cK * kt_upper_[p];
    o[4] = ce * k[4];
  }
  for (int p = std::max(2, interior_end); p < n_; ++p) o = row(p, o);
}

void LumpedFdLink::apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
                         Eigen::Ref<Eigen::VectorXd> y) const {
  const double cm = (cM + cC * damp_a_) * point_mass_;
  const double ce = cC * damp_b_ + cK;
  if (ce == 0 && cK == 0) {  // mass only: diagonal
    y = cm * x;
    return;
  }
  auto row = [&](int p) {
    double e = 0;
    for (int q = std::max(0, p - 2); q <= std::min(n_ - 1, p + 2); ++q) e += ke_(p, q - p + 2) * x[q];
    double t = kt_diag_[p] * x[p];
    if (p + 1 < n_) t += kt_upper_[p] * x[p + 1];
    if (p > 0) t += kt_upper_[p - 1] * x[p - 1];
    y[p] = cm * x[p] + ce * e + cK * t;
  };
  const int interior_end = n_ - 2;
  for (int p = 0; p < std::min(2, n_); ++p) row(p);
  for (int p = 2; p < interior_end; ++p) {
    const double* k = &ke_(p, 0);
    const double e = k[0] * x[p - 2] + k[1] * x[p - 1] + k[2] * x[p] + k[3] * x[p + 1] + k[4] * x[p + 2];
    const double t = kt_upper_[p - 1] * x[p - 1] + kt_diag_[p] * x[p] + kt_upper_[p] * x[p + 1];
    y[p] = cm * x[p] + ce * e + cK * t;
  }
  for (int p = std::max(2, interior_end); p < n_; ++p) row(p);
}

void LumpedFdLink::load(Eigen::Ref<Eigen::VectorXd> f) const {
  for (int p = 0; p < n_; ++p) f[p] = -point_mass_ * ay_[p];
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
    out[p] = EI_ * w(p + 1) * ((right - v[p]) / h(p + 2) - (v[p] - left) / h(p + 1));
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
  M_ = green_ * point_mass_;
  Ke_.setZero();  // EI D2: seed (35)-(37)
  for (int p = 0; p < n_; ++p) {
    Ke_(p, p) = -EI_ * w(p + 1) * (1.0 / h(p + 1) + 1.0 / h(p + 2));
    if (p + 1 < n_) Ke_(p, p + 1) = EI_ * w(p + 1) / h(p + 2);
    if (p > 0) Ke_(p, p - 1) = EI_ * w(p + 1) / h(p + 1);
  }
  for (int q = 0; q < n_; ++q)
    for (int p = 0; p < n_; ++p) pattern_.emplace_back(p, q);  // column-major
  Kt_.setZero();
  F_.setZero();
}

double LumpedFdMomentLink::first_moment() const { return lumped_first_moment(mass_, length_); }
double LumpedFdMomentLink::second_moment() const {
  return lumped_second_moment(mass_, length_, n_);
}

bool LumpedFdMomentLink::update(const LinkMotion& motion, const LinkCoupling& coupling) {
  rigid_loads(motion, coupling);
  bool changed = std::exchange(first_update_, false);
  // EI D2 v - M_i(v'', v) = 0 with M_i = x_i P_O - v_i Q_O + sum_{j<i} (x_i-x_j) D_yj
  //   - sum_{j<i} (v_i - v_j) D_xj + M(0) (1 - x_i/L)   (seed 38-40, P_O from seed 11 corrected).
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; geometric_ && j < n_; ++j) {
      double k = -omega2_ * green_(i, j) * point_mass_ + x_[i] / length_ * dx_[j];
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
