#pragma once
// An exponential Runge-Kutta integrator in the constant modal basis of each link: the time-invariant
// part of M u'' + C u' + K(t) u = F(t) is integrated exactly, the small time-varying stiffness and
// the loads are the forcing.
//
// Split K(t) = K_e + dK(t) with K_e the constant elastic stiffness (SecondOrderSystem::
// constant_part). Per diagonal block (per link) the generalized eigenvectors Phi of (K_e, M),
// Phi^T M Phi = I, Phi^T K_e Phi = Lambda, are computed ONCE per run; Rayleigh damping
// C = a M + b K_e is diagonal in that basis, d_i = a + b lambda_i (overdamped modes included). With
// q = Phi^T M u, each mode obeys
//     q_i'' + d_i q_i' + lambda_i q_i = g_i(t, q),   g = Phi^T (F(t) - dK(t) Phi q),
// i.e. x' = A x + e2 g with x = (q_i, q_i') and A = [[0, 1], [-lambda_i, -d_i]] constant.
// The per-mode propagators exp(c h A) and phi_k(c h A) e2 (k = 1, 2, 3; c = 1/2, 1) for the run's
// constant step are computed once, in closed form (ModePropagator: underdamped, critically damped
// and overdamped modes), as degree-4 polynomials in a shift of lambda (interpolated at five
// Chebyshev-Lobatto points); the step loop evaluates only g, the shifted propagators (Horner) and
// 2 x 2 updates per mode. Schemes (M. Hochbruck, A. Ostermann, "Explicit exponential Runge-Kutta
// methods for semilinear parabolic problems", SIAM J. Numer. Anal. 43, 2005; Acta Numerica 19,
// 2010, sec. 2.3):
//  - order 2 (default): the two-stage method with c2 = 1 (stiff order 2),
//        U = E x + h phi1 g(t, x),  x+ = E x + h [(phi1 - phi2) g(t, x) + phi2 g(t + h, U)];
//  - order 4: Hochbruck-Ostermann's five-stage method (c = 0, 1/2, 1/2, 1, 1/2, stiff order 4).
// The coefficients of the system are read at t + h/2 and t + h only (once each per step); every
// g evaluation then reuses them. The undamped case goes through the same code (d_i = 0).
//
// A non-symmetric block (the moment form's dense mass) uses the eigenvectors of M^-1 K_e instead
// (real spectrum required), q = Phi^-1 u, g = Phi^-1 M^-1 (F - dK u). Needs a system that separates
// its constant part; blocks up to kMaxBlock DOFs (Phi is dense). start() throws Error otherwise.
// docs/integrators.md derives it.
#include <array>
#include <vector>

#include "core/DiagonalBlocks.hpp"
#include "integrators/Integrator.hpp"
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class ModalExponential final : public Integrator {
 public:
  static constexpr int kMaxBlock = 2000;

  explicit ModalExponential(int order = 2);
  explicit ModalExponential(const ModalExponentialParams& p) : ModalExponential(p.order) {}

  std::string name() const override;
  void start(SecondOrderSystem& sys, LinearSolver& solver, State& s, bool consistent) override;
  void step(SecondOrderSystem& sys, LinearSolver& solver, double dt, State& s) override;

  int order() const { return order_; }
  // How often the modal basis and the step's propagators were computed since construction: once
  // per start() and once per distinct step size (tests count them).
  long basis_computations() const { return basis_count_; }
  long propagator_computations() const { return propagator_count_; }

 private:
  // Row-major, multiplied coefficient-wise (lazyProduct): for the small dense blocks of a link
  // (28 DOFs in three blocks on the seed) this avoids the set-up of Eigen's general matrix-vector
  // kernel, whose 21 calls per step took 27 % of an order-2 step in a profile.
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  struct Block {
    DiagonalBlock range;
    RowMatrix phi;         // u = Phi q
    RowMatrix state_map;   // q = state_map u: Phi^T M (symmetric), Phi^-1 (otherwise)
    RowMatrix force_map;   // modal force = force_map r: Phi^T (symmetric), Phi^-1 M^-1
    // The block's entries are the values [first, first + count) of the pattern (it is block-
    // diagonal, column-major); diag(force_map dK Phi) = shift_map * those values of dK.
    Eigen::Index first = 0, count = 0;
    RowMatrix shift_map;
  };
  // Per mode, for one fraction c of the step: exp(c h A) and the vectors phi_k(c h A) e2.
  struct Propagator {
    Vector eqq, eqp, epq, epp;       // exp(c h A) entries
    Vector phi_q[3], phi_p[3];       // phi_k(c h A) e2, k = 1, 2, 3: q and q' rows
  };

  static constexpr int kTaylor = 5;  // coefficients of the propagators' polynomial in a shift of lambda

  void compute_propagators(double h);
  // full_ (and half_ if fractions = 2) for the shifted stiffness lambda + gamma_ (Horner in the
  // tables); Count = 8: exp, phi_1, phi_2 (order 2), 10: phi_3 too.
  template <int Count>
  void shift_propagators(int fractions);
  // The diagonal of the modal dK at `at`.
  void modal_diagonal(int at, Vector& diag) const;
  // Phi^-1 M^-1 (F - dK u) at t_n (no shift).
  void raw_forcing(const Vector& q, Vector& g);
  // g = Phi^T (F - dK u) with u = Phi q for the cached coefficients `at` (0: t_n, 1: t_n + h/2,
  // 2: t_n + h).
  void forcing(int at, const Vector& q, Vector& g);
  void read_coefficients(SecondOrderSystem& sys, int at);
  void to_physical(const Vector& modal, Vector& physical) const;
  void to_modal(const Vector& physical, bool state, Vector& modal) const;
  void commit(State& s);

  int order_ = 2;
  long basis_count_ = 0, propagator_count_ = 0;
  std::vector<Block> blocks_;
  Vector lambda_, damping_;  // per mode
  SparseMatrix K0_, dK_[3];        // K_e and dK = K(t) - K_e at t_n, t_n + h/2, t_n + h
  Vector F_[3];
  double h_ = 0;
  Propagator full_, half_;
  // Per mode and fraction c (0: h, 1: h/2), kTaylor polynomial coefficients in the shift of: exp(c h A)
  // (qq, qp, pq, pp), then phi_k(c h A) e2 (q row, q' row) for k = 1, 2, 3.
  std::vector<std::array<double, 10>> table_[2];
  Vector gamma_, shift_bound_;
  // Modal state and the forcing at its time, kept between steps; last_* detects a state changed
  // from outside between steps (then q, q' are recomputed from it).
  Vector q_, p_, g0_;
  double last_t_ = 0;
  Vector last_u_, last_v_;
  bool valid_ = false;
  // The diagonal of the modal dK at t_n (valid: kept from the previous step's t_n + h) and t_n + h.
  Vector diag0_, diag2_;
  bool diag0_valid_ = false;
  Vector u_, r_, qs_, ps_, g1_, qn_, pn_, g_[5];  // scratch
};

}  // namespace flexlink
