#include "model/ElasticModel.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/Error.hpp"

namespace flexlink {

namespace {
DofMap block_numbering(const std::vector<std::unique_ptr<LinkElement>>& elements) {
  DofMap map;
  for (const auto& e : elements) map.add_element(e->dofs());
  return map;
}
}  // namespace

ElasticModel::ElasticModel(std::shared_ptr<const Mechanism> mechanism, std::vector<std::unique_ptr<LinkElement>> elements,
                           double a, double b, bool geometric_stiffness)
    : ElasticModel(mechanism, std::move(elements), DofMap(), a, b, geometric_stiffness) {}

ElasticModel::ElasticModel(std::shared_ptr<const Mechanism> mechanism, std::vector<std::unique_ptr<LinkElement>> elements,
                           DofMap dofs, double a, double b, bool geometric_stiffness)
    : mechanism_(std::move(mechanism)), elements_(std::move(elements)), dofs_(std::move(dofs)), damped_(a != 0 || b != 0), damp_a_(a), damp_b_(b) {
  if (dofs_.elements() == 0 && !elements_.empty()) dofs_ = block_numbering(elements_);
  const int count = static_cast<int>(elements_.size());
  if (!mechanism_ || mechanism_->link_count() != count || dofs_.elements() != count)
    throw Error("elastic model: the mechanism, the elements and the DOF map must have one entry per link");
  std::vector<Eigen::Triplet<double, int>> triplets;
  std::size_t largest = 0;
  for (int k = 0; k < count; ++k) {
    LinkElement& e = *elements_[k];
    if (dofs_.local_count(k) != e.dofs()) throw Error("elastic model: the DOF map disagrees with element " + e.name());
    e.set_damping(a, b);
    e.set_geometric_stiffness(geometric_stiffness);
    symmetric_ = symmetric_ && e.is_symmetric();
    mass_diagonal_ = mass_diagonal_ && e.mass_is_diagonal();
    const std::vector<int>& idx = dofs_.indices(k);
    for (const auto& [i, j] : e.pattern()) triplets.emplace_back(idx[i], idx[j], 0.0);
    largest = std::max(largest, e.pattern().size());
  }
  const int n = dofs_.size();
  pattern_.resize(n, n);
  pattern_.setFromTriplets(triplets.begin(), triplets.end());
  pattern_.makeCompressed();
  position_.resize(count);
  std::vector<int> writers(static_cast<std::size_t>(pattern_.nonZeros()), 0);
  for (int k = 0; k < count; ++k) {
    const std::vector<int>& idx = dofs_.indices(k);
    for (const auto& [i, j] : elements_[k]->pattern()) {
      const int col = idx[j];
      const int* begin = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[col];
      const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[col + 1];
      const int p = static_cast<int>(std::lower_bound(begin, end, idx[i]) - pattern_.innerIndexPtr());
      position_[k].push_back(p);
      ++writers[p];
    }
  }
  shared_value_.assign(writers.size(), 0);
  for (std::size_t p = 0; p < writers.size(); ++p)
    if (writers[p] > 1) shared_value_[p] = 1, shared_values_.push_back(static_cast<int>(p));
  for (int k = 0; k < count; ++k) {
    const std::vector<int>& pos = position_[k];
    bool consecutive = !pos.empty();
    for (std::size_t q = 0; q < pos.size() && consecutive; ++q)
      consecutive = pos[q] == pos[0] + static_cast<int>(q) && !shared_value_[pos[q]];
    contiguous_.push_back(consecutive ? pos[0] : -1);
    const int first = dofs_.consecutive_from(k);
    simple_.push_back(first >= 0 && dofs_.exclusive(k));
    first_.push_back(simple_.back() ? first : -1);
    all_simple_ = all_simple_ && simple_.back();
  }
  scratch_.resize(largest);
  mass0_ = stiffness0_ = pattern_;
  assemble(1.0, 0.0, 0.0, mass0_);
  assemble(0.0, 0.0, 1.0, stiffness0_);
}

bool ElasticModel::constant_part(double cM, double cC, double cK, SparseMatrix& H) const {
  const double cm = cM + cC * damp_a_, ce = cK + cC * damp_b_;
  const double *m = mass0_.valuePtr(), *k = stiffness0_.valuePtr();
  double* h = H.valuePtr();
  for (Eigen::Index q = 0; q < mass0_.nonZeros(); ++q) h[q] = cm * m[q] + ce * k[q];
  return true;
}

void ElasticModel::set_time(double t) {
  mechanism_->evaluate(t, rigid_);
  update_elements();
}

void ElasticModel::set_drive(const DriveValue& drive) {
  mechanism_->evaluate(drive, rigid_);
  update_elements();
}

void ElasticModel::update_elements() {
  bool changed = false;
  for (int k = 0; k < element_count(); ++k) {
    // A finite-element link whose end meets a rigid member takes that member's hinge force there.
    elements_[k]->set_hinge_forces(rigid_.hinge_force);
    changed = elements_[k]->update(rigid_.motion[k], rigid_.coupling[k]) || changed;
  }
  if (changed) ++revision_;
}

void ElasticModel::assemble(double cM, double cC, double cK, SparseMatrix& H) const {
  double* values = H.valuePtr();
  for (int p : shared_values_) values[p] = 0.0;
  for (int k = 0; k < element_count(); ++k) {
    const LinkElement& e = *elements_[k];
    if (contiguous_[k] >= 0) {  // the element's block is a run of H's values, its own
      e.values(cM, cC, cK, values + contiguous_[k]);
      continue;
    }
    e.values(cM, cC, cK, scratch_.data());
    const std::vector<int>& pos = position_[k];
    for (std::size_t q = 0; q < pos.size(); ++q) {
      if (shared_value_[pos[q]])
        values[pos[q]] += scratch_[q];
      else
        values[pos[q]] = scratch_[q];
    }
  }
}

void ElasticModel::apply(double cM, double cC, double cK, const Vector& x, Vector& y) const {
  y.resize(size());
  if (!all_simple_) y.setZero();
  for (int k = 0; k < element_count(); ++k) {
    const LinkElement& e = *elements_[k];
    const int n = e.dofs();
    if (simple_[k]) {
      const int off = first_[k];
      e.apply(cM, cC, cK, x.segment(off, n), y.segment(off, n));
      continue;
    }
    local_values(k, x, xs_);
    ys_.resize(n);
    e.apply(cM, cC, cK, xs_, ys_);
    add_local(k, ys_, y);
  }
}

void ElasticModel::mass_diagonal(Vector& d) const {
  if (ones_.size() != size()) ones_ = Vector::Ones(size());
  apply(1.0, 0.0, 0.0, ones_, d);
}

void ElasticModel::load(Vector& F) const {
  F.resize(size());
  if (!all_simple_) F.setZero();
  for (int k = 0; k < element_count(); ++k) {
    const LinkElement& e = *elements_[k];
    const int n = e.dofs();
    if (simple_[k]) {
      e.load(F.segment(first_[k], n));
      continue;
    }
    ys_.resize(n);
    e.load(ys_);
    add_local(k, ys_, F);
  }
}

void ElasticModel::local_values(int k, const Vector& u, Eigen::VectorXd& out) const {
  const int n = elements_[k]->dofs();
  if (simple_[k]) {
    out = u.segment(first_[k], n);
    return;
  }
  const std::vector<int>& idx = dofs_.indices(k);
  out.resize(n);
  for (int i = 0; i < n; ++i) out[i] = u[idx[i]];
}

void ElasticModel::add_local(int k, const Eigen::VectorXd& local, Vector& global) const {
  const std::vector<int>& idx = dofs_.indices(k);
  for (Eigen::Index i = 0; i < local.size(); ++i) global[idx[i]] += local[i];
}

std::vector<int> ElasticModel::elements_in(int first, int count) const {
  std::vector<int> out;
  for (int k = 0; k < element_count(); ++k) {
    const std::vector<int>& g = dofs_.indices(k);
    if (!g.empty() && g.front() >= first && g.front() < first + count) out.push_back(k);
  }
  return out;
}

std::string ElasticModel::elements_name(int first, int count) const {
  std::string names;
  for (int k : elements_in(first, count)) names += (names.empty() ? "" : "+") + element(k).name();
  return names.empty() ? fmt::format("DOFs {}..{}", first + 1, first + count) : names;
}

}  // namespace flexlink
