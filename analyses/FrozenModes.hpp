#pragma once
// Natural frequencies and mode shapes of the elastic system frozen at its current time:
// K(t) x = lambda M(t) x per independent diagonal block (core/DiagonalBlocks), omega = sqrt(lambda).
// K(t) holds whatever the system's K holds at that instant (for the lumped_fd links with
// geometric_stiffness on: the axial-force and centrifugal terms), so the frequencies move over the
// cycle. docs/analyses.md.
//
// Method per block: a symmetric block of size at most `dense_limit` goes to Eigen's generalized
// self-adjoint solver (dense); a larger one to shift-invert Lanczos (analyses/LowestModes, O(n b^2)
// for the k lowest; LAPACK's dsbgvx, used before, is O(n^2 b) and kept as a reference there, with
// the interrupt callback), so a 20 000-point link at thousands of instants stays cheap. A
// non-symmetric block (the moment form) goes to Eigen's general eigensolver of M^-1 K (dense; a
// non-symmetric block above dense_limit is refused).
#include <Eigen/Dense>

#include <vector>

#include "core/DiagonalBlocks.hpp"
#include "core/SecondOrderSystem.hpp"

namespace flexlink {

struct BlockModes {
  DiagonalBlock block;
  // The k lowest frequencies (rad/s), ascending in lambda. A negative lambda (the frozen
  // configuration buckles: compression or centrifugal softening beyond the elastic stiffness) gives
  // omega = -sqrt(-lambda).
  Eigen::VectorXd omega;
  Eigen::MatrixXd shapes;  // block-local mode shapes as columns, M-normalized (x^T M x = 1); empty unless asked
};

struct ModesOptions {
  int count = 3;            // k, per block (fewer when a block is smaller)
  bool shapes = false;
  int dense_limit = 400;    // largest block size for the dense solvers
};

std::vector<BlockModes> frozen_modes(const SecondOrderSystem& sys, const ModesOptions& options = {});

// Signed frequency of an eigenvalue: sqrt(lambda), or -sqrt(-lambda) for lambda < 0.
double signed_frequency(double lambda);

}  // namespace flexlink
