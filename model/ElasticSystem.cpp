#include "model/ElasticSystem.hpp"

#include <algorithm>

namespace flexlink {

ElasticSystem::ElasticSystem(Mechanism& mechanism, double a, double b, bool geometric_stiffness)
    : mechanism_(mechanism), damped_(a != 0 || b != 0), damp_a_(a), damp_b_(b) {
  std::vector<Eigen::Triplet<double, int>> triplets;
  std::size_t largest = 0;
  for (int k = 0; k < mechanism_.link_count(); ++k) {
    LinkElement& e = mechanism_.element(k);
    e.set_damping(a, b);
    e.set_geometric_stiffness(geometric_stiffness);
    symmetric_ = symmetric_ && e.is_symmetric();
    mass_diagonal_ = mass_diagonal_ && e.mass_is_diagonal();
    const int off = mechanism_.offset(k);
    for (const auto& [i, j] : e.pattern()) triplets.emplace_back(off + i, off + j, 0.0);
    largest = std::max(largest, e.pattern().size());
  }
  const int n = mechanism_.dofs();
  pattern_.resize(n, n);
  pattern_.setFromTriplets(triplets.begin(), triplets.end());
  pattern_.makeCompressed();
  position_.resize(mechanism_.link_count());
  for (int k = 0; k < mechanism_.link_count(); ++k) {
    const int off = mechanism_.offset(k);
    for (const auto& [i, j] : mechanism_.element(k).pattern()) {
      const int col = off + j;
      const int* begin = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[col];
      const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[col + 1];
      position_[k].push_back(static_cast<int>(std::lower_bound(begin, end, off + i) - pattern_.innerIndexPtr()));
    }
    const std::vector<int>& pos = position_[k];
    bool consecutive = !pos.empty();
    for (std::size_t q = 1; q < pos.size() && consecutive; ++q) consecutive = pos[q] == pos[0] + static_cast<int>(q);
    contiguous_.push_back(consecutive ? pos[0] : -1);
  }
  scratch_.resize(largest);
  // Before the first update() an element's time-varying part (centrifugal, axial-force stiffness)
  // is zero, so H(1, 0, 0) is M and H(0, 0, 1) is the constant elastic stiffness K_e.
  mass0_ = stiffness0_ = pattern_;
  assemble(1.0, 0.0, 0.0, mass0_);
  assemble(0.0, 0.0, 1.0, stiffness0_);
}

bool ElasticSystem::constant_part(double cM, double cC, double cK, SparseMatrix& H) const {
  const double cm = cM + cC * damp_a_, ce = cK + cC * damp_b_;
  const double *m = mass0_.valuePtr(), *k = stiffness0_.valuePtr();
  double* h = H.valuePtr();
  for (Eigen::Index q = 0; q < mass0_.nonZeros(); ++q) h[q] = cm * m[q] + ce * k[q];
  return true;
}

void ElasticSystem::set_time(double t) {
  mechanism_.evaluate(t, rigid_);
  bool changed = false;
  for (int k = 0; k < mechanism_.link_count(); ++k)
    changed = mechanism_.element(k).update(rigid_.motion[k], rigid_.coupling[k]) || changed;
  if (changed) ++revision_;
}

void ElasticSystem::assemble(double cM, double cC, double cK, SparseMatrix& H) const {
  double* values = H.valuePtr();
  for (int k = 0; k < mechanism_.link_count(); ++k) {
    if (contiguous_[k] >= 0) {  // the element's block is a run of H's values
      mechanism_.element(k).values(cM, cC, cK, values + contiguous_[k]);
      continue;
    }
    mechanism_.element(k).values(cM, cC, cK, scratch_.data());
    const std::vector<int>& pos = position_[k];
    for (std::size_t q = 0; q < pos.size(); ++q) values[pos[q]] = scratch_[q];
  }
}

void ElasticSystem::apply(double cM, double cC, double cK, const Vector& x, Vector& y) const {
  y.resize(size());
  for (int k = 0; k < mechanism_.link_count(); ++k) {
    const LinkElement& e = mechanism_.element(k);
    e.apply(cM, cC, cK, x.segment(mechanism_.offset(k), e.dofs()), y.segment(mechanism_.offset(k), e.dofs()));
  }
}

void ElasticSystem::load(Vector& F) const {
  F.resize(size());
  for (int k = 0; k < mechanism_.link_count(); ++k) {
    const LinkElement& e = mechanism_.element(k);
    e.load(F.segment(mechanism_.offset(k), e.dofs()));
  }
}

}  // namespace flexlink
