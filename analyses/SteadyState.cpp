#include "analyses/SteadyState.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "analyses/Integrate.hpp"
#include "analyses/ReplicatedSystem.hpp"
#include "core/Error.hpp"

namespace flexlink {

std::string to_string(Verdict v) {
  switch (v) {
    case Verdict::stable: return "stable";
    case Verdict::neutral: return "undamped-neutral";
    case Verdict::unstable: return "parametrically unstable";
    case Verdict::resonant: return "resonant";
  }
  return "?";
}

namespace {

void check_options(const ShootingOptions& o) {
  if (!(o.period > 0) || !std::isfinite(o.period)) throw std::invalid_argument("shoot: the period must be positive");
  if (o.steps < 1) throw std::invalid_argument("shoot: steps must be at least 1");
}

// One revolution of parts n_max (+ 1 forced) copies, n_max over the dense blocks. Returns Phi_b per
// dense block (empty for the others) and, when forced, x_p per block (parts n_b: u, v[, a]).
//
// parts = 3 in general: the state is (u, v, a). For Newmark's method (any beta, gamma) every step
// ends on the equation of motion, M a + C v + K u = F, so the one-revolution map takes every state
// into the consistent (affine) subspace a = M^-1 (F - C v - K u), of dimension 2n, and maps that
// subspace into itself: its non-zero multipliers are those of the map restricted to it, the other
// n are exactly 0, and the periodic state lies in it. With `reduce` the columns are taken there
// (parts = 2): the copies start from unit u or v with the consistent a (homogeneous: -M^-1 (C v +
// K u); the forced copy from rest with M^-1 F), Phi_b is the 2 n_b x 2 n_b map of (u, v), and
// 2 n_max + 1 copies do instead of 3 n_max + 1.
struct Pass {
  std::vector<DiagonalBlock> blocks;
  std::vector<bool> dense;
  std::vector<Eigen::MatrixXd> phi;
  std::vector<Vector> particular;
  long copies = 0;
  int parts = 3;
};

Pass replicated_pass(SecondOrderSystem& sys, const Propagator& propagator, const ShootingOptions& o, bool forced,
                     bool reduce = false) {
  check_options(o);
  Pass pass;
  pass.blocks = diagonal_blocks(sys.pattern());
  int nmax = 0;
  for (const DiagonalBlock& b : pass.blocks) {
    pass.dense.push_back(3 * b.size <= o.dense_state_limit);
    if (pass.dense.back()) nmax = std::max(nmax, b.size);
  }
  std::unique_ptr<Integrator> integrator = propagator.integrator();
  // Reduced only when every block is dense: a block solved matrix-free works on (u, v, a) from the
  // particular solution of the zero state.
  const bool all_dense = std::all_of(pass.dense.begin(), pass.dense.end(), [](bool d) { return d; });
  const bool consistent = propagator.consistent_steps ? *propagator.consistent_steps
                                                      : integrator->ends_on_equilibrium();
  pass.parts = reduce && all_dense && consistent ? 2 : 3;
  const int parts = pass.parts;
  const int first = forced ? 1 : 0;  // copy 0 is the particular solution when forced
  const int copies = std::max(1, first + parts * nmax);
  pass.copies = copies;

  // Copy first + parts j + kind starts from the unit vector of local index j of every dense block
  // in part `kind` (0: u, 1: v, 2: a); blocks do not interact, so the columns do not mix. A block
  // of size n_b so needs the first first + parts n_b copies only: the rest would carry it as zeros,
  // and are not held (ReplicatedSystem's widths). A block solved matrix-free needs copy 0 only.
  auto column_copy = [&](int kind, int j) { return first + parts * j + kind; };
  std::vector<int> widths(sys.size(), 1);
  for (std::size_t k = 0; k < pass.blocks.size(); ++k)
    if (pass.dense[k])
      std::fill_n(widths.begin() + pass.blocks[k].offset, pass.blocks[k].size,
                  std::max(1, first + parts * pass.blocks[k].size));
  ReplicatedSystem rep(sys, copies, forced, widths);
  ReplicatedSolver solver(propagator.solver(), copies, widths);
  State s;
  s.t = o.t0;
  s.u = Vector::Zero(rep.size());
  s.v = Vector::Zero(rep.size());
  integrator->start(rep, solver, s, false);
  s.a = Vector::Zero(rep.size());
  for (int kind = 0; kind < parts; ++kind)
    for (int j = 0; j < nmax; ++j) {
      Vector& part = kind == 0 ? s.u : kind == 1 ? s.v : s.a;
      for (std::size_t k = 0; k < pass.blocks.size(); ++k)
        if (pass.dense[k] && j < pass.blocks[k].size)
          part[rep.index(pass.blocks[k].offset + j, column_copy(kind, j))] = 1.0;
    }
  if (parts == 2) consistent_acceleration(rep, solver, s);  // at t0, every copy at once
  integrate(rep, *integrator, solver, s, o.t0, o.t0 + o.period, o.steps);
  if (integrator->statistics().steps != o.steps)
    throw NumericalError(fmt::format(
        "{} took {} internal steps for {} requested: a scheme that chooses its own steps has no fixed "
        "one-revolution map; use a fixed-step integrator for the steady state",
        integrator->name(), integrator->statistics().steps, o.steps));

  // Block b of copy c: entries index(b.offset + i, c) of the replicated state, i < b.size (the
  // block's rows all have one width, the stride).
  using Strided = Eigen::Map<const Vector, 0, Eigen::InnerStride<>>;
  auto slice = [&rep](const Vector& x, int c, const DiagonalBlock& b) {
    return Strided(x.data() + rep.index(b.offset, c), b.size, Eigen::InnerStride<>(rep.widths()[b.offset]));
  };
  for (std::size_t k = 0; k < pass.blocks.size(); ++k) {
    const DiagonalBlock& b = pass.blocks[k];
    const int m = b.size;
    Eigen::MatrixXd phi;
    if (pass.dense[k]) {
      phi.resize(parts * m, parts * m);
      for (int kind = 0; kind < parts; ++kind)
        for (int j = 0; j < m; ++j) {
          const int c = column_copy(kind, j);
          if (parts == 3)
            phi.col(kind * m + j) << slice(s.u, c, b), slice(s.v, c, b), slice(s.a, c, b);
          else
            phi.col(kind * m + j) << slice(s.u, c, b), slice(s.v, c, b);
        }
    }
    pass.phi.push_back(std::move(phi));
    if (forced) {
      // A block solved matrix-free needs its whole (u, v, a) (GMRES works on the 3 n_b state).
      const int p = pass.dense[k] ? parts : 3;
      Vector xp(p * m);
      if (p == 3)
        xp << slice(s.u, 0, b), slice(s.v, 0, b), slice(s.a, 0, b);
      else
        xp << slice(s.u, 0, b), slice(s.v, 0, b);
      pass.particular.push_back(std::move(xp));
    }
  }
  return pass;
}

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
  Vector apply(const Vector& z) {
    State s;
    s.t = o_.t0;
    s.u = Vector::Zero(hom_.size());
    s.v = s.u;
    integrator_->start(hom_, solver_, s, false);
    s.a = Vector::Zero(hom_.size());
    Eigen::Index at = 0;
    for (const DiagonalBlock& b : blocks_) {
      s.u.segment(b.offset, b.size) = z.segment(at, b.size);
      s.v.segment(b.offset, b.size) = z.segment(at + b.size, b.size);
      s.a.segment(b.offset, b.size) = z.segment(at + 2 * b.size, b.size);
      at += 3 * b.size;
    }
    integrate(hom_, *integrator_, solver_, s, o_.t0, o_.t0 + o_.period, o_.steps);
    Vector out(size_);
    at = 0;
    for (const DiagonalBlock& b : blocks_) {
      out.segment(at, b.size) = s.u.segment(b.offset, b.size);
      out.segment(at + b.size, b.size) = s.v.segment(b.offset, b.size);
      out.segment(at + 2 * b.size, b.size) = s.a.segment(b.offset, b.size);
      at += 3 * b.size;
    }
    ++revolutions_;
    return out;
  }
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

KrylovResult gmres(HomogeneousRevolution& op, const Vector& b, double tol, int max_iterations) {
  KrylovResult r;
  r.z = Vector::Zero(b.size());
  const double beta = b.norm();
  if (beta == 0) {
    r.rcond = 1;
    return r;
  }
  // Hbar is kept as built (for the Ritz values and the conditioning) and, beside it, its QR by
  // Givens rotations (R in `R`, rotations in cs/sn, the rotated right-hand side in g), so the
  // residual |g[k+1]| is known after every iteration at O(k) cost.
  std::vector<Vector> V{b / beta};
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(max_iterations + 1, max_iterations);
  Eigen::MatrixXd R = H;
  Vector cs = Vector::Zero(max_iterations), sn = cs, g = Vector::Zero(max_iterations + 1);
  g[0] = beta;
  int k = 0;
  while (k < max_iterations) {
    Vector w = V[k] - op.apply(V[k]);
    for (int i = 0; i <= k; ++i) {
      H(i, k) = V[i].dot(w);
      w -= H(i, k) * V[i];
    }
    H(k + 1, k) = w.norm();
    for (int i = 0; i <= k + 1; ++i) R(i, k) = H(i, k);
    for (int i = 0; i < k; ++i) {
      const double t = cs[i] * R(i, k) + sn[i] * R(i + 1, k);
      R(i + 1, k) = -sn[i] * R(i, k) + cs[i] * R(i + 1, k);
      R(i, k) = t;
    }
    const double rho = std::hypot(R(k, k), R(k + 1, k));
    cs[k] = rho > 0 ? R(k, k) / rho : 1.0;
    sn[k] = rho > 0 ? R(k + 1, k) / rho : 0.0;
    R(k, k) = rho;
    R(k + 1, k) = 0;
    g[k + 1] = -sn[k] * g[k];
    g[k] = cs[k] * g[k];
    r.residual = std::abs(g[k + 1]) / beta;
    const bool breakdown = H(k + 1, k) <= 1e-14 * beta;
    ++k;
    if (r.residual <= tol || breakdown) break;
    V.push_back(w / H(k, k - 1));
  }
  r.iterations = k;
  const Vector y = R.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
  for (int i = 0; i < k; ++i) r.z += y[i] * V[i];
  // sigma of Hbar from the eigenvalues of Hbar^T Hbar (k x k, symmetric).
  const Eigen::MatrixXd Hbar = H.topLeftCorner(k + 1, k);
  const Vector s2 = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Hbar.transpose() * Hbar, Eigen::EigenvaluesOnly).eigenvalues();
  r.rcond = s2.size() && s2[s2.size() - 1] > 0 ? std::sqrt(std::max(s2[0], 0.0) / s2[s2.size() - 1]) : 0.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(H.topLeftCorner(k, k), false);
  if (!H.topLeftCorner(k + 1, k).allFinite() || es.info() != Eigen::Success)
    throw NumericalError("steady: the Krylov solve of the one-revolution map broke down (values not finite, or its "
                         "Ritz values did not converge)");
  const Eigen::VectorXcd theta = es.eigenvalues();
  for (const auto& t : theta) r.ritz.push_back(1.0 - t);
  return r;
}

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
                                   double tol, int max_iterations) {
  const Eigen::Index n = op.size();
  Vector scale(n);  // D: the scaled state is D z
  Eigen::Index at = 0;
  for (const DiagonalBlock& b : blocks) {
    scale.segment(at, b.size).setConstant(1.0);
    scale.segment(at + b.size, b.size).setConstant(dt);
    scale.segment(at + 2 * b.size, b.size).setConstant(dt * dt);
    at += 3 * b.size;
  }
  auto apply = [&](const Vector& y) -> Vector { return scale.cwiseProduct(op.apply(y.cwiseQuotient(scale))); };
  Vector r(n);
  std::uint64_t x = 0x9E3779B97F4A7C15ull;  // splitmix64: the same start on every machine
  for (Eigen::Index i = 0; i < n; ++i) {
    x += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    r[i] = static_cast<double>(z >> 11) * 0x1.0p-53 - 0.5;
  }
  r = scale.cwiseProduct(r);
  Vector q = apply(r);
  ArnoldiResult out;
  double qn = q.norm();
  if (!(qn > 0)) {  // Phi annihilates the start: every multiplier is 0 to working precision
    out.ritz.assign(1, 0.0);
    return out;
  }
  const int m = static_cast<int>(std::min<Eigen::Index>(n, max_iterations));
  Eigen::MatrixXd V(n, m + 1);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
  V.col(0) = q / qn;
  int k = 0;
  bool converged = false;
  while (k < m) {
    Vector w = apply(V.col(k));
    for (int pass = 0; pass < 2; ++pass)  // classical Gram-Schmidt, twice
      for (int i = 0; i <= k; ++i) {
        const double h = V.col(i).dot(w);
        H(i, k) += h;
        w -= h * V.col(i);
      }
    H(k + 1, k) = w.norm();
    ++k;
    const double hnorm = H.topLeftCorner(k + 1, k).norm();
    const bool invariant = H(k, k - 1) <= 1e-14 * hnorm;
    if (!invariant) V.col(k) = w / H(k, k - 1);
    if (k >= 2 || invariant) {
      Eigen::EigenSolver<Eigen::MatrixXd> es(H.topLeftCorner(k, k), true);
      const Eigen::VectorXcd theta = es.eigenvalues();
      Eigen::Index top = 0;
      theta.cwiseAbs().maxCoeff(&top);
      const Eigen::VectorXcd y = es.eigenvectors().col(top);
      const double residual = std::abs(H(k, k - 1) * y[k - 1]) / y.norm();
      out.ritz.assign(theta.data(), theta.data() + theta.size());
      if (invariant || residual <= tol * std::max(std::abs(theta[top]), 1e-300)) {
        converged = true;
        break;
      }
    }
  }
  out.iterations = k;
  if (!converged)
    throw NumericalError(fmt::format(
        "the Floquet multipliers of a block of {} states did not converge in {} revolutions of the Arnoldi iteration; "
        "use fewer points or elements per link",
        n, k));
  std::sort(out.ritz.begin(), out.ritz.end(), [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  return out;
}

// Diagonal similarity D^-1 A D with powers of 2 that makes rows and columns of comparable norm
// (B. N. Parlett, C. Reinsch, Numer. Math. 13, 1969; LAPACK dgebal without the permutation):
// Phi mixes u, v and a, whose scales differ by powers of the block's highest frequency, and Eigen's
// EigenSolver does not balance. Eigenvalues are unchanged; their computed accuracy is restored.
Eigen::MatrixXd balanced(Eigen::MatrixXd A) {
  const Eigen::Index n = A.rows();
  bool changed = true;
  for (int sweep = 0; changed && sweep < 100; ++sweep) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = A.col(i).norm(), r = A.row(i).norm();
      const double cd = std::sqrt(std::max(c * c - A(i, i) * A(i, i), 0.0));
      const double rd = std::sqrt(std::max(r * r - A(i, i) * A(i, i), 0.0));
      if (!(cd > 0) || !(rd > 0) || !std::isfinite(cd) || !std::isfinite(rd)) continue;  // inf: no power of 2 helps
      double f = 1;
      double cc = cd, rr = rd;
      while (cc < rr / 2) cc *= 2, rr /= 2, f *= 2;
      while (cc >= rr * 2) cc /= 2, rr *= 2, f /= 2;
      if ((cc + rr) < 0.95 * (cd + rd)) {
        A.col(i) *= f;
        A.row(i) /= f;
        changed = true;
      }
    }
  }
  return A;
}

