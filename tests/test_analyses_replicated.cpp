// Several right-hand sides stored row by row with a width per row (LinearSolver::solve_rows, the
// layout of a ReplicatedSystem's vectors): every solver gives each one what solve() gives it, and
// ReplicatedSystem refuses widths that differ on coupled rows; its products are the assembled base
// matrix's for every copy.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "DenseTestSystem.hpp"
#include "TestSupport.hpp"
#include "analyses/Simulation.hpp"
#include "core/DiagonalBlocks.hpp"
#include "analyses/ReplicatedSystem.hpp"
#include "core/LinearSolver.hpp"

namespace flexlink {
namespace {

// Three independent SPD blocks: pentadiagonal (6, the banded kernel), bandwidth 3 (5, LAPACK) and
// tridiagonal (4, LAPACK).
SparseMatrix three_blocks() {
  std::vector<Eigen::Triplet<double>> t;
  int offset = 0;
  for (const auto& [size, band] : std::vector<std::pair<int, int>>{{6, 2}, {5, 3}, {4, 1}}) {
    for (int i = 0; i < size; ++i)
      for (int j = std::max(0, i - band); j <= std::min(size - 1, i + band); ++j)
        t.emplace_back(offset + i, offset + j, i == j ? 10.0 + i : 1.0 / (1 + i + j));
    offset += size;
  }
  SparseMatrix A(offset, offset);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

TEST(ReplicatedSolve, SolveRowsGivesEveryRightHandSideWhatSolveGives) {
  const SparseMatrix A = three_blocks();
  const int n = static_cast<int>(A.rows());
  std::vector<int> width(n);
  for (int i = 0; i < n; ++i) width[i] = i < 6 ? 3 : i < 11 ? 1 : 2;
  std::vector<int> start(n + 1, 0);
  for (int i = 0; i < n; ++i) start[i + 1] = start[i] + width[i];
  Vector b(start[n]);
  for (Eigen::Index q = 0; q < b.size(); ++q) b[q] = std::sin(1.0 + q);
  for (const auto& [type, symmetric] : std::vector<std::pair<std::string, bool>>{
           {"banded", true}, {"banded", false}, {"auto", true}, {"cholmod", true}, {"umfpack", false},
           {"sparse_lu", false}, {"dense", false}}) {
    auto solver = make_linear_solver(type, symmetric);
    solver->analyze(A);
    solver->factorize(A);
    Vector x = Vector::Constant(start[n], -1.0);
    solver->solve_rows(b.data(), x.data(), start);
    for (int c = 0; c < 3; ++c) {
      Vector bc = Vector::Zero(n), xc;
      for (int i = 0; i < n; ++i)
        if (c < width[i]) bc[i] = b[start[i] + c];
      solver->solve(bc, xc);
      for (int i = 0; i < n; ++i)
        if (c < width[i]) EXPECT_EQ(x[start[i] + c], xc[i]) << type << " symmetric " << symmetric << " copy " << c << " row " << i;
    }
  }
}

TEST(ReplicatedSolve, WidthsMustAgreeOnCoupledRows) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(2, 2), C = Eigen::MatrixXd::Zero(2, 2);
  testing::DenseTestSystem sys(
      M, C, [](double) { return Eigen::MatrixXd(Eigen::Matrix2d{{2, -1}, {-1, 2}}); },
      [](double) { return Vector(Vector::Zero(2)); });
  EXPECT_THROW(ReplicatedSystem(sys, 2, false, {1, 2}), std::invalid_argument);  // one block, two widths
  EXPECT_THROW(ReplicatedSystem(sys, 2, false, {3, 3}), std::invalid_argument);  // more than the copies
  EXPECT_THROW(ReplicatedSystem(sys, 2, false, {0, 0}), std::invalid_argument);
  EXPECT_THROW(ReplicatedSystem(sys, 2, false, {2}), std::invalid_argument);     // one width per row
  const ReplicatedSystem rep(sys, 3, false, {2, 2});
  EXPECT_EQ(rep.size(), 4);
  EXPECT_EQ(rep.index(1, 1), 3);
  // The product of each held copy is the base's.
  Vector x(4), y, xc(2), yc;
  x << 1, 2, 3, 4;
  rep.apply(0.0, 0.0, 1.0, x, y);
  for (int c = 0; c < 2; ++c) {
    xc << x[rep.index(0, c)], x[rep.index(1, c)];
    sys.apply(0.0, 0.0, 1.0, xc, yc);
    EXPECT_EQ(y[rep.index(0, c)], yc[0]);
    EXPECT_EQ(y[rep.index(1, c)], yc[1]);
  }
}

// The seed model (diagonal mass in a pentadiagonal pattern): a mass-only product takes the diagonal
// shortcut, the others the compacted rows; each copy's result is the assembled base matrix's
// product, to the bit, for copies of different widths.
TEST(ReplicatedSystem, ProductsAreTheAssembledBaseMatrixs) {
  Model model = build_model(load_scene(test::seed_scene_path()));
  SecondOrderSystem& sys = *model.system;
  ASSERT_TRUE(sys.mass_is_diagonal());
  sys.set_time(0.013);
  const auto n = sys.size();
  std::vector<int> widths(n);
  for (const DiagonalBlock& b : diagonal_blocks(sys.pattern()))
    std::fill_n(widths.begin() + b.offset, b.size, 1 + b.offset % 4);
  const ReplicatedSystem rep(sys, 4, false, widths);
  Vector x(rep.size());
  for (Eigen::Index q = 0; q < x.size(); ++q) x[q] = std::sin(0.7 + 1.3 * q);
  for (const auto& [cM, cC, cK] : std::vector<std::tuple<double, double, double>>{
           {1, 0, 0}, {2.5, 0, 0}, {0, 0, 1}, {0, 1, 0}, {3, 0.5, 1}}) {
    Vector y;
    rep.apply(cM, cC, cK, x, y);
    SparseMatrix H = sys.pattern();
    sys.assemble(cM, cC, cK, H);
    for (int c = 0; c < 4; ++c) {
      Vector xc = Vector::Zero(n);
      for (Eigen::Index i = 0; i < n; ++i)
        if (c < widths[i]) xc[i] = x[rep.index(i, c)];
      const Vector yc = H * xc;
      for (Eigen::Index i = 0; i < n; ++i)
        if (c < widths[i]) EXPECT_EQ(y[rep.index(i, c)], yc[i]) << cM << " " << cC << " " << cK << " copy " << c << " row " << i;
    }
  }
}

}  // namespace
}  // namespace flexlink
