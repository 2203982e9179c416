#pragma once
// A frozen-coefficient exponential integrator that exploits the structure of kineto-elastodynamics:
// the rigid motion (hence K(t), F(t)) varies slowly while the elastic modes are fast.
//
// Over each step [t, t + h] the system's coefficients are frozen at the midpoint t + h/2 and the
// load is taken linear between F(t) and F(t + h); that linear, constant-coefficient problem is
// then solved EXACTLY, per diagonal block (per link), with one matrix exponential of the
// augmented first-order matrix (C. F. Van Loan, "Computing integrals involving the matrix
// exponential", IEEE Trans. Autom. Control 23, 1978; M. Hochbruck, A. Ostermann, "Exponential
// integrators", Acta Numerica 19, 2010, sec. 2 and the exponential midpoint / Magnus rule):
//     z = (u, v / s),  z' = A z + b0 + b1 tau,   A = [[0, s I], [-M^-1 K / s, -M^-1 C]],
//     exp(h [[A, b1, b0], [0, 0, 1], [0, 0, 0]]) applied to (z(t), 0, 1) gives z(t + h),
// with s = sqrt(||M^-1 K||) balancing u against v. The error comes only from the variation of the
// coefficients within a step (second order in h, with the rigid motion's slow time scale in the
// constant), not from the elastic frequencies: there is no phase error on a mode whose
// coefficients do not change, and the scheme is unconditionally stable for a frozen stable system.
// docs/integrators.md derives it; tests/test_integrators_order.cpp measures its order.
//
// Undamped symmetric blocks (C = 0, the seed) take the same exact step in the block's modal basis
// of the frozen (K, M) (generalized symmetric eigensolver, Phi^T M Phi = I): each mode
// q'' + lambda q = f0 + f1 tau is advanced in closed form (trigonometric, or hyperbolic for a
// mode made unstable by the time-varying stiffness), which costs one n x n eigensolve per block.
// Other blocks (damping, the moment form) use one (2n+2)^2 matrix exponential per block and step
// (Eigen's Pade scaling and squaring, unsupported/MatrixFunctions). Both need two evaluations of
// the system per step (midpoint and end).
#include <vector>

#include "core/DiagonalBlocks.hpp"
#include "integrators/Integrator.hpp"
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class ExponentialMidpoint final : public Integrator {
 public:
  ExponentialMidpoint() = default;
  explicit ExponentialMidpoint(const ExponentialMidpointParams&) {}

  std::string name() const override { return "exponential_midpoint"; }
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) override;
  void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) override;

 private:
  std::vector<DiagonalBlock> blocks_;
  SparseMatrix M_, C_, K_;
  Vector F0_, F1_;
  double f0_time_ = 0;
  bool have_f0_ = false;
  MassSolver mass_;
  Eigen::MatrixXd aug_, exp_;
};

}  // namespace flexlink