// Values that left the range of doubles during the replicated revolution (an explicit scheme above
// its stable step grows by |R(omega dt)| each step) make every result meaningless, and would stall
// the balancing: refused, naming the scheme's limit.
void require_finite_map(const Eigen::MatrixXd& phi, const Vector& particular, const Propagator& propagator,
                        const ShootingOptions& o) {
  if (phi.allFinite() && particular.allFinite()) return;
  const std::unique_ptr<Integrator> scheme = propagator.integrator();
  const double bound = scheme->stability_limit();
  throw NumericalError(fmt::format(
      "steady: the one-revolution map is not finite: {} over {} steps per revolution (dt = {:.6g} s) grew past the "
      "range of doubles{}",
      scheme->name(), o.steps, o.period / static_cast<double>(o.steps),
      std::isfinite(bound) ? fmt::format("; it is stable only for omega_max dt <= {:.4g}: use more steps per revolution "
                                         "or an unconditionally stable integrator",
                                         bound)
                           : std::string("; check the scene's stiffness, masses and their units")));
}

int severity(Verdict v) {
  switch (v) {
    case Verdict::stable: return 0;
    case Verdict::neutral: return 1;
    case Verdict::unstable: return 2;
    case Verdict::resonant: return 3;
  }
  return 3;
}

