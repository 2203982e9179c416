#include "integrators/ModalExponential.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <numbers>

#include "core/Error.hpp"
#include "integrators/ModePropagator.hpp"

namespace flexlink {

ModalExponential::ModalExponential(int order) : order_(order) {
  if (order != 2 && order != 4) throw Error("modal_exponential: order must be 2 or 4");
}

std::string ModalExponential::name() const { return describe(ModalExponentialParams{.order = order_}); }

void ModalExponential::start(SecondOrderSystem& sys, LinearSolver& /*solver*/, State& s, bool consistent) {
  stats_ = {};
  SparseMatrix M = sys.pattern(), C = sys.pattern();
  K0_ = sys.pattern();
  if (!sys.constant_part(0.0, 0.0, 1.0, K0_) || !sys.constant_part(1.0, 0.0, 0.0, M) ||
      !sys.constant_part(0.0, 1.0, 0.0, C))
    throw Error("modal_exponential needs the system's constant part (M, C, K_e); use exponential_midpoint");
  const Eigen::Index n = sys.size();
  blocks_.clear();
  const Vector old_lambda = lambda_, old_damping = damping_;
  lambda_.resize(n);
  damping_.resize(n);
  // The modal basis of (K_e, M), once per run.
  for (const DiagonalBlock& b : diagonal_blocks(sys.pattern())) {
    if (b.size > kMaxBlock)
      throw Error(fmt::format("modal_exponential: a link with {} DOFs exceeds its dense modal basis limit of {}",
                              b.size, kMaxBlock));
    const Eigen::MatrixXd Mb = dense_block(M, b), Kb = dense_block(K0_, b);
    Block blk{b, {}, {}, {}, 0, 0, {}};
    if (sys.symmetric()) {  // Phi^T M Phi = I, Phi^T K_e Phi = Lambda
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kb, Mb);
      if (es.info() != Eigen::Success)
        throw NumericalError("modal_exponential: the eigenproblem of (K_e, M) failed (M not positive definite?)");
      blk.phi = es.eigenvectors();
      blk.state_map = blk.phi.transpose() * Mb;
      blk.force_map = blk.phi.transpose();
      lambda_.segment(b.offset, b.size) = es.eigenvalues();
    } else {  // M^-1 K_e = Phi Lambda Phi^-1
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Mb);
      const Eigen::EigenSolver<Eigen::MatrixXd> es(lu.solve(Kb));
      if (es.info() != Eigen::Success)
        throw NumericalError("modal_exponential: the eigenproblem of M^-1 K_e failed");
      const double top = es.eigenvalues().cwiseAbs().maxCoeff();
      if (es.eigenvalues().imag().cwiseAbs().maxCoeff() > 1e-8 * top)
        throw NumericalError("modal_exponential: M^-1 K_e has complex eigenvalues");
      blk.phi = es.eigenvectors().real();
      const Eigen::PartialPivLU<Eigen::MatrixXd> plu(blk.phi);
      blk.state_map = plu.inverse();
      blk.force_map = blk.state_map * lu.inverse();
      lambda_.segment(b.offset, b.size) = es.eigenvalues().real();
    }
    // Rayleigh damping is diagonal in this basis: d_i = a + b lambda_i.
    const Eigen::MatrixXd D = blk.force_map * dense_block(C, b) * blk.phi;
    const double scale = std::max(D.diagonal().cwiseAbs().maxCoeff(), 1e-300);
    if ((D - Eigen::MatrixXd(D.diagonal().asDiagonal())).cwiseAbs().maxCoeff() > 1e-9 * scale)
      throw Error("modal_exponential needs damping diagonal in the modal basis (Rayleigh C = a M + b K_e)");
    damping_.segment(b.offset, b.size) = D.diagonal();
    const SparseMatrix& P = sys.pattern();
    blk.first = P.outerIndexPtr()[b.offset];
    blk.count = P.outerIndexPtr()[b.offset + b.size] - blk.first;
    blk.shift_map.resize(b.size, blk.count);
    for (int j = 0; j < b.size; ++j)
      for (Eigen::Index e = P.outerIndexPtr()[b.offset + j]; e < P.outerIndexPtr()[b.offset + j + 1]; ++e) {
        const Eigen::Index r = P.innerIndexPtr()[e] - b.offset;
        for (int i = 0; i < b.size; ++i)
          blk.shift_map(i, e - blk.first) = blk.force_map(i, r) * blk.phi(j, i);
      }
    blocks_.push_back(std::move(blk));
  }
  ++basis_count_;
  // The propagators depend only on (lambda, d, h): a restart of the same system keeps them.
  if (old_lambda.size() != n || lambda_ != old_lambda || damping_ != old_damping) h_ = 0;
  for (SparseMatrix& k : dK_) k = sys.pattern();
  sys.set_time(s.t);
  read_coefficients(sys, 0);
  to_modal(s.u, true, q_);
  to_modal(s.v, true, p_);
  gamma_ = Vector::Zero(n);
  diag0_valid_ = false;
  raw_forcing(q_, g0_);
  if (consistent) {
    commit(s);
  } else {
    s.a = Vector::Zero(n);
    last_t_ = s.t, last_u_ = s.u, last_v_ = s.v;
  }
  valid_ = true;
}

