#pragma once
// omega_max of a system, sqrt of the largest eigenvalue of K(t) x = lambda M(t) x over its diagonal
// blocks, cheap enough to be taken at thousands of instants on a 20 000-point link.
//
// Method per block (docs/cli.md, `info`):
//  - a symmetric block with a diagonal, positive mass and a narrow band (every lumped_fd link in the
//    load form, a hermite_fe link with lumped mass) of more than kDenseLimit DOFs: lambda_max is
//    bracketed by definiteness. sigma M - K is positive definite exactly when sigma > lambda_max
//    (Sylvester's law of inertia), and a banded LDL^T factorization, O(n kd^2), tells which.
//    The first bracket is [the Rayleigh quotient of a vector after two power steps x <- M^-1 K x
//    (a lower bound of lambda_max for any vector), Gershgorin's bound]; the previous instant's
//    lambda_max (1 -+ kRelTol) narrows it in two factorizations, since the matrices move little
//    between instants: then one bisection closes it (3 factorizations an instant, measured on the
//    seed's coupler at 300 and 20 000 points). Otherwise it is widened from the lower end and
//    bisected. The value returned is the upper end, so a stable step derived from it is never too
//    large.
//  - any other block (small, non-symmetric, consistent mass): dense, Eigen's generalized
//    self-adjoint solver, or the largest |lambda| of M^-1 K when the block is not symmetric.
//
// A HighestFrequency keeps the vectors of its last call between calls (warm start); it is meant to
// follow one system through its motion. Not thread-safe.
#include <Eigen/Core>

#include <vector>

#include "core/DiagonalBlocks.hpp"
#include "core/SecondOrderSystem.hpp"

namespace flexlink {

class HighestFrequency {
 public:
  static constexpr int kDenseLimit = 64;     // blocks up to this size always go to the dense solver
  // Relative width of the final bracket on lambda_max: omega_max to 5e-8, far below what the
  // 6 digits of a stable step show (and the value is the bracket's upper end, on the safe side).
  static constexpr double kRelTol = 1e-7;

  // omega_max (rad/s) of sys at its current time; 0 when no eigenvalue is positive.
  double operator()(const SecondOrderSystem& sys);

  // Banded LDL^T factorizations done so far (definiteness tests), for tests and measurements.
  long factorizations() const { return factorizations_; }
  // Blocks that went to the banded bracket in the last call.
  int banded_blocks() const { return banded_blocks_; }

 private:
  double banded_lambda_max(const SparseMatrix& K, const Eigen::VectorXd& m, const DiagonalBlock& b, int kd,
                           Eigen::VectorXd& x, double& last);
  bool above_lambda_max(double sigma, const Eigen::VectorXd& m, int kd);

  const SparseMatrix* pattern_ = nullptr;  // the system's pattern that blocks_ were found from
  Eigen::Index pattern_nonzeros_ = 0;
  std::vector<DiagonalBlock> blocks_;
  std::vector<Eigen::VectorXd> start_;  // per block: the last vector (warm start)
  std::vector<double> last_;            // per block: the last lambda_max (0: none yet)
  std::vector<double> band_;            // K's lower band of the current block, column-major, ld = kd + 1
  std::vector<double> work_;            // sigma M - K, factored in place
  std::vector<double> scaled_;          // one column of D L^T during the factorization
  long factorizations_ = 0;
  int banded_blocks_ = 0;
};

// One call on a fresh estimator (no warm start).
double highest_frequency(const SecondOrderSystem& sys);

// Gershgorin's bound on the eigenvalues of the block of (K, M) at the system's current time,
// max_i sum_j |K_ij| / m_i, for a diagonal positive mass; infinity otherwise. Any eigensolver's
// error on the block is about eps times lambda_max, so an eigenvalue whose size is within a few
// hundred eps of this bound has no correct digit (a 20 000-point lumped_fd link's first one).
double eigenvalue_bound(const SecondOrderSystem& sys, const DiagonalBlock& block);
// 100 eps eigenvalue_bound: an eigenvalue |lambda| below it is not known to 1 % (its frequency is
// not resolved in double precision; about lambda_max / |lambda_1| > 4.5e13). 0 when there is no
// bound (a consistent, non-diagonal mass): then nothing is judged unresolved.
double eigenvalue_resolution(const SecondOrderSystem& sys, const DiagonalBlock& block);

}  // namespace flexlink
