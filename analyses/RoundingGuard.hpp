#pragma once
// The rounding guard: how many of double precision's digits a link's discretisation loses.
//
// Solving with K (every step solves with K + c M, whose conditioning for the link's own slow
// response is that of K) loses about log10(lambda_max / lambda_1) digits, lambda the eigenvalues of
// the link's block of K x = lambda M x at t = 0: a result is moved by about
//     e = eps lambda_max / lambda_1        (eps = 2.2e-16)
// relative. For a lumped_fd link of N points lambda_max / lambda_1 is about 0.16 N^4 (the
// finite-difference stencil's top and the pinned beam's first eigenvalue), so e reaches 1e-3 near
// 2 200 points. The seed's coupler peak (30 steps) against 130 points: 3 900 points +0.03 %
// (e = 1.1 %), 7 800 points -1.3 % (e = 17 %); issue 21 reports +1.4 % and -12 % (e is a bound).
//
// lambda_1 comes from analyses/LowestModes (shift-invert Lanczos, O(n)) or the dense solver of a
// small block, lambda_max from Gershgorin's bound (analyses/HighestFrequency's eigenvalue_bound,
// O(nnz): lambda_max itself to O(1/N^2) for the finite-difference stencil, above it otherwise: the
// estimate errs on the safe side; the bound `modes` refuses a frequency with). Checked only for the
// blocks with a diagonal mass (every lumped_fd link, a hermite_fe link with lumped mass) of a
// symmetric system: a consistent mass or the moment form have no linear lambda_max here.
//
//  - run and validate (run_scene, the CLI): a warning (analyses/Warnings, summary.json "warnings") when
//    e > kWarnRoundingError (1e-4, a tenth of the default accuracy target), naming the link, its
//    points, e, the number of points that keeps e below 1e-4 and hermite_fe; the run's outputs are
//    still written, as for every warning;
//  - steady, sweep and Python's steady and sweep (whose results are a few numbers a designer takes
//    at face value, with no warnings list): refused (InputError at the link's mass_points, or
//    elements, key) with the same words when e > kRefuseRoundingError (1e-3, the default accuracy
//    target).
#include <functional>
#include <string>
#include <vector>

#include "core/Scene.hpp"

namespace flexlink {

inline constexpr double kRefuseRoundingError = 1e-3;
inline constexpr double kWarnRoundingError = 1e-4;

struct Model;

struct RoundingLoss {
  std::string names;     // the link(s) of the block
  int dofs = 0;          // of the block
  double lambda_1 = 0, lambda_max = 0;
  double error = 0;      // eps lambda_max / |lambda_1|
  double digits = 0;     // log10(lambda_max / |lambda_1|)
};

// Every checked block's loss at t = 0 (the model is left at t = 0). `interrupt` may be empty.
std::vector<RoundingLoss> rounding_losses(Model& model, const std::function<void()>& interrupt = {});

// One warning per block beyond kWarnRoundingError.
std::vector<std::string> rounding_warnings(const Scene& scene, Model& model, const std::function<void()>& interrupt = {});
// Throws InputError for the first block beyond kRefuseRoundingError.
void require_rounding(const Scene& scene, Model& model, const std::function<void()>& interrupt = {});

}  // namespace flexlink
