#include "core/DofMap.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace flexlink {

int DofMap::add_element(int local_count) {
  if (local_count < 0) throw std::invalid_argument("DofMap: negative DOF count");
  std::vector<int> idx(local_count);
  for (int i = 0; i < local_count; ++i) idx[i] = size_ + i;
  size_ += local_count;
  indices_.push_back(std::move(idx));
  return elements() - 1;
}

void DofMap::share(int a, int la, int b, int lb) {
  auto check = [&](int e, int l) {
    if (e < 0 || e >= elements() || l < 0 || l >= local_count(e))
      throw std::invalid_argument("DofMap::share: no local DOF " + std::to_string(l) + " in element " +
                                  std::to_string(e));
  };
  check(a, la);
  check(b, lb);
  const int keep = indices_[a][la], drop = indices_[b][lb];
  if (keep == drop) return;
  const int target = std::min(keep, drop), gone = std::max(keep, drop);
  for (auto& idx : indices_)
    for (int& g : idx)
      if (g == gone) g = target;
  compact();
}

void DofMap::compact() {
  // Renumber in order of first appearance (element order, then local order).
  std::vector<int> renumber(size_, -1);
  int next = 0;
  for (const auto& idx : indices_)
    for (int g : idx)
      if (renumber[g] < 0) renumber[g] = next++;
  for (auto& idx : indices_)
    for (int& g : idx) g = renumber[g];
  size_ = next;
}

int DofMap::consecutive_from(int element) const {
  const auto& idx = indices_[element];
  if (idx.empty()) return 0;
  for (std::size_t i = 1; i < idx.size(); ++i)
    if (idx[i] != idx[0] + static_cast<int>(i)) return -1;
  return idx[0];
}

int DofMap::owners(int g) const {
  int n = 0;
  for (const auto& idx : indices_)
    if (std::find(idx.begin(), idx.end(), g) != idx.end()) ++n;
  return n;
}

bool DofMap::exclusive(int element) const {
  for (int g : indices_[element])
    for (int e = 0; e < elements(); ++e)
      if (e != element && std::find(indices_[e].begin(), indices_[e].end(), g) != indices_[e].end()) return false;
  return true;
}

}  // namespace flexlink
