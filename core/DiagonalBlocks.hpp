#pragma once
// The independent diagonal blocks of a sparsity pattern: index intervals [offset, offset + size)
// such that no entry of the pattern couples two different intervals. The blocks come from the
// pattern alone: ElasticModel's links give one block each while no two of them share a DOF (every
// mechanism today), and links that share DOFs merge into one block. So a scheme or an eigenvalue
// estimate may work per block without knowing what a block is.
#include <Eigen/Dense>

#include <vector>

#include "core/SecondOrderSystem.hpp"

namespace flexlink {

struct DiagonalBlock {
  int offset = 0, size = 0;
  int lower = 0, upper = 0;  // bandwidths inside the block: entries (i, j) with -upper <= i - j <= lower
};

// The finest interval partition of the pattern's indices with no entry outside the blocks.
std::vector<DiagonalBlock> diagonal_blocks(const SparseMatrix& pattern);

// The dense block of A (which has the pattern the blocks came from).
Eigen::MatrixXd dense_block(const SparseMatrix& A, const DiagonalBlock& b);

}  // namespace flexlink
