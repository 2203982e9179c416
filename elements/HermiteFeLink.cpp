#include "elements/HermiteFeLink.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/Error.hpp"

namespace flexlink {

namespace {

HermiteFeProperties properties_of(const LinkSpec& spec) {
  if (spec.elements < 1) throw Error("hermite_fe link '" + spec.name + "': needs elements >= 1");
  bool areas = spec.area > 0;
  for (const LinkSegment& s : spec.segments) areas = areas && s.area > 0;
  if (!areas)
    throw InputError(spec.where.empty() ? spec.name : spec.where,
                     "hermite_fe link '" + spec.name + "' needs the section's area (axial stiffness EA)");
  HermiteFeProperties p;
  p.length = spec.length;
  p.E = spec.E;
  p.area = spec.area;
  p.I = spec.I;
  p.mass = spec.mass;
  p.fibre_distance = spec.fibre_distance;
  p.elements = spec.elements;
  p.lumped_mass = spec.lumped_mass;
  p.segments = spec.segments;
  p.payloads = spec.payloads;
  return p;
}

}  // namespace

HermiteFeLink::HermiteFeLink(const LinkSpec& spec)
    : name_(spec.name), beam_(properties_of(spec)) {
  build_sections();
  build_reduction();
}

void HermiteFeLink::build_sections() {
  const LinkLayout& layout = beam_.layout();
  stress_factor_ = layout.max_stress_factor();
  node_stress_factor_.resize(beam_.nodes());
  node_area_.resize(beam_.nodes());
  for (int i = 0; i < beam_.nodes(); ++i) {
    const LinkSection& s = layout.sections()[beam_.node_section(i)];
    node_stress_factor_[i] = s.stress_factor;
    node_area_[i] = s.area;
  }
}

void HermiteFeLink::set_lumped_mass(bool lumped) {
  HermiteFeProperties p = beam_.properties();
  p.lumped_mass = lumped;
  beam_ = HermiteFeBeam(p);
  build_sections();
  build_reduction();
}

void HermiteFeLink::set_slot_support(bool on) {
  const double L = beam_.length();
  beam_.set_moving_support(on ? kSupportFactor * 48 * beam_.EI() / (L * L * L) : 0.0);
}

void HermiteFeLink::set_ends(const HermiteFeEnd& start, const HermiteFeEnd& end) {
  ends_[0] = start;
  ends_[1] = end;
  build_reduction();
}

void HermiteFeLink::build_reduction() {
  const int n = beam_.dofs(), last = beam_.nodes() - 1;
  std::vector<char> keep(n, 1);
  for (int w = 0; w < 2; ++w) {
    const int node = w == 0 ? 0 : last;
    const HermiteFeEnd& e = ends_[w];
    if (e.translation == HermiteFeEnd::Translation::fixed) keep[HermiteFeBeam::u_dof(node)] = 0;
    if (e.translation != HermiteFeEnd::Translation::shared) keep[HermiteFeBeam::v_dof(node)] = 0;
    if (e.rotation_fixed) keep[HermiteFeBeam::phi_dof(node)] = 0;
  }
  kept_.clear();
  std::vector<int> local(n, -1);
  for (int d = 0; d < n; ++d)
    if (keep[d]) local[d] = static_cast<int>(kept_.size()), kept_.push_back(d);
  pattern_.clear();
  from_beam_.clear();
  const auto& bp = beam_.pattern();
  for (std::size_t k = 0; k < bp.size(); ++k) {
    const int r = local[bp[k].first], c = local[bp[k].second];
    if (r < 0 || c < 0) continue;
    pattern_.emplace_back(r, c);
    from_beam_.push_back(static_cast<int>(k));
  }
  for (int w = 0; w < 2; ++w) {
    slide_dof_[w] = -1;
    if (ends_[w].translation == HermiteFeEnd::Translation::slide && ends_[w].slide_mass > 0)
      slide_dof_[w] = local[HermiteFeBeam::u_dof(w == 0 ? 0 : last)];
    slide_entry_[w] = -1;
    for (std::size_t k = 0; k < pattern_.size(); ++k)
      if (slide_dof_[w] >= 0 && pattern_[k] == std::make_pair(slide_dof_[w], slide_dof_[w])) slide_entry_[w] = static_cast<int>(k);
  }
  scratch_.resize(bp.size());
  full_x_.setZero(n);
  full_y_.setZero(n);
}

int HermiteFeLink::translation_dof(int which, int axis) const {
  const HermiteFeEnd& e = ends_[which];
  const int node = which == 0 ? 0 : beam_.nodes() - 1;
  int beam_dof = -1;
  if (e.translation == HermiteFeEnd::Translation::shared) beam_dof = 3 * node + axis;
  if (e.translation == HermiteFeEnd::Translation::slide && axis == 0) beam_dof = HermiteFeBeam::u_dof(node);
  if (beam_dof < 0) return -1;
  const auto it = std::lower_bound(kept_.begin(), kept_.end(), beam_dof);
  return static_cast<int>(it - kept_.begin());
}

double HermiteFeLink::guide(int which) const {
  const HermiteFeEnd& e = ends_[which];
  return e.guide_link ? e.guide_link->chord_angle() : e.guide_angle;
}

void HermiteFeLink::set_damping(double a, double b) {
  damp_a_ = a;
  beam_.set_damping(a, b);
}

bool HermiteFeLink::update(const LinkMotion& motion, const LinkCoupling& coupling) {
  theta_ = motion.theta;
  // Frames of the end translations, as angles from the chord: global (shared), the guide (slide).
  double beta[2] = {0, 0};
  for (int w = 0; w < 2; ++w) {
    if (ends_[w].translation == HermiteFeEnd::Translation::shared) beta[w] = -motion.theta;
    if (ends_[w].translation == HermiteFeEnd::Translation::slide) beta[w] = guide(w) - motion.theta;
  }
  bool changed = beam_.update(motion, coupling);
  // The end rotations enter every matrix: a change of the chord angle, or of a guide link's (updated
  // before this one, see the header), changes H.
  beam_.set_end_frames(beta[0], beta[1]);
  changed = changed || beta[0] != last_beta_[0] || beta[1] != last_beta_[1];
  last_beta_[0] = beta[0], last_beta_[1] = beta[1];
  // d'Alembert load of a slider mass on its guide: -m ((a_end - g) . e_guide), a_end the end's rigid
  // acceleration, R'' at the start and R'' + L (alpha e_y - omega^2 e_x) at the far end.
  const Eigen::Vector2d ex(std::cos(motion.theta), std::sin(motion.theta)), ey(-ex.y(), ex.x());
  for (int w = 0; w < 2; ++w) {
    slide_load_[w] = 0;
    if (slide_dof_[w] < 0) continue;
    Eigen::Vector2d acc = motion.origin_acc - motion.gravity;  // and its weight
    if (w == 1) acc += length() * (motion.alpha * ey - motion.omega * motion.omega * ex);
    const double g = guide(w);
    slide_load_[w] = -ends_[w].slide_mass * acc.dot(Eigen::Vector2d(std::cos(g), std::sin(g)));
  }
  return changed;
}

void HermiteFeLink::set_hinge_forces(const std::vector<Eigen::Vector2d>& hinge_force) {
  for (int w = 0; w < 2; ++w) {
    end_force_[w].setZero();
    for (const auto& [index, sign] : ends_[w].hinge_loads)
      if (index >= 0 && index < static_cast<int>(hinge_force.size())) end_force_[w] += sign * hinge_force[index];
  }
}

void HermiteFeLink::values(double cM, double cC, double cK, double* out) const {
  beam_.values(cM, cC, cK, scratch_.data());
  for (std::size_t k = 0; k < from_beam_.size(); ++k) out[k] = scratch_[from_beam_[k]];
  for (int w = 0; w < 2; ++w)
    if (slide_entry_[w] >= 0) out[slide_entry_[w]] += (cM + cC * damp_a_) * ends_[w].slide_mass;
}

Eigen::VectorXd HermiteFeLink::expand(Eigen::Ref<const Eigen::VectorXd> local) const {
  Eigen::VectorXd full = Eigen::VectorXd::Zero(beam_.dofs());
  for (std::size_t i = 0; i < kept_.size(); ++i) full[kept_[i]] = local[i];
  return full;
}

void HermiteFeLink::apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
                          Eigen::Ref<Eigen::VectorXd> y) const {
  full_x_.setZero();
  for (std::size_t i = 0; i < kept_.size(); ++i) full_x_[kept_[i]] = x[i];
  beam_.apply(cM, cC, cK, full_x_, full_y_);
  for (std::size_t i = 0; i < kept_.size(); ++i) y[i] = full_y_[kept_[i]];
  for (int w = 0; w < 2; ++w)
    if (slide_dof_[w] >= 0) y[slide_dof_[w]] += (cM + cC * damp_a_) * ends_[w].slide_mass * x[slide_dof_[w]];
}

