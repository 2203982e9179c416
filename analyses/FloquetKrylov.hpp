#pragma once
// The Krylov path of the Floquet analysis (analyses/SteadyState.cpp) for blocks above the dense
// limit: one homogeneous revolution as an operator z -> Phi z, GMRES on (I - Phi) z = b for the
// periodic state and the shift-free Arnoldi iteration for the largest-modulus multipliers.
#include <Eigen/Core>

#include <complex>
#include <memory>
#include <vector>

#include "analyses/ReplicatedSystem.hpp"
#include "analyses/SteadyState.hpp"
#include "core/DiagonalBlocks.hpp"

namespace flexlink {

// Phi z by one homogeneous revolution of the base system; z holds (u, v, a) of the chosen blocks
// back to back, every other block at rest (which the homogeneous system keeps at rest).
class HomogeneousRevolution {
 public:
  HomogeneousRevolution(SecondOrderSystem& sys, const Propagator& p, const ShootingOptions& o,
                        std::vector<DiagonalBlock> blocks)
      : hom_(sys, 1, false), solver_(p.solver(), 1), integrator_(p.integrator()), o_(o), blocks_(std::move(blocks)) {
    for (const DiagonalBlock& b : blocks_) size_ += 3 * b.size;
  }
  Eigen::Index size() const { return size_; }
  Vector apply(const Vector& z);
  int revolutions() const { return revolutions_; }

 private:
  ReplicatedSystem hom_;
  ReplicatedSolver solver_;
  std::unique_ptr<Integrator> integrator_;
  ShootingOptions o_;
  std::vector<DiagonalBlock> blocks_;
  Eigen::Index size_ = 0;
  int revolutions_ = 0;
};

// GMRES (Y. Saad, M. H. Schultz, SIAM J. Sci. Stat. Comput. 7, 1986) on (I - Phi) z = b from z = 0,
// Arnoldi with modified Gram-Schmidt, no restart; written out rather than taken from Eigen's
// unsupported module because the Ritz values of Phi come from its Hessenberg matrix H:
// (I - Phi) V_k = V_{k+1} Hbar_k, so the eigenvalues theta of H_k give Ritz values 1 - theta of Phi.
struct KrylovResult {
  Vector z;
  double residual = 0;  // ||b - (I - Phi) z|| / ||b||
  double rcond = 0;     // sigma_min / sigma_max of Hbar (conditioning of I - Phi on the space)
  std::vector<std::complex<double>> ritz;
  int iterations = 0;
};

KrylovResult gmres(HomogeneousRevolution& op, const Vector& b, double tol, int max_iterations);

// The largest-modulus multipliers of Phi on the chosen blocks by a shift-free Arnoldi iteration
// on Phi's action (each product one homogeneous revolution), in the scaled state (u, dt v, dt^2 a)
// so that the three parts have one unit. The start vector is Phi applied to a fixed pseudo-random
// vector (in Phi's range: a has the consistent scale). The iteration stops when the Ritz value of
// largest modulus has converged, ||Phi V y - theta V y|| <= tol |theta| ||y|| (the Arnoldi residual
// |h_{k+1,k} y_k|), or on an invariant subspace; Ritz values of unconverged pairs are kept but the
// verdict is taken from the largest modulus only once it has converged (else NumericalError).
struct ArnoldiResult {
  std::vector<std::complex<double>> ritz;  // by decreasing modulus
  int iterations = 0;
};

ArnoldiResult dominant_multipliers(HomogeneousRevolution& op, const std::vector<DiagonalBlock>& blocks, double dt,
                                   double tol, int max_iterations);

}  // namespace flexlink