void ModalExponential::compute_propagators(double h) {
  const Eigen::Index n = lambda_.size();
  for (auto& t : table_) t.assign(static_cast<std::size_t>(n * kTaylor), {});
  shift_bound_.resize(n);
  // The propagators as polynomials of degree kTaylor - 1 in a shift lambda -> lambda + gamma,
  // |gamma| <= Gamma: interpolation at the Chebyshev-Lobatto points gamma_j = Gamma cos(j pi / 4)
  // (gamma = 0 among them, so the unshifted propagators are exact) of the closed forms
  // (ModePropagator), converted to monomials in gamma for the Horner evaluation of each step.
  static_assert(kTaylor == 5, "five Chebyshev-Lobatto points");
  Eigen::Matrix<double, kTaylor, kTaylor> V;
  Eigen::Matrix<double, kTaylor, 1> x;
  for (int j = 0; j < kTaylor; ++j) {
    x[j] = j == 2 ? 0.0 : std::cos(j * std::numbers::pi / (kTaylor - 1));
    for (int k = 0; k < kTaylor; ++k) V(j, k) = std::pow(x[j], k);
  }
  const Eigen::Matrix<double, kTaylor, kTaylor> Vinv = V.inverse();
  Eigen::Matrix<double, kTaylor, 10> values;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lambda = lambda_[i], d = damping_[i];
    const double sigma = std::max(std::sqrt(std::abs(lambda)), 1.0 / h);
    // A shift gamma turns the phase by about gamma h / (2 sigma); kept below 0.03 rad the
    // interpolant below is exact to about (0.03)^kTaylor / kTaylor! per step.
    const double bound = 0.06 * sigma / h;
    shift_bound_[i] = bound;
    for (int ci = 0; ci < 2; ++ci) {
      const double tau = ci == 0 ? h : 0.5 * h;
      for (int j = 0; j < kTaylor; ++j) {
        const ModePropagator P = ModePropagator::compute(lambda + bound * x[j], d, tau);
        // The order-2 step needs the first 8 (exp, phi_1, phi_2), order 4 all 10 (phi_3 too).
        values.row(j) << P.eqq, P.eqp, P.epq, P.epp, P.phi_q[0], P.phi_p[0], P.phi_q[1], P.phi_p[1], P.phi_q[2],
            P.phi_p[2];
      }
      const Eigen::Matrix<double, kTaylor, 10> coef = Vinv * values;  // in x = gamma / Gamma
      double scale = 1;
      for (int k = 0; k < kTaylor; ++k, scale /= bound) {
        std::array<double, 10>& t = table_[ci][static_cast<std::size_t>(i * kTaylor + k)];
        for (int q = 0; q < 10; ++q) t[q] = coef(k, q) * scale;
      }
    }
  }
  for (Propagator* P : {&full_, &half_}) {
    for (Vector* v : {&P->eqq, &P->eqp, &P->epq, &P->epp}) v->resize(n);
    for (int k = 0; k < 3; ++k) P->phi_q[k].resize(n), P->phi_p[k].resize(n);
  }
  h_ = h;
  ++propagator_count_;
}

template <int Count>
void ModalExponential::shift_propagators(int fractions) {
  const Eigen::Index n = lambda_.size();
  for (int ci = 0; ci < fractions; ++ci) {
    Propagator& P = ci == 0 ? full_ : half_;
    const std::array<double, 10>* table = table_[ci].data();
    for (Eigen::Index i = 0; i < n; ++i, table += kTaylor) {
      const double g = gamma_[i];
      double v[Count];
      for (int j = 0; j < Count; ++j) v[j] = table[kTaylor - 1][j];
      for (int k = kTaylor - 2; k >= 0; --k)  // Horner in gamma
        for (int j = 0; j < Count; ++j) v[j] = table[k][j] + g * v[j];
      P.eqq[i] = v[0], P.eqp[i] = v[1], P.epq[i] = v[2], P.epp[i] = v[3];
      for (int j = 0; j < Count / 2 - 2; ++j) P.phi_q[j][i] = v[4 + 2 * j], P.phi_p[j][i] = v[5 + 2 * j];
    }
  }
}

