#pragma once
// The k lowest eigenpairs of a symmetric-definite pencil K x = lambda M x on one diagonal block, in
// O(n) for a banded block: shift-invert Lanczos (Spectra's SymGEigsShiftSolver, implicitly
// restarted, M-inner product) on a factorization of K - sigma M, with sigma below the lowest
// eigenvalue, so that the largest nu = 1 / (lambda - sigma) are the lowest lambda.
//
//  - The shift: sigma = 0 when K is positive definite (the usual case: a link's elastic
//    stiffness). Otherwise (a frozen configuration that buckles: compression or centrifugal
//    softening) sigma moves down in steps of 8 until K - sigma M is positive definite (Sylvester's
//    law of inertia: exactly when sigma is below every eigenvalue), and a few bisections bring it
//    to within a quarter of the distance to the last shift that was not.
//  - The factorization: a narrow band (8 kd < n, every lumped_fd link and a hermite_fe link's own
//    block) gets a banded LDL^T without pivoting (stable for a positive definite matrix, O(n kd^2),
//    and its pivots are the definiteness test); any other block the project's CHOLMOD solver
//    (core/LinearSolver "cholmod"), whose failure to factor is the test.
//  - Lanczos: ncv = max(2k + 1, k + 20) vectors, Ritz residuals below 1e-13 |nu| (Spectra's test):
//    the eigenvalues then agree with a dense or banded (LAPACK dsbgvx) solution to about 1e-14
//    relative wherever those are accurate (they have an absolute error of about eps lambda_max;
//    shift-invert resolves the lowest eigenvalues relative to themselves). The start vector is
//    Spectra's fixed pseudo-random one: the result is repeatable.
//
// Cost on a block of n DOFs with bandwidth kd: one factorization per shift tried (one when K is
// positive definite), O(n kd^2) each, and about ncv solves O(n kd) per restart; the lowest modes of
// a link converge in one or two restarts. `interrupt` (may be empty) is called before every solve
// and may throw to abandon the computation.
#include <Eigen/Dense>

#include <functional>

#include "analyses/FrozenModes.hpp"
#include "core/DiagonalBlocks.hpp"
#include "core/SecondOrderSystem.hpp"

namespace flexlink {

struct LowestModes {
  Eigen::VectorXd lambda;  // ascending
  Eigen::MatrixXd shapes;  // block-local, M-normalized (x^T M x = 1); empty unless asked
  double shift = 0;        // the sigma used
  int factorizations = 0;  // of K - sigma M (definiteness tests included)
  long solves = 0;         // with the factorization (Lanczos operator products)
};

// K and M: the whole system's assembled matrices (symmetric, M positive definite on the block);
// k < b.size. Throws NumericalError when no shift makes K - sigma M definite or Lanczos does not
// converge.
LowestModes lowest_modes(const SparseMatrix& K, const SparseMatrix& M, const DiagonalBlock& b, int k, bool shapes,
                         const std::function<void()>& interrupt = {});

// How frozen_modes runs beyond its options.
struct ModesRun {
  // Called before every block and every Lanczos solve (may be empty); may throw to abandon the
  // computation (the CLI's check for SIGINT/SIGTERM).
  std::function<void()> interrupt;
  // Large symmetric blocks through LAPACK's dsbgvx instead of Lanczos: the reference the Lanczos
  // path is tested against (O(n^2 kd): 7 s on a 28 000-DOF scene).
  bool lapack_banded = false;
};
// frozen_modes (analyses/FrozenModes) with those controls; frozen_modes(sys, options) is this with
// ModesRun{}.
std::vector<BlockModes> frozen_modes(const SecondOrderSystem& sys, const ModesOptions& options, const ModesRun& run);

}  // namespace flexlink
