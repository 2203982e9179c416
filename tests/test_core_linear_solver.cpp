// Linear solvers: every choice gives the same trajectory; factorizations happen only when needed.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace flexlink