void ModalExponential::modal_diagonal(int at, Vector& diag) const {
  diag.resize(lambda_.size());
  const Eigen::Map<const Vector> values(dK_[at].valuePtr(), dK_[at].nonZeros());
  for (const Block& b : blocks_)
    diag.segment(b.range.offset, b.range.size).noalias() = b.shift_map.lazyProduct(values.segment(b.first, b.count));
}

void ModalExponential::read_coefficients(SecondOrderSystem& sys, int at) {
  sys.load(F_[at]);
  sys.assemble(0.0, 0.0, 1.0, dK_[at]);
  double* v = dK_[at].valuePtr();
  const double* k0 = K0_.valuePtr();
  for (Eigen::Index q = 0; q < K0_.nonZeros(); ++q) v[q] -= k0[q];
}

void ModalExponential::to_physical(const Vector& modal, Vector& physical) const {
  physical.resize(modal.size());
  for (const Block& b : blocks_)
    physical.segment(b.range.offset, b.range.size).noalias() = b.phi.lazyProduct(modal.segment(b.range.offset, b.range.size));
}

void ModalExponential::to_modal(const Vector& physical, bool state, Vector& modal) const {
  modal.resize(physical.size());
  for (const Block& b : blocks_)
    modal.segment(b.range.offset, b.range.size).noalias() =
        (state ? b.state_map : b.force_map).lazyProduct(physical.segment(b.range.offset, b.range.size));
}

void ModalExponential::forcing(int at, const Vector& q, Vector& g) {
  to_physical(q, u_);
  r_.noalias() = dK_[at] * u_;
  r_ = F_[at] - r_;
  to_modal(r_, false, g);
  g += gamma_.cwiseProduct(q);  // the shift gamma is in the propagators: only dK - gamma is forcing
}

void ModalExponential::raw_forcing(const Vector& q, Vector& g) {
  to_physical(q, u_);
  r_.noalias() = dK_[0] * u_;
  r_ = F_[0] - r_;
  to_modal(r_, false, g);
}

void ModalExponential::commit(State& s) {
  to_physical(q_, s.u);
  to_physical(p_, s.v);
  // Modal acceleration q'' = g - d q' - lambda q.
  qs_ = g0_ - damping_.cwiseProduct(p_) - lambda_.cwiseProduct(q_);
  to_physical(qs_, s.a);
  last_t_ = s.t, last_u_ = s.u, last_v_ = s.v;
}

