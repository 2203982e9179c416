// Shift-invert Lanczos for the lowest modes (analyses/LowestModes, the large-block path of
// analyses/FrozenModes) against LAPACK's dsbgvx and the dense solver: synthetic banded pencils of
// several sizes, bandwidths and masses whose spectra make those references accurate (there the
// lowest eigenvalues agree to 1e-10 relative), an indefinite stiffness, the seed scene's links
// (within the references' own eps lambda_max error), the interrupt callback, and O(n) cost.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "TestSupport.hpp"
#include "analyses/FrozenModes.hpp"
#include "analyses/HighestFrequency.hpp"
#include "analyses/LowestModes.hpp"
#include "analyses/Simulation.hpp"

namespace flexlink {
namespace {

// M u'' + K u = 0 with a banded symmetric K (bandwidth kd) and a diagonal or banded mass.
class BandedSystem final : public SecondOrderSystem {
 public:
  BandedSystem(SparseMatrix K, SparseMatrix M, bool diagonal_mass)
      : K_(std::move(K)), M_(std::move(M)), diagonal_(diagonal_mass) {
    pattern_ = K_ + M_;
    pattern_.makeCompressed();
    for (int j = 0; j < pattern_.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(pattern_, j); it; ++it) it.valueRef() = 1.0;
  }
  Eigen::Index size() const override { return K_.rows(); }
  bool symmetric() const override { return true; }
  void set_time(double) override {}
  double time() const override { return 0; }
  const SparseMatrix& pattern() const override { return pattern_; }
  void assemble(double cM, double, double cK, SparseMatrix& H) const override {
    const SparseMatrix D = cM * M_ + cK * K_;
    for (int j = 0; j < H.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(H, j); it; ++it) it.valueRef() = D.coeff(it.row(), it.col());
  }
  void apply(double cM, double, double cK, const Vector& x, Vector& y) const override { y = cM * (M_ * x) + cK * (K_ * x); }
  void load(Vector& F) const override { F.setZero(size()); }
  std::uint64_t matrix_revision() const override { return 0; }
  bool has_damping() const override { return false; }
  bool mass_is_diagonal() const override { return diagonal_; }

