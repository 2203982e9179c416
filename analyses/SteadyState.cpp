#include "analyses/SteadyState.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "analyses/FloquetKrylov.hpp"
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
