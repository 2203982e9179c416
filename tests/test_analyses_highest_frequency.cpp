// analyses/HighestFrequency: the banded bracket of lambda_max against a closed form and against the
// dense generalized eigensolver on the same blocks, its warm start, and analyses/CrankRange against
// the four-bar's closed-form limit positions.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "TestSupport.hpp"
#include "analyses/CrankRange.hpp"
#include "analyses/HighestFrequency.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/Stability.hpp"
#include "core/DiagonalBlocks.hpp"

namespace flexlink {
namespace {

// M = m I, K = k tridiag(-1, 2, -1) (a chain of n masses between two walls), K scaled by (1 + t).
class Chain final : public SecondOrderSystem {
 public:
  Chain(int n, double m, double k) : n_(n), m_(m), k_(k) {
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) {
      t.emplace_back(i, i, 1.0);
      if (i + 1 < n) t.emplace_back(i + 1, i, 1.0), t.emplace_back(i, i + 1, 1.0);
    }
    pattern_.resize(n, n);
    pattern_.setFromTriplets(t.begin(), t.end());
    pattern_.makeCompressed();
  }
  Eigen::Index size() const override { return n_; }
  bool symmetric() const override { return true; }
  void set_time(double t) override { t_ = t, ++revision_; }
  double time() const override { return t_; }
  const SparseMatrix& pattern() const override { return pattern_; }
  void assemble(double cM, double, double cK, SparseMatrix& H) const override {
    for (int j = 0; j < n_; ++j)
      for (SparseMatrix::InnerIterator it(H, j); it; ++it)
        it.valueRef() = it.row() == j ? cM * m_ + cK * 2 * k_ * (1 + t_) : -cK * k_ * (1 + t_);
  }
  void apply(double cM, double, double cK, const Vector& x, Vector& y) const override {
    SparseMatrix H = pattern_;
    assemble(cM, 0, cK, H);
    y = H * x;
  }
  void load(Vector& F) const override { F = Vector::Zero(n_); }
  std::uint64_t matrix_revision() const override { return revision_; }
  bool has_damping() const override { return false; }
  bool mass_is_diagonal() const override { return true; }