 private:
  SparseMatrix K_, M_, pattern_;
  bool diagonal_;
};

// A pencil whose eigenvalues lie in a modest range: K = D + a small random band (diagonally
// dominant, D from `shift` to about `shift` + 4), M diagonal in [1, 2] or with a small band.
BandedSystem pencil(int n, int kd, bool diagonal_mass, double shift, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(1.0, 2.0);
  std::vector<Eigen::Triplet<double>> k, m;
  for (int i = 0; i < n; ++i) {
    k.emplace_back(i, i, shift + 2.0 + 2.0 * std::sin(0.37 * i) + 0.5 * u(rng));
    for (int d = 1; d <= kd && i + d < n; ++d) {
      const double v = 0.3 * u(rng) / d;
      k.emplace_back(i + d, i, v), k.emplace_back(i, i + d, v);
    }
    m.emplace_back(i, i, pos(rng));
    if (!diagonal_mass && i + 1 < n) {
      const double v = 0.1 * u(rng);
      m.emplace_back(i + 1, i, v), m.emplace_back(i, i + 1, v);
    }
  }
  SparseMatrix K(n, n), M(n, n);
  K.setFromTriplets(k.begin(), k.end());
  M.setFromTriplets(m.begin(), m.end());
  return BandedSystem(K, M, diagonal_mass);
}

double lambda(double omega) { return omega * std::abs(omega); }

TEST(LowestModes, EqualDsbgvxAndDenseWhereTheyAreAccurate) {
  struct Case {
    int n, kd;
    bool diagonal;
    double shift;
  };
  const Case cases[] = {{500, 1, true, 1.0}, {500, 2, false, 0.5}, {2000, 2, true, 0.2}, {2000, 4, false, 1.0},
                        {6000, 2, true, 0.05}, {6000, 3, false, 2.0}};
  unsigned seed = 1;
  for (const Case& c : cases) {
    const BandedSystem sys = pencil(c.n, c.kd, c.diagonal, c.shift, seed++);
    for (int k : {1, 3, 6}) {
      ModesOptions lanczos;
      lanczos.count = k;
      lanczos.dense_limit = 100;
      const auto a = frozen_modes(sys, lanczos), b = frozen_modes(sys, lanczos, ModesRun{{}, true});
      ASSERT_EQ(a.size(), 1u);
      ASSERT_EQ(b.size(), 1u);
      ASSERT_EQ(a[0].omega.size(), k);
      for (int i = 0; i < k; ++i)
        EXPECT_NEAR(lambda(a[0].omega[i]) / lambda(b[0].omega[i]), 1.0, 1e-10)
            << "n " << c.n << " kd " << c.kd << " mode " << i << ": " << lambda(a[0].omega[i]) << " vs "
            << lambda(b[0].omega[i]);
      if (c.n == 500) {  // and the dense generalized solver
        ModesOptions dense = lanczos;
        dense.dense_limit = 1000;
        const auto d = frozen_modes(sys, dense);
        for (int i = 0; i < k; ++i) EXPECT_NEAR(lambda(a[0].omega[i]) / lambda(d[0].omega[i]), 1.0, 1e-10) << i;
      }
    }
  }
}

// A stiffness with negative eigenvalues (a frozen configuration that buckles): the shift moves
// below them and the lowest ones, negative, are found in order.
TEST(LowestModes, IndefiniteStiffnessGivesTheNegativeEigenvaluesFirst) {
  for (bool diagonal : {true, false}) {
    const BandedSystem sys = pencil(1500, 2, diagonal, -1.5, 7);
    ModesOptions lanczos;
    lanczos.count = 4;
    lanczos.dense_limit = 100;
    const auto a = frozen_modes(sys, lanczos), b = frozen_modes(sys, lanczos, ModesRun{{}, true});
    ASSERT_LT(lambda(b[0].omega[0]), 0.0);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(lambda(a[0].omega[i]) / lambda(b[0].omega[i]), 1.0, 1e-10) << i;
  }
}

// Shapes: K x = lambda M x to a small residual, x^T M x = 1, and the same as dsbgvx's up to sign.
TEST(LowestModes, ShapesAreMNormalizedEigenvectors) {
  // K positive definite (diagonal >= 1, off-diagonal row sums <= 0.9): the shift is 0. 1200 DOFs:
  // dsbgvx forms its n x n transformation for the vectors.
  const BandedSystem sys = pencil(1200, 2, false, 1.5, 11);
  SparseMatrix K = sys.pattern(), M = sys.pattern();
  sys.assemble(0.0, 0.0, 1.0, K);
  sys.assemble(1.0, 0.0, 0.0, M);
  const DiagonalBlock b{0, 1200, 2, 2};
  const LowestModes l = lowest_modes(K, M, b, 5, true);
  ModesOptions lapack;
  lapack.count = 5;
  lapack.shapes = true;
  lapack.dense_limit = 100;
  const auto ref = frozen_modes(sys, lapack, ModesRun{{}, true});
  for (int i = 0; i < 5; ++i) {
    const Eigen::VectorXd x = l.shapes.col(i);
    EXPECT_NEAR(x.dot(M * x), 1.0, 1e-12);
    EXPECT_LE((K * x - l.lambda[i] * (M * x)).norm(), 1e-10 * (K * x).norm()) << i;
    EXPECT_NEAR(std::abs(x.dot(M * ref[0].shapes.col(i))), 1.0, 1e-9) << i;
  }
  EXPECT_EQ(l.factorizations, 1);  // K is positive definite: the shift 0, one factorization
  EXPECT_EQ(l.shift, 0.0);
}

// The seed scene's links at 450 to 3000 points: the Lanczos frequencies against dsbgvx within the
// references' error (a few eps lambda_max; lambda_max from the highest-frequency bracket).
TEST(LowestModes, SeedLinksEqualDsbgvxWithinItsError) {
  for (const char* points : {"450", "1000", "3000"}) {
    const Scene scene = load_scene(test::seed_scene_path(),
                                   {std::string("mechanism.links.coupler.mass_points=") + points,
                                    std::string("mechanism.links.rocker.mass_points=") + points});
    Model model = build_model(scene);
    model.system->set_time(1.3);
    ModesOptions lanczos;
    lanczos.count = 3;
    const auto a = frozen_modes(*model.system, lanczos), b = frozen_modes(*model.system, lanczos, ModesRun{{}, true});
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      // Gershgorin's bound on lambda_max, within a few per cent of it for these stencils.
      const double bound = 8 * std::numeric_limits<double>::epsilon() * eigenvalue_bound(*model.system, a[k].block);
      for (int i = 0; i < a[k].omega.size(); ++i)
        EXPECT_NEAR(lambda(a[k].omega[i]), lambda(b[k].omega[i]), std::max(bound, 1e-10 * lambda(b[k].omega[i])))
            << points << " points, block " << k << " mode " << i;
    }
  }
}

// The interrupt callback is called inside the solve, and its exception ends it.
TEST(LowestModes, InterruptCallbackEndsTheSolve) {
  const BandedSystem sys = pencil(4000, 2, true, 0.5, 3);
  ModesOptions o;
  o.count = 3;
  o.dense_limit = 100;
  int calls = 0;
  const ModesRun run{[&] {
                       if (++calls == 5) throw std::runtime_error("stop");
                     },
                     false};
  EXPECT_THROW(frozen_modes(sys, o, run), std::runtime_error);
  EXPECT_EQ(calls, 5);
}

// O(n): the lowest mode of a lumped_fd coupler at 20 000 points costs one factorization and a few
// dozen solves, as at 2 000.
TEST(LowestModes, CostIsLinearInTheBlockSize) {
  long solves[2] = {0, 0};
  int i = 0;
  for (const char* points : {"2000", "20000"}) {
    const Scene scene = load_scene(test::seed_scene_path(), {std::string("mechanism.links.coupler.mass_points=") + points});
    Model model = build_model(scene);
    model.system->set_time(0.5);
    SparseMatrix K = model.system->pattern(), M = model.system->pattern();
    model.system->assemble(0.0, 0.0, 1.0, K);
    model.system->assemble(1.0, 0.0, 0.0, M);
    for (const DiagonalBlock& b : diagonal_blocks(model.system->pattern()))
      if (b.size > 1000) {
        const LowestModes l = lowest_modes(K, M, b, 1, false);
        EXPECT_EQ(l.factorizations, 1);
        solves[i] = l.solves;
      }
    ++i;
  }
  EXPECT_GT(solves[0], 0);
  EXPECT_LE(solves[1], 2 * solves[0] + 21);  // the same Lanczos work per mode at ten times the size
}

}  // namespace
}  // namespace flexlink