// ||now - before|| / scale, or the absolute difference when scale is 0 (a part that is 0 all along).
double closing_error(const Vector& now, const Vector& before, double scale) {
  const double d = (now - before).norm();
  return scale > 0 ? d / scale : d;
}

}  // namespace

std::vector<Eigen::MatrixXd> monodromy(SecondOrderSystem& sys, const Propagator& propagator,
                                       const ShootingOptions& options) {
  return replicated_pass(sys, propagator, options, false).phi;
}

SteadyState shoot(SecondOrderSystem& sys, const Propagator& propagator, const ShootingOptions& o,
                  const CycleVisitor& visit) {
  Pass pass = replicated_pass(sys, propagator, o, true, true);
  SteadyState out;
  out.copies = pass.copies;
  const Eigen::Index n = sys.size();
  out.start.t = o.t0;
  out.start.u = Vector::Zero(n);
  out.start.v = Vector::Zero(n);
  out.start.a = Vector::Zero(n);
  auto decide = [&](BlockFloquet& f) {
    std::sort(f.multipliers.begin(), f.multipliers.end(),
              [](const auto& x, const auto& y) { return std::abs(x) > std::abs(y); });
    f.rho = f.multipliers.empty() ? 0.0 : std::abs(f.multipliers.front());
    f.distance_to_one = std::numeric_limits<double>::infinity();
    for (const auto& l : f.multipliers) f.distance_to_one = std::min(f.distance_to_one, std::abs(1.0 - l));
    // Singular to working precision: by the conditioning of I - Phi_b, or a multiplier within
    // resonance_rcond of 1 (the reduced (u, v) map of an undamped resonant block is I up to
    // rounding, which equilibration would scale back to a well-conditioned matrix).
    if (!(f.rcond >= o.resonance_rcond) || !(f.distance_to_one >= o.resonance_rcond))
      f.verdict = Verdict::resonant;
    else if (f.rho > 1 + o.neutral_tolerance)
      f.verdict = Verdict::unstable;
    else if (f.rho >= 1 - o.neutral_tolerance)
      f.verdict = Verdict::neutral;
    else
      f.verdict = Verdict::stable;
  };
  auto place = [&](const DiagonalBlock& b, const Vector& x0, Eigen::Index at) {
    const int m = b.size;
    out.start.u.segment(b.offset, m) = x0.segment(at, m);
    out.start.v.segment(b.offset, m) = x0.segment(at + m, m);
    if (x0.size() >= at + 3 * m) out.start.a.segment(b.offset, m) = x0.segment(at + 2 * m, m);
  };
  out.blocks.resize(pass.blocks.size());
  std::vector<DiagonalBlock> large;
  for (std::size_t k = 0; k < pass.blocks.size(); ++k) {
    BlockFloquet& f = out.blocks[k];
    f.block = pass.blocks[k];
    if (!pass.dense[k]) {
      large.push_back(f.block);
      continue;
    }
    const Eigen::MatrixXd& phi = pass.phi[k];
    require_finite_map(phi, pass.particular[k], propagator, o);
    const Eigen::EigenSolver<Eigen::MatrixXd> es(balanced(phi), false);
    if (es.info() != Eigen::Success)
      throw NumericalError(fmt::format("steady: the eigenvalues of the {0} x {0} one-revolution map (the Floquet "
                                       "multipliers) did not converge (QR iteration)", phi.rows()));
    const Eigen::VectorXcd ev = es.eigenvalues();
    f.multipliers.assign(ev.data(), ev.data() + ev.size());
    // u, v and a differ in scale by powers of the block's frequencies: equilibrate I - Phi by rows
    // and columns (as LAPACK's dgeequ) before the LU, so that rcond measures singularity, not units.
    Eigen::MatrixXd A = Eigen::MatrixXd::Identity(phi.rows(), phi.cols()) - phi;
    const Vector r = A.cwiseAbs().rowwise().maxCoeff().cwiseMax(std::numeric_limits<double>::min()).cwiseInverse();
    A = r.asDiagonal() * A;
    const Vector c = A.cwiseAbs().colwise().maxCoeff().transpose().cwiseMax(std::numeric_limits<double>::min()).cwiseInverse();
    A = A * c.asDiagonal();
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
    f.rcond = lu.rcond();
    decide(f);
    if (f.verdict != Verdict::resonant) {
      const Vector y = lu.solve(r.cwiseProduct(pass.particular[k]));
      place(f.block, c.cwiseProduct(y), 0);
    }
  }
  if (!large.empty()) {
    // All large blocks in one matrix-free solve: one revolution propagates them together.
    HomogeneousRevolution op(sys, propagator, o, large);
    Vector b(op.size());
    Eigen::Index at = 0;
    for (std::size_t k = 0; k < pass.blocks.size(); ++k)
      if (!pass.dense[k]) {
        b.segment(at, pass.particular[k].size()) = pass.particular[k];
        at += pass.particular[k].size();
      }
    require_finite_map(Eigen::MatrixXd(), b, propagator, o);
    const KrylovResult kr = gmres(op, b, o.krylov_tolerance, o.krylov_max_iterations);
    out.krylov_iterations = kr.iterations;
    const bool converged = kr.residual <= o.krylov_tolerance || kr.iterations < o.krylov_max_iterations;
    at = 0;
    const double dt = o.period / static_cast<double>(o.steps);
    for (std::size_t k = 0; k < pass.blocks.size(); ++k) {
      if (pass.dense[k]) continue;
      BlockFloquet& f = out.blocks[k];
      f.krylov = true;
      // The multipliers of this block alone, the largest first (the GMRES space's Ritz values are
      // those of the modes the load excites, and miss the others).
      HomogeneousRevolution alone(sys, propagator, o, {f.block});
      const ArnoldiResult ar = dominant_multipliers(alone, {f.block}, dt, o.arnoldi_tolerance, o.krylov_max_iterations);
      out.krylov_iterations += ar.iterations;
      f.multipliers = ar.ritz;
      // Singular to working precision only through a multiplier at 1 (decide()), or when GMRES did
      // not converge. The smallest singular value of GMRES's Hessenberg matrix is no measure of it:
      // it is taken in the unscaled (u, v, a), whose parts differ by powers of the block's
      // frequencies (the dense path equilibrates rows and columns), and it reported the damped
      // 121-point rod's I - Phi singular (rcond 1e-7 and 0). For the normal part of Phi,
      // sigma_min / sigma_max of I - Phi is min |1 - lambda| / (1 + rho): that estimate.
      {
        double d = std::numeric_limits<double>::infinity(), r = 0;
        for (const auto& l : ar.ritz) d = std::min(d, std::abs(1.0 - l)), r = std::max(r, std::abs(l));
        f.rcond = converged ? std::min(1.0, d / (1 + r)) : 0.0;
      }
      decide(f);
      if (f.verdict != Verdict::resonant) place(f.block, kr.z, at);
      at += 3 * f.block.size;
    }
  }
  for (const BlockFloquet& f : out.blocks) {
    out.rho = std::max(out.rho, f.rho);
    if (severity(f.verdict) > severity(out.verdict)) out.verdict = f.verdict;
  }
  if (out.verdict == Verdict::resonant) {
    out.start = State{};
    return out;
  }
  if (pass.parts == 2) {
    // The blocks were solved in (u, v) only: the periodic state's a is the consistent one.
    sys.set_time(o.t0);
    consistent_acceleration(sys, *propagator.solver(), out.start);
  }

  // The closing revolution over the base system from x0.
  std::unique_ptr<Integrator> integrator = propagator.integrator();
  std::unique_ptr<LinearSolver> solver = propagator.solver();
  State s = out.start;
  integrator->start(sys, *solver, s, false);
  s.u = out.start.u, s.v = out.start.v, s.a = out.start.a;
  // The residual of each of u, v, a relative to its largest norm over the cycle, not to its norm at
  // t0 alone: a part that vanishes at t0 by symmetry (u of a centred slider-crank at dead centre,
  // an odd function of t) would otherwise divide the closing error by rounding noise.
  double scale_u = 0, scale_v = 0, scale_a = 0;
  auto watch = [&](long k, const State& x) {
    scale_u = std::max(scale_u, x.u.norm());
    scale_v = std::max(scale_v, x.v.norm());
    scale_a = std::max(scale_a, x.a.norm());
    if (visit) visit(k, x);
  };
  watch(0, s);
  integrate(sys, *integrator, *solver, s, o.t0, o.t0 + o.period, o.steps, watch);
  out.residual = std::max({closing_error(s.u, out.start.u, scale_u), closing_error(s.v, out.start.v, scale_v),
                           closing_error(s.a, out.start.a, scale_a)});
  return out;
}

}  // namespace flexlink
