#include "core/DiagonalBlocks.hpp"

#include <algorithm>

namespace flexlink {

std::vector<DiagonalBlock> diagonal_blocks(const SparseMatrix& A) {
  const int n = static_cast<int>(A.cols());
  // reach[j]: the largest index coupled to j, over rows and columns.
  std::vector<int> reach(n);
  for (int j = 0; j < n; ++j) reach[j] = j;
  for (int j = 0; j < n; ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      const int lo = std::min(i, j), hi = std::max(i, j);
      reach[lo] = std::max(reach[lo], hi);
    }
  std::vector<DiagonalBlock> blocks;
  int start = 0, furthest = -1;
  for (int j = 0; j < n; ++j) {
    furthest = std::max(furthest, reach[j]);
    if (furthest == j) {
      blocks.push_back({start, j - start + 1});
      start = j + 1;
    }
  }
  for (DiagonalBlock& b : blocks)
    for (int j = b.offset; j < b.offset + b.size; ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
        const int d = static_cast<int>(it.row()) - j;
        b.lower = std::max(b.lower, d);
        b.upper = std::max(b.upper, -d);
      }
  return blocks;
}

Eigen::MatrixXd dense_block(const SparseMatrix& A, const DiagonalBlock& b) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(b.size, b.size);
  for (int j = b.offset; j < b.offset + b.size; ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (i >= b.offset && i < b.offset + b.size) out(i - b.offset, j - b.offset) = it.value();
    }
  return out;
}

}  // namespace flexlink
