#include "core/ElasticSystem.hpp"

#include <algorithm>

namespace flexlink {

ElasticSystem::ElasticSystem(Mechanism& mechanism, double a, double b) : mechanism_(mechanism) {
  std::vector<Eigen::Triplet<double, int>> triplets;
  std::size_t largest = 0;
  for (int k = 0; k < mechanism_.link_count(); ++k) {
    LinkElement& e = mechanism_.element(k);
    e.set_damping(a, b);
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
  }
  scratch_.resize(largest);
}

void ElasticSystem::set_time(double t) {
  mechanism_.evaluate(t, rigid_);
  ++revision_;  // the time-varying stiffness changes with the rigid motion
  for (int k = 0; k < mechanism_.link_count(); ++k)
    mechanism_.element(k).update(rigid_.motion[k], rigid_.coupling[k]);
}

void ElasticSystem::assemble(double cM, double cC, double cK, SparseMatrix& H) const {
  double* values = H.valuePtr();
  for (int k = 0; k < mechanism_.link_count(); ++k) {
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
