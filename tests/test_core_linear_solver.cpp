// Linear solvers: every choice gives the same trajectory; factorizations happen only when needed.
#include <gtest/gtest.h>

#include <cmath>

#include "TestSupport.hpp"
#include "core/DiagonalBlocks.hpp"
#include "core/LinearSolver.hpp"

namespace flexlink {
namespace {

TEST(LinearSolver, EverySolverGivesTheSameTrajectory) {
  for (const char* form : {"load", "moment"}) {
    const auto reference = test::run_in_memory({"time.steps=200", std::string("model.form=") + form, "solver.type=dense"});
    for (const char* solver : {"auto", "banded", "cholmod", "umfpack", "sparse_lu"}) {
      if (std::string(form) == "moment" && std::string(solver) == "cholmod") continue;  // not symmetric
      const auto r = test::run_in_memory(
          {"time.steps=200", std::string("model.form=") + form, std::string("solver.type=") + solver});
      EXPECT_LE(test::relative_difference(r, reference), 1e-11) << form << " " << solver;
    }
  }
}

TEST(LinearSolver, BlocksAreTheLinks) {
  for (const char* form : {"load", "moment"}) {
    const Scene s = load_scene(test::seed_scene_path(), {std::string("model.form=") + form});
    Model m = build_model(s);
    const auto blocks = diagonal_blocks(m.system->pattern());
    ASSERT_EQ(blocks.size(), 3u);
    const int sizes[3] = {5, 13, 10};
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(blocks[k].size, sizes[k]);
      const int band = std::string(form) == "load" ? 2 : sizes[k] - 1;  // pentadiagonal or dense
      EXPECT_EQ(blocks[k].lower, band);
      EXPECT_EQ(blocks[k].upper, band);
    }
  }
}

// With the centrifugal and axial-force terms off and a fixed step, M, C and K never change:
// the whole run factors H exactly once (and the initial acceleration uses its own mass solve).
TEST(LinearSolver, ConstantMatricesAreFactoredOnce) {
  for (const char* solver : {"auto", "banded", "cholmod", "umfpack"}) {
    const Scene s = load_scene(test::seed_scene_path(), {"model.geometric_stiffness=false", "time.steps=500",
                                                         "damping.rayleigh_stiffness=1e-4",
                                                         std::string("solver.type=") + solver});
    Model m = build_model(s);
    simulate(s, m, [](const State&, const RigidState&) {});
    EXPECT_EQ(m.solver->factorizations(), 1) << solver;
  }
  // With the geometric terms on, H changes at every step.
  const Scene s = load_scene(test::seed_scene_path(), {"time.steps=500"});
  Model m = build_model(s);
  simulate(s, m, [](const State&, const RigidState&) {});
  EXPECT_EQ(m.solver->factorizations(), 500);
}

// Banded solves on block-diagonal matrices: SPD pentadiagonal blocks (own kernel), an indefinite
// block (LU fallback), a wider block (LAPACK dpbtrf) and a non-symmetric one; residual to round-off.
TEST(LinearSolver, BandedSolvesBlockDiagonalSystems) {
  auto matrix = [](bool with_unsymmetric_block) {
    std::vector<Eigen::Triplet<double, int>> t;
    int start = 0;
    auto block = [&](int n, int band, double shift, bool symmetric) {
      for (int i = 0; i < n; ++i)
        for (int j = std::max(0, i - band); j <= std::min(n - 1, i + band); ++j) {
          const double off = symmetric ? std::cos(1.0 + std::min(i, j) + 2.0 * std::max(i, j))
                                       : std::cos(1.0 + i + 2.0 * j);
          t.emplace_back(start + i, start + j, i == j ? shift + 0.1 * i : off);
        }
      start += n;
    };
    block(50, 2, 6.0, true);   // SPD pentadiagonal: own kernel
    block(40, 2, 0.3, true);   // symmetric indefinite: LU fallback
    block(30, 4, 12.0, true);  // SPD, bandwidth 4: LAPACK dpbtrf
    block(1, 0, 2.0, true);
    if (with_unsymmetric_block) block(20, 3, 9.0, false);
    SparseMatrix A(start, start);
    A.setFromTriplets(t.begin(), t.end());
    A.makeCompressed();
    return A;
  };
  for (bool symmetric : {true, false}) {
    const SparseMatrix A = matrix(!symmetric);
    auto solver = make_linear_solver("banded", symmetric);
    solver->analyze(A);
    solver->factorize(A);
    const Vector b = Vector::LinSpaced(A.rows(), -1.0, 2.0);
    Vector x;
    solver->solve(b, x);
    EXPECT_LE((A * x - b).norm(), 1e-12 * b.norm()) << symmetric;
    solver->factorize(A);  // same values: nothing is factored again
    EXPECT_EQ(solver->factorizations(), 1);
  }
}


// The pentadiagonal blocks are factored and solved together, up to four at a time: each block's
// numbers are bitwise those of the block factored and solved alone. Six blocks of sizes 3 .. 1000,
// one with a pattern short of the full band (scattered into band storage first); then the change
// detection: equal values are not factored again, a change behind the first entries is.
TEST(LinearSolver, InterleavedPentadiagonalBlocksEqualSeparateOnes) {
  const int sizes[] = {3, 4, 17, 1000, 5, 250};
  auto entry = [](int block, int i, int j) {
    const int lo = std::min(i, j), d = std::abs(i - j);
    if (d == 0) return 6.0 + 0.3 * block + 0.5 * std::sin(i);
    if (d == 1) return -1.0 + 0.1 * std::cos(lo + block);
    return 0.4 + 0.1 * std::sin(2.0 * lo);
  };
  auto build = [&](const std::vector<int>& which, double bump) {
    std::vector<Eigen::Triplet<double, int>> t;
    int start = 0;
    for (int b : which) {
      const int n = sizes[b];
      for (int j = 0; j < n; ++j)
        for (int i = std::max(0, j - 2); i <= std::min(n - 1, j + 2); ++i) {
          if (b == 2 && std::abs(i - j) == 2 && std::min(i, j) == 7) continue;  // not the whole band
          const double extra = (b == 3 && i == 900 && j == 900) ? bump : 0.0;
          t.emplace_back(start + i, start + j, entry(b, i, j) + extra);
        }
      start += n;
    }
    SparseMatrix A(start, start);
    A.setFromTriplets(t.begin(), t.end());
    A.makeCompressed();
    return A;
  };
  const std::vector<int> all = {0, 1, 2, 3, 4, 5};
  const SparseMatrix A = build(all, 0.0);
  auto together = make_linear_solver("banded", true);
  together->analyze(A);
  together->factorize(A);
  EXPECT_EQ(together->name(), "banded");  // every block by Cholesky
  const Vector b = Vector::LinSpaced(A.rows(), -1.0, 2.0).array().sin();
  Vector x;
  together->solve(b, x);
  EXPECT_LE((A * x - b).norm(), 1e-12 * b.norm());
  int offset = 0;
  for (int k : all) {
    const SparseMatrix Ak = build({k}, 0.0);
    auto alone = make_linear_solver("banded", true);
    alone->analyze(Ak);
    alone->factorize(Ak);
    Vector xk;
    alone->solve(b.segment(offset, sizes[k]), xk);
    EXPECT_TRUE(xk == x.segment(offset, sizes[k])) << "block " << k;  // bitwise
    offset += sizes[k];
  }
  together->factorize(A);  // the same values: nothing is factored
  EXPECT_EQ(together->factorizations(), 1);
  const SparseMatrix B = build(all, 1.0);  // one entry deep inside block 3 changes
  together->factorize(B);
  EXPECT_EQ(together->factorizations(), 2);
  Vector y;
  together->solve(b, y);
  EXPECT_LE((B * y - b).norm(), 1e-12 * b.norm());
  together->factorize(B);
  EXPECT_EQ(together->factorizations(), 2);
  together->factorize(A);  // back: block 3's first entries are equal, the rest compared in full
  EXPECT_EQ(together->factorizations(), 3);
  Vector z;
  together->solve(b, z);
  EXPECT_TRUE(z == x);
}

}  // namespace
}  // namespace flexlink