void ModalExponential::step(SecondOrderSystem& sys, LinearSolver& /*solver*/, double h, State& s) {
  const double t0 = s.t;
  if (!valid_) throw Error("modal_exponential: step() before start()");
  if (std::abs(t0 - last_t_) > 1e-12 * std::max(1.0, std::abs(t0)) ||
      s.u.size() != last_u_.size() || s.v.size() != last_v_.size() || s.u != last_u_ || s.v != last_v_) {
    sys.set_time(t0);  // the state was changed from outside: restart from it
    read_coefficients(sys, 0);
    to_modal(s.u, true, q_);
    to_modal(s.v, true, p_);
    raw_forcing(q_, g0_);
    diag0_valid_ = false;
  }
  if (std::abs(h - h_) > 1e-14 * h) compute_propagators(h);
  const Propagator &E = full_, &H = half_;
  // x+ = E x + h sum_j w_j(hA) G_j, q and q' rows.
  auto stage = [&](const Propagator& P, Vector& q, auto&& weights_q) {  // q row only
    q = P.eqq.cwiseProduct(q_) + P.eqp.cwiseProduct(p_) + h * weights_q;
  };
  auto advance = [&](const Propagator& P, auto&& weights_q, auto&& weights_p) {
    qn_ = P.eqq.cwiseProduct(q_) + P.eqp.cwiseProduct(p_) + h * weights_q;
    pn_ = P.epq.cwiseProduct(q_) + P.epp.cwiseProduct(p_) + h * weights_p;
  };
  // The diagonal of Phi^-1 M^-1 dK Phi over the step (the frequency shifts), clipped to where the
  // interpolated propagators are exact, moves into the propagators; any value is a valid split.
  auto clip = [&](const auto& diag) { gamma_ = diag.cwiseMax(-shift_bound_).cwiseMin(shift_bound_); };
  if (order_ == 2) {
    sys.set_time(t0 + h);
    read_coefficients(sys, 2);
    // The diagonal at t_n is the previous step's at t_n + h (same coefficients, dK_ swapped).
    if (!diag0_valid_) modal_diagonal(0, diag0_);
    modal_diagonal(2, diag2_);
    clip(0.5 * (diag0_ + diag2_));
    shift_propagators<8>(1);  // exp(hA), phi_1, phi_2 only
    g1_ = g0_ + gamma_.cwiseProduct(q_);
    stage(E, qs_, E.phi_q[0].cwiseProduct(g1_));
    forcing(2, qs_, g_[1]);
    advance(E, (E.phi_q[0] - E.phi_q[1]).cwiseProduct(g1_) + E.phi_q[1].cwiseProduct(g_[1]),
            (E.phi_p[0] - E.phi_p[1]).cwiseProduct(g1_) + E.phi_p[1].cwiseProduct(g_[1]));
    std::swap(diag0_, diag2_);
    diag0_valid_ = true;
  } else {
    // Hochbruck & Ostermann (2005), (5.19): c = (0, 1/2, 1/2, 1, 1/2); phi_{k,i} = phi_k(c_i h A).
    sys.set_time(t0 + h / 2);
    read_coefficients(sys, 1);
    sys.set_time(t0 + h);
    read_coefficients(sys, 2);
    modal_diagonal(1, diag2_);
    clip(diag2_);
    shift_propagators<10>(2);
    diag0_valid_ = false;
    g1_ = g0_ + gamma_.cwiseProduct(q_);
    const Vector& g1 = g1_;
    const Vector(&p1q)[3] = H.phi_q;                    // phi_k(h A / 2), q rows
    const Vector(&pq)[3] = E.phi_q, (&pp)[3] = E.phi_p;  // phi_k(h A)
    // U2 = E(h/2) x + h/2 phi_{1,2} G1
    stage(H, qs_, (0.5 * p1q[0]).cwiseProduct(g1));
    forcing(1, qs_, g_[1]);
    // U3 = E(h/2) x + h [(phi_{1,3}/2 - phi_{2,3}) G1 + phi_{2,3} G2]
    stage(H, qs_, (0.5 * p1q[0] - p1q[1]).cwiseProduct(g1) + p1q[1].cwiseProduct(g_[1]));
    forcing(1, qs_, g_[2]);
    // U4 = E(h) x + h [(phi_{1,4} - 2 phi_{2,4}) G1 + phi_{2,4} (G2 + G3)]
    g_[2] += g_[1];  // G2 + G3
    const Vector& g23 = g_[2];
    stage(E, qs_, (pq[0] - 2 * pq[1]).cwiseProduct(g1) + pq[1].cwiseProduct(g23));
    forcing(2, qs_, g_[3]);
    // U5 = E(h/2) x + h [a51 G1 + a52 (G2 + G3) + a54 G4],
    // a52 = phi_{2,5}/2 - phi_{3,4} + phi_{2,4}/4 - phi_{3,5}/2, a54 = phi_{2,5}/4 - a52,
    // a51 = phi_{1,5}/2 - 2 a52 - a54.
    auto a52 = 0.5 * p1q[1] - pq[2] + 0.25 * pq[1] - 0.5 * p1q[2];
    auto a54 = 0.25 * p1q[1] - a52;
    auto a51 = 0.5 * p1q[0] - 2 * a52 - a54;
    stage(H, qs_, a51.cwiseProduct(g1) + a52.cwiseProduct(g23) + a54.cwiseProduct(g_[3]));
    forcing(1, qs_, g_[4]);
    // x+ = E(h) x + h [(phi1 - 3 phi2 + 4 phi3) G1 + (-phi2 + 4 phi3) G4 + (4 phi2 - 8 phi3) G5]
    auto combine = [&](const Vector(&f)[3]) {
      return (f[0] - 3 * f[1] + 4 * f[2]).cwiseProduct(g1) + (4 * f[2] - f[1]).cwiseProduct(g_[3]) +
             (4 * f[1] - 8 * f[2]).cwiseProduct(g_[4]);
    };
    advance(E, combine(pq), combine(pp));
  }
  q_.swap(qn_);
  p_.swap(pn_);
  std::swap(F_[0], F_[2]);
  std::swap(dK_[0], dK_[2]);
  s.t = t0 + h;
  // u, v at t_n + h; the modal forcing there (the next step's first stage) from that u; the
  // acceleration q'' = g - d q' - lambda q.
  to_physical(q_, s.u);
  to_physical(p_, s.v);
  r_.noalias() = dK_[0] * s.u;
  r_ = F_[0] - r_;
  to_modal(r_, false, g0_);
  qs_ = g0_ - damping_.cwiseProduct(p_) - lambda_.cwiseProduct(q_);
  to_physical(qs_, s.a);
  last_t_ = s.t, last_u_ = s.u, last_v_ = s.v;
  ++stats_.steps;
}

}  // namespace flexlink