void HermiteFeLink::load(Eigen::Ref<Eigen::VectorXd> f) const {
  beam_.load(full_y_);
  for (std::size_t i = 0; i < kept_.size(); ++i) f[i] = full_y_[kept_[i]];
  for (int w = 0; w < 2; ++w)
    if (slide_dof_[w] >= 0) f[slide_dof_[w]] += slide_load_[w];
  // A rigid member's force on the end, on its kept translations: the work F . d of the end's
  // displacement d (global DOFs of a shared end; the one along the guide of a slide end).
  for (int w = 0; w < 2; ++w) {
    if (ends_[w].hinge_loads.empty()) continue;
    const Eigen::Vector2d& F = end_force_[w];
    if (ends_[w].translation == HermiteFeEnd::Translation::shared) {
      f[translation_dof(w, 0)] += F.x();
      f[translation_dof(w, 1)] += F.y();
    } else if (ends_[w].translation == HermiteFeEnd::Translation::slide) {
      const double g = guide(w);
      f[translation_dof(w, 0)] += F.dot(Eigen::Vector2d(std::cos(g), std::sin(g)));
    }
  }
}

unsigned HermiteFeLink::output_fields() const {
  return kDeflection | kSlope | kMoment | kAxialForce | kAxialStress | (stress_factor_ > 0 ? kStress | kCombinedStress : 0u);
}