 private:
  int n_;
  double m_, k_, t_ = 0;
  std::uint64_t revision_ = 0;
  SparseMatrix pattern_;
};

TEST(HighestFrequency, ChainMatchesTheClosedForm) {
  // lambda_j = (k/m) 4 sin^2(j pi / (2 (n + 1))), j = 1..n: the highest is j = n.
  for (int n : {65, 1000, 20000}) {
    Chain chain(n, 0.01, 3.0e5);
    HighestFrequency estimate;
    const double w = estimate(chain);
    const double exact = std::sqrt(3.0e5 / 0.01 * 4) * std::sin(n * std::numbers::pi / (2.0 * (n + 1)));
    EXPECT_EQ(estimate.banded_blocks(), 1) << n;
    EXPECT_GE(w, exact * (1 - 1e-14)) << n;  // the upper end of the bracket: never below
    EXPECT_LE(w, exact * (1 + HighestFrequency::kRelTol)) << n;
    // The stiffness doubles at t = 1: omega_max grows by sqrt(2), warm-started from t = 0.
    chain.set_time(1.0);
    EXPECT_NEAR(estimate(chain) / (std::sqrt(2.0) * exact), 1.0, 2 * HighestFrequency::kRelTol) << n;
  }
}

// The load form of the seed with a 300-point coupler: the banded bracket on the coupler block (the
// 5- and 10-point links stay dense) against Eigen's dense generalized solver, over the motion.
TEST(HighestFrequency, SeedLinksAgreeWithTheDenseSolverOverTheMotion) {
  const Scene s = load_scene(test::seed_scene_path(), {"mechanism.links.coupler.mass_points=300"});
  Model model = build_model(s);
  HighestFrequency estimate;
  long previous = 0;
  for (double t : {0.0, 0.7, 1.5, 2.2, 3.0}) {
    model.system->set_time(t);
    const double w = estimate(*model.system);
    EXPECT_EQ(estimate.banded_blocks(), 1);
    SparseMatrix M = model.system->pattern(), K = M;
    model.system->assemble(1, 0, 0, M);
    model.system->assemble(0, 0, 1, K);
    double dense = 0;
    for (const DiagonalBlock& b : diagonal_blocks(model.system->pattern())) {
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(dense_block(K, b), dense_block(M, b),
                                                                   Eigen::EigenvaluesOnly);
      ASSERT_EQ(es.info(), Eigen::Success);
      dense = std::max(dense, std::sqrt(es.eigenvalues().maxCoeff()));
    }
    EXPECT_GE(w / dense, 1.0 - 1e-12) << "t = " << t;  // the upper end of the bracket
    EXPECT_LE(w / dense, 1.0 + HighestFrequency::kRelTol) << "t = " << t;
    if (t > 0) EXPECT_LE(estimate.factorizations() - previous, 4) << "warm start, t = " << t;
    previous = estimate.factorizations();
  }
}

// A 20 000-point coupler at consecutive instants of a 2000-step motion: three factorizations an
// instant once warm (against about 35 from Gershgorin's bracket), and the same omega_max as a cold
// estimate at that instant.
TEST(HighestFrequency, TwentyThousandPointsStayCheapWhenWarm) {
  const Scene s = load_scene(test::seed_scene_path(), {"mechanism.links.coupler.mass_points=20000"});
  Model model = build_model(s);
  HighestFrequency warm;
  for (int n = 0; n <= 10; ++n) {
    const long before = warm.factorizations();
    model.system->set_time(3.0 * n / 2000);
    const double w = warm(*model.system);
    EXPECT_EQ(warm.banded_blocks(), 1);
    if (n > 0) EXPECT_LE(warm.factorizations() - before, 3) << "instant " << n;
    if (n == 10) {
      HighestFrequency cold;
      EXPECT_NEAR(cold(*model.system) / w, 1.0, HighestFrequency::kRelTol);
      EXPECT_GE(cold.factorizations(), 20);
    }
  }
}

TEST(CrankRange, NonGrashofFourBarStopsAtItsLimitPositions) {
  // crank 0.5, coupler 0.45, rocker 0.45, ground 0.6: |A - O2| <= 0.9 m, so
  // cos(theta) >= (0.5^2 + 0.6^2 - 0.9^2) / (2 0.5 0.6) = -1/3: theta within +-109.47 deg.
  const Scene s = load_scene(test::seed_scene_path(),
                             {"mechanism.links.crank.length=0.5", "mechanism.links.coupler.length=0.45",
                              "mechanism.links.rocker.length=0.45", "mechanism.ground_length=0.6"});
  const auto parts = build_mechanism(s);
  const CrankRanges r = crank_ranges(*parts->mechanism);
  ASSERT_EQ(r.ranges.size(), 1u);
  EXPECT_FALSE(r.full_turn);
  const double limit = std::acos(-1.0 / 3.0);
  EXPECT_NEAR(r.ranges[0].from, 2 * std::numbers::pi - limit, 1e-6);
  EXPECT_NEAR(r.ranges[0].to, 2 * std::numbers::pi + limit, 1e-6);  // through 0 deg
  EXPECT_NE(describe(r).find("250.5288 .. 469.4712 deg (through 0 deg)"), std::string::npos) << describe(r);
}

// The same loop as a general linkage (its positions continued from the nearest solution): crank 0.5,
// coupler 0.45, rocker 0.45, ground 0.7 reach cos(theta) >= (0.25 + 0.49 - 0.81) / 0.7 = -0.1, the
// range walked from the start angle (30 deg) both ways.
TEST(CrankRange, GeneralLinkageStopsAtItsLimitPositions) {
  const Scene s = load_scene(FLEXLINK_SOURCE_DIR "/input/linkage_vesal_fourbar.yaml",
                             {"mechanism.links.crank.length=0.5", "mechanism.links.coupler.length=0.45",
                              "mechanism.links.rocker.length=0.45"});
  const auto parts = build_mechanism(s);
  const CrankRanges r = crank_ranges(*parts->mechanism);
  ASSERT_EQ(r.ranges.size(), 1u);
  EXPECT_TRUE(r.from_start);
  const double limit = std::acos(-0.1);
  EXPECT_NEAR(r.ranges[0].from, 2 * std::numbers::pi - limit, 1e-6);
  EXPECT_NEAR(r.ranges[0].to, 2 * std::numbers::pi + limit, 1e-6);
}

TEST(CrankRange, SeedTurnsFullyAndAnOpenLoopNowhere) {
  const auto seed = build_mechanism(load_scene(test::seed_scene_path()));
  EXPECT_TRUE(crank_ranges(*seed->mechanism).full_turn);
  const auto open = build_mechanism(load_scene(test::seed_scene_path(), {"mechanism.ground_length=3.0"}));
  const CrankRanges r = crank_ranges(*open->mechanism);
  EXPECT_TRUE(r.ranges.empty());
  EXPECT_FALSE(r.full_turn);
}

}  // namespace
}  // namespace flexlink

