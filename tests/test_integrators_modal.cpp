// modal_exponential: exact on the constant part, measured order 2 and 4 on a time-varying problem
// and on the seed (undamped and with the benchmark's Rayleigh damping), agreement with
// exponential_midpoint within both error estimates, and one modal basis per run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "TestSupport.hpp"
#include "core/Error.hpp"
#include "integrators/ExponentialMidpoint.hpp"
#include "integrators/ModalExponential.hpp"
#include "integrators/RungeKutta4.hpp"

namespace flexlink {
namespace {

// M u'' + C u' + (K0 + s(t) K1) u = F(t) with C = a M + b K0, dense, separating its constant part.
class SplitTestSystem final : public SecondOrderSystem {
 public:
  using Scalar = std::function<double(double)>;
  using VectorAt = std::function<Vector(double)>;
  SplitTestSystem(Eigen::MatrixXd M, Eigen::MatrixXd K0, Eigen::MatrixXd K1, double a, double b, Scalar s, VectorAt F)
      : M_(std::move(M)), K0_(std::move(K0)), K1_(std::move(K1)), a_(a), b_(b), s_(std::move(s)), F_(std::move(F)) {
    const Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(M_.rows(), M_.rows());
    pattern_ = ones.sparseView();
    pattern_.makeCompressed();
    set_time(0.0);
  }
  Eigen::Index size() const override { return M_.rows(); }
  bool symmetric() const override { return true; }
  void set_time(double t) override {
    t_ = t;
    ++revision_;
  }
  double time() const override { return t_; }
  const SparseMatrix& pattern() const override { return pattern_; }
  Eigen::MatrixXd matrix(double cM, double cC, double cK, bool constant) const {
    const Eigen::MatrixXd C = a_ * M_ + b_ * K0_;
    return cM * M_ + cC * C + cK * (constant ? K0_ : Eigen::MatrixXd(K0_ + s_(t_) * K1_));
  }
  static void write(const Eigen::MatrixXd& D, SparseMatrix& H) {
    for (int j = 0; j < H.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(H, j); it; ++it) it.valueRef() = D(it.row(), it.col());
  }
  void assemble(double cM, double cC, double cK, SparseMatrix& H) const override { write(matrix(cM, cC, cK, false), H); }
  bool constant_part(double cM, double cC, double cK, SparseMatrix& H) const override {
    write(matrix(cM, cC, cK, true), H);
    return true;
  }
  void apply(double cM, double cC, double cK, const Vector& x, Vector& y) const override {
    y = matrix(cM, cC, cK, false) * x;
  }
  void load(Vector& F) const override { F = F_(t_); }
  std::uint64_t matrix_revision() const override { return revision_; }
  bool has_damping() const override { return a_ != 0 || b_ != 0; }
  bool mass_is_diagonal() const override { return M_.isDiagonal(); }

