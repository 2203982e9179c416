#pragma once
// The periodic (steady) response of a T-periodic linear system M u'' + C u' + K(t) u = F(t) and its
// Floquet stability, both for the integrator's own one-revolution map (docs/analyses.md).
//
// The map P: x0 -> x(t0 + T) takes the scheme's whole committed state x = (u, v, a) through `steps`
// steps of integrate(); it is affine, P(x) = Phi x + x_p with the monodromy matrix Phi and x_p = P(0).
// Shooting solves (I - Phi) x0 = x_p, so that the cycle closes exactly for the discrete scheme
// (Newmark's a is consistent after a step; generalized-alpha's a is the scheme's own variable, and
// both are state here). Phi is block-diagonal over the system's independent diagonal blocks
// (core/DiagonalBlocks), so it is built and solved per block: one pass over a ReplicatedSystem with
// 3 n_max + 1 copies (n_max the largest block) propagates x_p and every block's columns at once,
// column j of each block's u-, v- and a-part sharing a copy. The eigenvalues of each Phi_b are the
// Floquet multipliers; their largest modulus rho decides the verdict. For Newmark's method, whose
// steps end on the equation of motion, shoot() works on the consistent states only (a from u and
// v): 2 n_max + 1 copies, Phi_b of the (u, v) map, whose multipliers are the non-zero ones of the
// whole map (the other n_b are exactly 0); monodromy() always returns the whole 3 n_b map.
//
// A block whose state (3 n_b) exceeds `dense_state_limit` is not built: its shooting equations are
// solved matrix-free by GMRES, each product with I - Phi one homogeneous revolution of the system,
// and its multipliers are the Ritz values of that Krylov space (the ones the load excites, which
// includes the least damped; docs/analyses.md).
#include <complex>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/DiagonalBlocks.hpp"
#include "core/LinearSolver.hpp"
#include "core/SecondOrderSystem.hpp"
#include "integrators/Integrator.hpp"

namespace flexlink {

// Fresh, unstarted instances of the scene's scheme and solver: the replicated pass and the closing
// pass over the base system each need their own (a scheme's operators are tied to one pattern).
struct Propagator {
  std::function<std::unique_ptr<Integrator>()> integrator;
  std::function<std::unique_ptr<LinearSolver>()> solver;
  // Whether the scheme ends every step on the equation of motion (Newmark's method), so that
  // shoot() may work on the consistent states; unset: decided from the scheme (a Newmark). A caller
  // that wraps the scheme says what the wrapped one is, so that both give the same bits.
  std::optional<bool> consistent_steps;
};

struct ShootingOptions {
  double t0 = 0;      // start of the revolution (s)
  double period = 0;  // T (s), one revolution of the crank
  long steps = 0;     // steps per revolution
  // |rho - 1| at most this: neutral (undamped); above 1 + it: parametrically unstable.
  double neutral_tolerance = 1e-8;
  // I - Phi_b whose reciprocal condition number (LU estimate) is below this, or with a multiplier
  // closer than this to 1, is singular to working precision: resonance, and no steady answer is
  // given. Phi after s steps carries rounding errors
  // of about s eps relative (1e-12 for thousands of steps), so below 1e-10 the solution of
  // (I - Phi) x0 = x_p would have no correct digit left to report.
  double resonance_rcond = 1e-10;
  // Blocks with a larger state 3 n_b are solved matrix-free (GMRES) instead of building Phi_b.
  int dense_state_limit = 300;
  double krylov_tolerance = 1e-12;  // GMRES: relative residual of the shooting equations
  int krylov_max_iterations = 400;
  // Arnoldi on Phi's action for a matrix-free block's multipliers: the largest-modulus Ritz value's
  // residual relative to it.
  double arnoldi_tolerance = 1e-11;
};

enum class Verdict { stable, neutral, unstable, resonant };
// "stable", "undamped-neutral", "parametrically unstable", "resonant".
std::string to_string(Verdict v);

struct BlockFloquet {
  DiagonalBlock block;
  double rho = 0;              // spectral radius of Phi_b
  double distance_to_one = 0;  // min over multipliers of |1 - lambda| (0: resonance)
  double rcond = 0;            // reciprocal condition estimate of I - Phi_b, rows and columns equilibrated
  // All (dense; for Newmark those of the (u, v) map, without the n_b zeros) or Ritz values (Krylov),
  // by decreasing modulus.
  std::vector<std::complex<double>> multipliers;
  Verdict verdict = Verdict::stable;
  bool krylov = false;  // solved matrix-free; multipliers are Ritz values
};

struct SteadyState {
  State start;               // the periodic state at t0 (u, v, a); empty when resonant
  double rho = 0;            // max over blocks
  Verdict verdict = Verdict::stable;  // worst block: resonant > unstable > neutral > stable
  std::vector<BlockFloquet> blocks;
  // Of the closing pass: the largest over u, v and a of ||x(t0 + T) - x0|| / max_t ||x(t)|| (that
  // part's largest norm over the cycle; the absolute difference when the part is 0 throughout).
  double residual = 0;
  long copies = 0;           // systems propagated side by side in the replicated pass
  int krylov_iterations = 0; // homogeneous revolutions of the matrix-free solve (0: all blocks dense)
};

// Called after each step of the closing pass over the base system: step k (1..steps), the state.
using CycleVisitor = std::function<void(long, const State&)>;

// Builds each block's Phi_b and x_p in one replicated revolution, decides the verdict, and unless
// resonant solves for x0 and runs the closing revolution from it (calling visit(0, x0) first and
// then after every step when given), which yields the residual. Throws NumericalError when the
// scheme takes a different number of internal steps than `steps` (adaptive step control makes the
// map depend on the state).
SteadyState shoot(SecondOrderSystem& sys, const Propagator& propagator, const ShootingOptions& options,
                  const CycleVisitor& visit = {});

// Monodromy matrices only (no shooting): Phi_b per diagonal block, from one replicated revolution
// of the homogeneous system.
std::vector<Eigen::MatrixXd> monodromy(SecondOrderSystem& sys, const Propagator& propagator,
                                       const ShootingOptions& options);

}  // namespace flexlink
