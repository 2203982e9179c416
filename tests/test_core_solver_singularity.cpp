// Singularity tests of every linear solver kind: independent of the matrix's scale and size
// (a well-conditioned system is factored at 1e-300 and 1e300 and from 10 to 2000 unknowns),
// and a truly singular system (a zero row, two equal rows) refused with the estimate named.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "TestSupport.hpp"
#include "core/Error.hpp"
#include "core/LinearSolver.hpp"

namespace flexlink {
namespace {

// The solver kinds, each with the system it is promised: banded twice (Cholesky for a symmetric
// system, its own kernel at bandwidth 2 and LAPACK's dpbtrf wider; LU for a general one).
struct Kind {
  const char* type;
  bool symmetric;
};
const Kind kKinds[] = {{"dense", false},   {"banded", true},  {"banded", false},
                       {"sparse_lu", false}, {"cholmod", true}, {"umfpack", false}};

std::string label(const Kind& k) { return std::string(k.type) + (k.symmetric ? " (symmetric)" : " (general)"); }

using Entry = std::function<double(int, int)>;

// A symmetric, strictly diagonally dominant band matrix (eigenvalues within [0.9, 9.1]: condition
// below 11 at every size): diagonal 5 + 0.5 sin(i), first off-diagonals within 1.2, second within
// 0.6, the rest of the band 0.1 / |i - j|.
double base_entry(int i, int j) {
  const int d = std::abs(i - j), lo = std::min(i, j);
  if (d == 0) return 5.0 + 0.5 * std::sin(i);
  if (d == 1) return -1.0 + 0.2 * std::cos(lo);
  if (d == 2) return 0.5 + 0.1 * std::sin(2.0 * lo);
  return 0.1 / d;  // bandwidth > 2: 0.1 (1/3 + 1/4) < 0.06 more per side
}

// The n x n matrix of `entry` on the full band of half-width `band` (explicit zeros kept: the
// pattern is the same for the regular and the singular variants), times `scale`.
SparseMatrix band_matrix(int n, int band, double scale, const Entry& entry) {
  std::vector<Eigen::Triplet<double, int>> t;
  for (int j = 0; j < n; ++j)
    for (int i = std::max(0, j - band); i <= std::min(n - 1, j + band); ++i) t.emplace_back(i, j, scale * entry(i, j));
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

// Factors A and solves A x = b; ||A x - b||_inf relative to ||b||_inf (norms without squares: the
// solution of a matrix scaled by 1e-300 is of size 1e300).
double relative_residual(LinearSolver& solver, const SparseMatrix& A) {
  solver.analyze(A);
  solver.factorize(A);
  const Vector b = Vector::LinSpaced(A.rows(), -1.0, 2.0);
  Vector x;
  solver.solve(b, x);
  return (A * x - b).lpNorm<Eigen::Infinity>() / b.lpNorm<Eigen::Infinity>();
}

TEST(SolverSingularity, WellConditionedSystemsAtAnyScaleAndSizeAreNotSingular) {
  for (const Kind& kind : kKinds)
    for (int n : {10, 100, 1000, 2000})
      for (double scale : {1e-300, 1.0, 1e300})
        for (int band : {2, 4}) {
          if (band == 4 && std::string(kind.type) != "banded") continue;  // the other kinds: one system
          auto solver = make_linear_solver(kind.type, kind.symmetric);
          const SparseMatrix A = band_matrix(n, band, scale, base_entry);
          double r = 0;
          EXPECT_NO_THROW(r = relative_residual(*solver, A))
              << label(kind) << " n = " << n << " scale = " << scale << " band = " << band;
          EXPECT_LE(r, 1e-13) << label(kind) << " n = " << n << " scale = " << scale << " band = " << band;
        }
}

// The same with a general (non-symmetric) system for the LU kinds: the upper band differs.
TEST(SolverSingularity, WellConditionedGeneralSystemsAreNotSingular) {
  const Entry general = [](int i, int j) { return i < j ? 0.7 * base_entry(i, j) : base_entry(i, j); };
  for (const Kind& kind : kKinds) {
    if (kind.symmetric) continue;
    for (int n : {10, 2000})
      for (double scale : {1e-300, 1e300}) {
        auto solver = make_linear_solver(kind.type, false);
        double r = 0;
        EXPECT_NO_THROW(r = relative_residual(*solver, band_matrix(n, 2, scale, general))) << label(kind) << " " << n;
        EXPECT_LE(r, 1e-13) << label(kind) << " n = " << n << " scale = " << scale;
      }
  }
}

// The message of the NumericalError that factorize() throws, or "" when it does not throw.
std::string refusal(LinearSolver& solver, const SparseMatrix& A) {
  solver.analyze(A);
  try {
    solver.factorize(A);
  } catch (const NumericalError& e) {
    return e.what();
  }
  return "";
}

// Row z zero (and column z for a symmetric kind); rows z and z + 1 equal (and the columns), both
// inside the pentadiagonal pattern (entry (z, z - 2) is made zero first).
TEST(SolverSingularity, SingularSystemsAreRefusedWithTheEstimateNamed) {
  for (const Kind& kind : kKinds)
    for (int n : {10, 100, 2000})
      for (double scale : {1e-300, 1.0, 1e300}) {
        const int z = n / 2;
        const Entry zero_row = [&](int i, int j) {
          return i == z || (kind.symmetric && j == z) ? 0.0 : base_entry(i, j);
        };
        const Entry equal_rows = [&](int i, int j) {
          const auto within = [&](int p, int q) {  // the base without entry (z, z - 2), 0 off the band
            if (std::abs(p - q) > 2 || (p == z && q == z - 2) || (kind.symmetric && q == z && p == z - 2)) return 0.0;
            return base_entry(p, q);
          };
          const int p = i == z + 1 ? z : i, q = kind.symmetric && j == z + 1 ? z : j;
          return within(p, q);
        };
        for (const auto& [what, entry] : {std::pair<const char*, Entry>{"zero row", zero_row}, {"equal rows", equal_rows}}) {
          auto solver = make_linear_solver(kind.type, kind.symmetric);
          const SparseMatrix A = band_matrix(n, 2, scale, entry);
          if (!kind.symmetric && std::string(what) == "equal rows") {
            ASSERT_EQ(Eigen::MatrixXd(A.row(z)), Eigen::MatrixXd(A.row(z + 1)));
          }
          const std::string message = refusal(*solver, A);
          const std::string where = label(kind) + " " + what + " n = " + std::to_string(n) + " scale = " + ::testing::PrintToString(scale);
          EXPECT_FALSE(message.empty()) << where << ": not refused";
          if (message.empty()) continue;
          EXPECT_EQ(message.rfind(std::string(kind.type) + ": the matrix is ", 0), 0u) << where << ": " << message;
          // The estimate that decided: rcond (0 for an exact zero pivot), or CHOLMOD's status for a
          // pivot that is not positive.
          const bool named = message.find("rcond") != std::string::npos ||
                             (std::string(kind.type) == "cholmod" && message.find("CHOLMOD_NOT_POSDEF") != std::string::npos);
          EXPECT_TRUE(named) << where << ": " << message;
        }
      }
}

// The seed scene with its links' mass points x10 (280 DOFs) and x36 (1008): every solver runs
// (the dense one used to call H singular from its determinant's underflow) and gives the banded
// solver's deflections. At the seed's own step (dt = 0.1 s) H = 4 M / dt^2 + K is dominated by
// the links' bending stiffness, whose condition number grows like N^4 (about 1e10 for the x36
// coupler): there the five solvers' trajectories differ pairwise, banded no more than the others,
// by 2-4e-8 of the peak at x36 and 2-5e-10 at x10 (measured), their rounding amplified by
// cond(H), and are held to 1e-7 of the peak. At dt = 1e-5 s (the same 30 steps over 0.3 ms),
// where 4 M / dt^2 dominates, they agree to 1-4e-12 of the peak and are held to 1e-10.
TEST(SolverSingularity, SeedSceneRefinedRunsWithEverySolver) {
  for (int s : {10, 36})
    for (const auto& [end, tolerance] : {std::pair<const char*, double>{"3", 1e-7}, {"3e-4", 1e-10}}) {
      const std::vector<std::string> scene = {"time.end=" + std::string(end),
                                              "mechanism.links.crank.mass_points=" + std::to_string(5 * s),
                                              "mechanism.links.coupler.mass_points=" + std::to_string(13 * s),
                                              "mechanism.links.rocker.mass_points=" + std::to_string(10 * s)};
      auto with = [&](const std::string& solver) {
        std::vector<std::string> o = scene;
        o.push_back("solver.type=" + solver);
        return o;
      };
      const test::Trajectory banded = test::run_in_memory(with("banded"));
      ASSERT_EQ(banded.u.front().size(), 28 * s);
      ASSERT_EQ(banded.u.size(), 31u);
      for (const char* solver : {"auto", "cholmod", "umfpack", "sparse_lu", "dense"}) {
        test::Trajectory r;
        ASSERT_NO_THROW(r = test::run_in_memory(with(solver))) << solver << " x" << s << " end " << end;
        ASSERT_EQ(r.u.size(), banded.u.size());
        EXPECT_LE(test::relative_difference(r, banded), tolerance) << solver << " x" << s << " end " << end;
      }
    }
}

}  // namespace
}  // namespace flexlink