 private:
  Eigen::MatrixXd M_, K0_, K1_;
  double a_, b_;
  Scalar s_;
  VectorAt F_;
  double t_ = 0;
  std::uint64_t revision_ = 0;
  SparseMatrix pattern_;
};

Eigen::MatrixXd stiffness0() {
  Eigen::MatrixXd K(3, 3);
  K << 60, -20, 0, -20, 50, -15, 0, -15, 30;
  return K;
}
Eigen::MatrixXd stiffness1() {  // does not commute with K0
  Eigen::MatrixXd K(3, 3);
  K << 4, 1, -2, 1, -3, 2, -2, 2, 5;
  return K;
}

SplitTestSystem smooth_problem(double a, double b) {
  return SplitTestSystem(
      Eigen::Vector3d(1.0, 2.0, 1.5).asDiagonal(), stiffness0(), stiffness1(), a, b,
      [](double t) { return 0.5 * std::sin(1.3 * t); },
      [](double t) { return Vector(Eigen::Vector3d(std::sin(2 * t), std::cos(t), 1 - std::exp(-t))); });
}

// u at t = 0.2, 0.4, ..., 2.0 (columns) after `steps` steps from u = 0, v = (0.1, 0, -0.1).
Eigen::MatrixXd solve(SecondOrderSystem& sys, Integrator& integrator, long steps, double t_end = 2.0) {
  auto solver = make_linear_solver("dense", true);
  State s;
  s.u = Vector::Zero(sys.size());
  s.v = Vector::Zero(sys.size());
  s.v[0] = 0.1, s.v[sys.size() - 1] = -0.1;
  integrator.start(sys, *solver, s, true);
  const double dt = t_end / static_cast<double>(steps);
  Eigen::MatrixXd out(sys.size(), 10);
  for (long k = 1; k <= steps; ++k) {
    integrator.step(sys, *solver, dt, s);
    if (k % (steps / 10) == 0) out.col(k / (steps / 10) - 1) = s.u;
  }
  return out;
}

double relative(const Eigen::MatrixXd& x, const Eigen::MatrixXd& ref) {
  return (x - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

TEST(ModalExponential, ExactForTheConstantPartWithLinearLoad) {
  // K1 = 0 and F linear in t: both orders integrate exactly, whatever the step (undamped,
  // underdamped, and b large enough that the top mode is overdamped). Reference: RK4 at 200 000 steps.
  for (auto [a, b] : {std::pair{0.0, 0.0}, std::pair{0.3, 0.01}, std::pair{0.0, 0.2}}) {
    SplitTestSystem sys(Eigen::Vector3d(1.0, 2.0, 1.5).asDiagonal(), stiffness0(), Eigen::MatrixXd::Zero(3, 3), a,
                        b, [](double) { return 0.0; },
                        [](double t) { return Vector(Eigen::Vector3d(1 + 2 * t, -0.5 * t, 0.3)); });
    RungeKutta4 rk4;
    const Eigen::MatrixXd ref = solve(sys, rk4, 200000);
    for (int order : {2, 4}) {
      ModalExponential me(order);
      const double e = relative(solve(sys, me, 10), ref);
      std::printf("  a = %g, b = %g, order %d, 10 steps of 0.2 s: %.2e\n", a, b, order, e);
      EXPECT_LT(e, 1e-11) << "a " << a << " b " << b << " order " << order;
    }
  }
}

TEST(ModalExponential, MeasuredOrderOnASmoothTimeVaryingProblem) {
  for (auto [a, b] : {std::pair{0.0, 0.0}, std::pair{0.05, 0.002}}) {
    SplitTestSystem sys = smooth_problem(a, b);
    RungeKutta4 rk4;
    const Eigen::MatrixXd ref = solve(sys, rk4, 40000);
    for (int order : {2, 4}) {
      std::vector<double> e;
      for (long steps : {20L, 40L, 80L, 160L}) {
        ModalExponential me(order);
        e.push_back(relative(solve(sys, me, steps), ref));
      }
      const double p = std::log2(e[2] / e[3]);
      std::printf("  a = %g, b = %g, order %d: errors %.3e %.3e %.3e %.3e, last p = %.3f\n", a, b, order, e[0], e[1],
                  e[2], e[3], p);
      EXPECT_NEAR(p, order, 0.15) << "order " << order << " damping " << a << ", " << b;
    }
  }
}

// ---------------------------------------------------------------- the seed scene

// Rayleigh stiffness damping of the work-precision benchmark: 2 % at the coupler's first mode.
const std::string kDamped = "damping.rayleigh_stiffness=2.58e-4";

struct SeedRun {
  test::Trajectory tr;
  long bases = 0, propagators = 0;
};

SeedRun seed_run(const std::string& integrator, long steps, bool damped) {
  std::vector<std::string> o = {"time.steps=" + std::to_string(steps), "integrator=" + integrator,
                                "output={fields: [deflection]}"};
  if (damped) o.push_back(kDamped);
  const Scene scene = load_scene(test::seed_scene_path(), o);
  Model model = build_model(scene);
  SeedRun r;
  const long every = steps / 100;  // 100 samples, t = 0.03 ... 3 s
  long n = 0;
  simulate(scene, model, [&](const State& s, const RigidState&) {
    if (n > 0 && n % every == 0) {
      r.tr.t.push_back(s.t);
      r.tr.u.push_back(s.u);
    }
    ++n;
  });
  if (const auto* me = dynamic_cast<const ModalExponential*>(model.integrator.get())) {
    r.bases = me->basis_computations();
    r.propagators = me->propagator_computations();
  }
  return r;
}

// Measured order p = log2(|x_N - x_2N| / |x_2N - x_4N|) over 100 sample times.
double seed_order(const std::string& type, long base, bool damped) {
  const SeedRun a = seed_run(type, base, damped), b = seed_run(type, 2 * base, damped), c = seed_run(type, 4 * base, damped);
  const double d1 = test::relative_difference(a.tr, b.tr), d2 = test::relative_difference(b.tr, c.tr);
  const double p = std::log2(d1 / d2);
  std::printf("  %s %s: |x_%ld - x_%ld| = %.3e, |x_%ld - x_%ld| = %.3e, p = %.3f\n", damped ? "damped" : "undamped",
              type.c_str(), base, 2 * base, d1, 2 * base, 4 * base, d2, p);
  return p;
}

TEST(ModalExponential, SecondOrderOnTheSeed) {
  // From 1200 steps on (h omega_1 <= 0.4); at 600 steps the measured p is 2.4 (undamped), 2.2.
  for (bool damped : {false, true})
    EXPECT_NEAR(seed_order("{type: modal_exponential}", 1200, damped), 2.0, 0.15) << (damped ? "damped" : "undamped");
}

TEST(ModalExponential, FourthOrderOnTheSeed) {
  // Damped, the ringing top modes die out and the order is 4 from a few thousand steps on.
  // Undamped they ring for the whole run at h omega_max >> 1, where the off-diagonal modal coupling
  // they feed is integrated only approximately: the error falls irregularly (2.0e-7, 2.9e-8, 8.1e-9,
  // 2.6e-10 at 2400 ... 19 200 steps against a 38 400-step run, docs/integrators.md) and the order 4
  // shows only from about 10 000 steps.
  EXPECT_GT(seed_order("{type: modal_exponential, order: 4}", 2400, true), 3.7);
  EXPECT_GT(seed_order("{type: modal_exponential, order: 4}", 9600, false), 3.7);
}

TEST(ModalExponential, AgreesWithExponentialMidpointWithinTheirErrorEstimates) {
  // Error estimates from one halving: |x_N - x_2N| * 2^p / (2^p - 1).
  for (bool damped : {false, true}) {
    const long n = 1200;
    const SeedRun m1 = seed_run("{type: modal_exponential}", n, damped),
                  m2 = seed_run("{type: modal_exponential}", 2 * n, damped);
    const SeedRun e1 = seed_run("{type: exponential_midpoint}", n, damped),
                  e2 = seed_run("{type: exponential_midpoint}", 2 * n, damped);
    const double est_m = test::relative_difference(m1.tr, m2.tr) * 4 / 3;
    const double est_e = test::relative_difference(e1.tr, e2.tr) * 4 / 3;
    const double diff = test::relative_difference(m1.tr, e1.tr);
    std::printf("  %s, %ld steps: modal vs midpoint %.3e; estimates %.3e (modal), %.3e (midpoint)\n",
                damped ? "damped" : "undamped", n, diff, est_m, est_e);
    EXPECT_LT(diff, est_m + est_e) << (damped ? "damped" : "undamped");
  }
}

TEST(ModalExponential, ComputesTheModalBasisOncePerRun) {
  const SeedRun r = seed_run("{type: modal_exponential, order: 4}", 300, true);
  EXPECT_EQ(r.tr.u.size(), 100u);
  EXPECT_EQ(r.bases, 1);
  EXPECT_EQ(r.propagators, 1);
}

TEST(ModalExponential, RejectsAnUnknownOrder) {
  auto build = [] { build_model(load_scene(test::seed_scene_path(), {"integrator={type: modal_exponential, order: 3}"})); };
  EXPECT_THROW(build(), InputError);
}

}  // namespace
}  // namespace flexlink
