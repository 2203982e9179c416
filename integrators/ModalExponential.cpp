#include "integrators/ModalExponential.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <array>
#include <cmath>

#include "core/Error.hpp"

namespace flexlink {

ModalExponential::ModalExponential(int order) : order_(order) {
  if (order != 2 && order != 4) throw Error("modal_exponential: order must be 2 or 4");
}

ModalExponential::ModalExponential(const SceneNode& node) {
  node.allow({"type", "order"});
  order_ = static_cast<int>(node.integer("order", 2, 2, 4));
  if (order_ == 3) node.at("order").fail("modal_exponential has orders 2 and 4");
}

std::string ModalExponential::name() const { return fmt::format("modal_exponential(order={})", order_); }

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
    Block blk{b, {}, {}, {}};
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
  constexpr int B = 5, N = B * kTaylor;
  Eigen::Matrix<double, N, N> W;
  Eigen::Matrix<double, N, N> E;
  for (Eigen::Index i = 0; i < n; ++i) {
    // Balanced coordinates (sigma q, q'): the 2 x 2 block's entries stay near h omega.
    const double lambda = lambda_[i], d = damping_[i];
    const double sigma = std::max(std::sqrt(std::abs(lambda)), 1.0 / h);
    // A shift gamma turns the phase by about gamma h / (2 sigma); kept below 0.03 rad the Taylor
    // series below is exact to (0.03)^kTaylor / kTaylor! per step.
    shift_bound_[i] = 0.06 * sigma / h;
    for (int ci = 0; ci < 2; ++ci) {
      const double c = ci == 0 ? 1.0 : 0.5;
      // exp([[X, e2, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]]) = [[e^X, phi1(X) e2, phi2(X) e2,
      // phi3(X) e2], ...] (Sidje 1998, Theorem 1), X = c h A in balanced coordinates. Its Taylor
      // coefficients in a shift lambda -> lambda + gamma are the blocks (0, k) of the exponential of
      // the block-bidiagonal [[W, V, 0 ...], [0, W, V ...], ...] with V = dW/dlambda (Mathias 1996).
      W.setZero();
      for (int k = 0; k < kTaylor; ++k) {
        const int o = B * k;
        W(o + 0, o + 1) = c * h * sigma;
        W(o + 1, o + 0) = -c * h * lambda / sigma;
        W(o + 1, o + 1) = -c * h * d;
        W(o + 1, o + 2) = 1.0;
        W(o + 2, o + 3) = 1.0;
        W(o + 3, o + 4) = 1.0;
        if (k + 1 < kTaylor) W(o + 1, o + B) = -c * h / sigma;
      }
      E = W.exp();
      for (int k = 0; k < kTaylor; ++k) {
        std::array<double, 10>& t = table_[ci][static_cast<std::size_t>(i * kTaylor + k)];
        const int o = B * k;
        t[0] = E(0, o + 0);
        t[1] = E(0, o + 1) / sigma;
        t[2] = E(1, o + 0) * sigma;
        t[3] = E(1, o + 1);
        for (int j = 0; j < 3; ++j) {
          t[4 + j] = E(0, o + 2 + j) / sigma;
          t[7 + j] = E(1, o + 2 + j);
        }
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

void ModalExponential::shift_propagators() {
  const Eigen::Index n = lambda_.size();
  for (int ci = 0; ci < 2; ++ci) {
    Propagator& P = ci == 0 ? full_ : half_;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double g = gamma_[i];
      std::array<double, 10> v = table_[ci][static_cast<std::size_t>(i * kTaylor + kTaylor - 1)];
      for (int k = kTaylor - 2; k >= 0; --k) {  // Horner in gamma
        const std::array<double, 10>& t = table_[ci][static_cast<std::size_t>(i * kTaylor + k)];
        for (int j = 0; j < 10; ++j) v[j] = t[j] + g * v[j];
      }
      P.eqq[i] = v[0], P.eqp[i] = v[1], P.epq[i] = v[2], P.epp[i] = v[3];
      for (int j = 0; j < 3; ++j) P.phi_q[j][i] = v[4 + j], P.phi_p[j][i] = v[7 + j];
    }
  }
}

void ModalExponential::modal_diagonal(int at, Vector& diag) const {
  diag.resize(lambda_.size());
  const Eigen::Map<const Vector> values(dK_[at].valuePtr(), dK_[at].nonZeros());
  for (const Block& b : blocks_)
    diag.segment(b.range.offset, b.range.size).noalias() = b.shift_map * values.segment(b.first, b.count);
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
    physical.segment(b.range.offset, b.range.size).noalias() = b.phi * modal.segment(b.range.offset, b.range.size);
}

void ModalExponential::to_modal(const Vector& physical, bool state, Vector& modal) const {
  modal.resize(physical.size());
  for (const Block& b : blocks_)
    modal.segment(b.range.offset, b.range.size).noalias() =
        (state ? b.state_map : b.force_map) * physical.segment(b.range.offset, b.range.size);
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
  }
  if (std::abs(h - h_) > 1e-14 * h) compute_propagators(h);
  const Propagator &E = full_, &H = half_;
  // x+ = E x + h sum_j w_j(hA) G_j, q and q' rows.
  auto advance = [&](const Propagator& P, Vector& q, Vector* p, auto&& weights_q, auto&& weights_p) {
    q = P.eqq.cwiseProduct(q_) + P.eqp.cwiseProduct(p_) + h * weights_q;
    if (p) *p = P.epq.cwiseProduct(q_) + P.epp.cwiseProduct(p_) + h * weights_p;
  };
  // The diagonal of Phi^-1 M^-1 dK Phi over the step (the frequency shifts), clipped to where the
  // Taylor series in the shift is exact, moves into the propagators; any value is a valid split.
  auto choose_shift = [&](const Vector& diag) {
    gamma_ = diag.cwiseMax(-shift_bound_).cwiseMin(shift_bound_);
    shift_propagators();
  };
  Vector qn, pn, g1;
  if (order_ == 2) {
    sys.set_time(t0 + h);
    read_coefficients(sys, 2);
    modal_diagonal(0, diag_);
    modal_diagonal(2, g_[0]);
    choose_shift(0.5 * (diag_ + g_[0]));
    g1 = g0_ + gamma_.cwiseProduct(q_);
    advance(E, qs_, nullptr, E.phi_q[0].cwiseProduct(g1), Vector());
    forcing(2, qs_, g_[1]);
    const Vector wq0 = E.phi_q[0] - E.phi_q[1], wp0 = E.phi_p[0] - E.phi_p[1];
    advance(E, qn, &pn, wq0.cwiseProduct(g1) + E.phi_q[1].cwiseProduct(g_[1]),
            wp0.cwiseProduct(g1) + E.phi_p[1].cwiseProduct(g_[1]));
  } else {
    // Hochbruck & Ostermann (2005), (5.19): c = (0, 1/2, 1/2, 1, 1/2); phi_{k,i} = phi_k(c_i h A).
    sys.set_time(t0 + h / 2);
    read_coefficients(sys, 1);
    sys.set_time(t0 + h);
    read_coefficients(sys, 2);
    modal_diagonal(1, diag_);
    choose_shift(diag_);
    g1 = g0_ + gamma_.cwiseProduct(q_);
    const Vector(&p1q)[3] = H.phi_q;                    // phi_k(h A / 2), q rows
    const Vector(&pq)[3] = E.phi_q, (&pp)[3] = E.phi_p;  // phi_k(h A)
    // U2 = E(h/2) x + h/2 phi_{1,2} G1
    advance(H, qs_, nullptr, (0.5 * p1q[0]).cwiseProduct(g1), Vector());
    forcing(1, qs_, g_[1]);
    // U3 = E(h/2) x + h [(phi_{1,3}/2 - phi_{2,3}) G1 + phi_{2,3} G2]
    advance(H, qs_, nullptr, (0.5 * p1q[0] - p1q[1]).cwiseProduct(g1) + p1q[1].cwiseProduct(g_[1]), Vector());
    forcing(1, qs_, g_[2]);
    // U4 = E(h) x + h [(phi_{1,4} - 2 phi_{2,4}) G1 + phi_{2,4} (G2 + G3)]
    const Vector g23 = g_[1] + g_[2];
    advance(E, qs_, nullptr, (pq[0] - 2 * pq[1]).cwiseProduct(g1) + pq[1].cwiseProduct(g23), Vector());
    forcing(2, qs_, g_[3]);
    // U5 = E(h/2) x + h [a51 G1 + a52 (G2 + G3) + a54 G4],
    // a52 = phi_{2,5}/2 - phi_{3,4} + phi_{2,4}/4 - phi_{3,5}/2, a54 = phi_{2,5}/4 - a52,
    // a51 = phi_{1,5}/2 - 2 a52 - a54.
    const Vector a52 = 0.5 * p1q[1] - pq[2] + 0.25 * pq[1] - 0.5 * p1q[2];
    const Vector a54 = 0.25 * p1q[1] - a52;
    const Vector a51 = 0.5 * p1q[0] - 2 * a52 - a54;
    advance(H, qs_, nullptr, a51.cwiseProduct(g1) + a52.cwiseProduct(g23) + a54.cwiseProduct(g_[3]), Vector());
    forcing(1, qs_, g_[4]);
    // x+ = E(h) x + h [(phi1 - 3 phi2 + 4 phi3) G1 + (-phi2 + 4 phi3) G4 + (4 phi2 - 8 phi3) G5]
    auto combine = [&](const Vector(&f)[3]) {
      return Vector((f[0] - 3 * f[1] + 4 * f[2]).cwiseProduct(g1) + (4 * f[2] - f[1]).cwiseProduct(g_[3]) +
                    (4 * f[1] - 8 * f[2]).cwiseProduct(g_[4]));
    };
    advance(E, qn, &pn, combine(pq), combine(pp));
  }
  q_.swap(qn);
  p_.swap(pn);
  std::swap(F_[0], F_[2]);
  std::swap(dK_[0], dK_[2]);
  raw_forcing(q_, g0_);
  s.t = t0 + h;
  commit(s);
  ++stats_.steps;
}

}  // namespace flexlink
