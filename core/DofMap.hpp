#pragma once
// Numbering of the global DOFs: each element's local DOFs 0..n-1 map to global indices. Elements
// are added in order and get fresh, consecutive indices; share() then makes one element's local DOF
// the same global DOF as another's (links sharing a hinge DOF), and the numbering is compacted so
// the global indices stay 0..size()-1 in order of first appearance.
//
// Contract: indices(e)[i] is the global index of element e's local DOF i. Several elements may own
// one global DOF; the elastic model then adds their contributions (scatter-add).
#include <vector>

namespace flexlink {

class DofMap {
 public:
  // Adds an element with `local_count` DOFs (0 allowed, a rigid link); returns its number.
  int add_element(int local_count);
  // Element b's local DOF lb becomes element a's local DOF la (one global DOF). The two elements
  // must differ; sharing two DOFs of one element, or a DOF already shared otherwise, is allowed as
  // long as it merges distinct global DOFs. Throws std::invalid_argument on bad indices.
  void share(int a, int la, int b, int lb);

  int elements() const { return static_cast<int>(indices_.size()); }
  int size() const { return size_; }
  const std::vector<int>& indices(int element) const { return indices_[element]; }
  int local_count(int element) const { return static_cast<int>(indices_[element].size()); }
  // First global index when the element's indices are first, first+1, ... (or it has none): -1 else.
  int consecutive_from(int element) const;
  // True when no other element owns any of this element's global DOFs.
  bool exclusive(int element) const;
  // Number of elements that own global DOF g.
  int owners(int g) const;

 private:
  void compact();
  std::vector<std::vector<int>> indices_;
  int size_ = 0;
};

}  // namespace flexlink