void HermiteFeLink::output(Eigen::Ref<const Eigen::VectorXd> dofs, unsigned fields, StationOutput& out) const {
  HermiteFeBeam::NodalOutput n;
  beam_.nodal_output(expand(dofs), n);
  if (fields & kDeflection) out.deflection = n.deflection;
  if (fields & kSlope) out.slope = n.slope;
  if (fields & kMoment) out.moment = n.moment;
  if (fields & kAxialForce) out.axial_force = n.axial;
  // Bending alone, M c / I as lumped_fd's (so the two models' stress columns compare); the axial
  // part N / A is its own field, and both together are the combined extreme-fibre stresses.
  // A stepped link: each node's own section (at a step, the one LinkLayout::governing picks).
  if ((fields & kStress) && stress_factor_ > 0) out.stress = n.moment.cwiseProduct(node_stress_factor_);
  if (fields & kAxialStress) out.axial_stress = n.axial.cwiseQuotient(node_area_);
  if ((fields & kCombinedStress) && stress_factor_ > 0)
    combined_stress(n.moment, n.axial, node_area_, node_stress_factor_, out);
}

bool HermiteFeLink::hinge_displacement(Eigen::Ref<const Eigen::VectorXd> dofs, int which, Eigen::Vector2d& out) const {
  const HermiteFeEnd& e = ends_[which];
  if (e.translation == HermiteFeEnd::Translation::fixed) return false;
  const int node = which == 0 ? 0 : beam_.nodes() - 1;
  const Eigen::VectorXd full = expand(dofs);
  if (e.translation == HermiteFeEnd::Translation::shared) {  // the global frame (beta = -theta)
    out = full.segment<2>(HermiteFeBeam::u_dof(node));
    return true;
  }
  const double g = guide(which);  // slide: the one translation along the guide
  out = full[HermiteFeBeam::u_dof(node)] * Eigen::Vector2d(std::cos(g), std::sin(g));
  return true;
}

void HermiteFeLink::moment(Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> out) const {
  HermiteFeBeam::NodalOutput n;
  beam_.nodal_output(expand(v), n);
  out = n.moment;
}

}  // namespace flexlink
