// Frozen-configuration frequencies: equal to the eigenvalues of the assembled M, K; the banded path
// equal to the dense one; at zero speed with geometric terms off, the pinned-pinned beam's.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "TestSupport.hpp"
#include "analyses/FrozenModes.hpp"
#include "analyses/Simulation.hpp"

namespace flexlink {
namespace {

// Whole-system eigenvalues of (K, M) from the assembled matrices, dense, ascending.
std::vector<double> assembled_lambdas(const SecondOrderSystem& sys) {
  SparseMatrix M = sys.pattern(), K = sys.pattern();
  sys.assemble(1.0, 0.0, 0.0, M);
  sys.assemble(0.0, 0.0, 1.0, K);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(K), Eigen::MatrixXd(M),
                                                                Eigen::EigenvaluesOnly);
  std::vector<double> out(es.eigenvalues().data(), es.eigenvalues().data() + es.eigenvalues().size());
  return out;
}

TEST(AnalysesModes, FrequenciesEqualTheAssembledEigenvalues) {
  const Scene scene = load_scene(test::seed_scene_path());
  Model model = build_model(scene);
  for (const double t : {0.0, 1.3, 2.9}) {
    model.system->set_time(t);
    ModesOptions o;
    o.count = 1000;  // every mode of every block
    std::vector<double> lambdas;
    for (const BlockModes& b : frozen_modes(*model.system, o))
      for (const double w : b.omega) lambdas.push_back(w >= 0 ? w * w : -w * w);
    std::sort(lambdas.begin(), lambdas.end());
    const std::vector<double> ref = assembled_lambdas(*model.system);
    ASSERT_EQ(lambdas.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_NEAR(lambdas[i], ref[i], 1e-10 * std::abs(ref[i])) << i;
  }
}

TEST(AnalysesModes, BandedPathEqualsDense) {
  const Scene scene = load_scene(test::seed_scene_path(),
                                 {"mechanism.links.coupler.mass_points=450", "mechanism.links.rocker.mass_points=420"});
  Model model = build_model(scene);
  model.system->set_time(2.0);
  ModesOptions dense, banded;
  dense.count = 100000;
  banded.count = 6;
  dense.dense_limit = 1000;
  banded.dense_limit = 100;
  dense.shapes = banded.shapes = true;
  const auto a = frozen_modes(*model.system, dense), b = frozen_modes(*model.system, banded);
  ASSERT_EQ(a.size(), b.size());
  SparseMatrix M = model.system->pattern();
  model.system->assemble(1.0, 0.0, 0.0, M);
  std::vector<double> lambda_max;  // the dense call computed every mode
  for (const BlockModes& m : a) lambda_max.push_back(m.omega.cwiseAbs2().maxCoeff());
  for (std::size_t k = 0; k < a.size(); ++k) {
    // Either solver computes lambda to a backward error of a few eps lambda_max (the block's
    // largest eigenvalue, ~1e14 at 450 points), which for the low modes is above 1e-10 relative:
    // compare within that bound.
    for (int i = 0; i < b[k].omega.size(); ++i) {
      const double la = a[k].omega[i] * a[k].omega[i], lb = b[k].omega[i] * b[k].omega[i];
      EXPECT_NEAR(lb, la, 4 * std::numeric_limits<double>::epsilon() * lambda_max[k]) << k << " " << i;
    }
    // Shapes agree up to sign and are M-normalized.
    const Eigen::MatrixXd Mb = dense_block(M, b[k].block);
    for (int i = 0; i < b[k].shapes.cols(); ++i) {
      EXPECT_NEAR(b[k].shapes.col(i).dot(Mb * b[k].shapes.col(i)), 1.0, 1e-10);
      EXPECT_NEAR(std::abs(b[k].shapes.col(i).dot(Mb * a[k].shapes.col(i))), 1.0, 1e-8);
    }
  }
}

TEST(AnalysesModes, ZeroSpeedGivesThePinnedPinnedBeam) {
  // The coupler (L = 0.8 m, EI = 40 N m^2, m = 0.314 kg) at rest: omega_k = (k pi/L)^2 sqrt(EI L/m)
  // to the finite-difference error. That error is the second difference's, -(k pi h/L)^2/12 with
  // h = L/N: the relative error times N^2/k^2 tends to pi^2/12 = 0.822 (0.760 at N = 20, 0.807 at 80,
  // from the exact discrete eigenvalues of the load form's K_e and M).
  double previous = 0;
  for (const int n : {20, 40, 80}) {
    const Scene scene = load_scene(test::seed_scene_path(),
                                   {"mechanism.drive.omega0=0", "mechanism.drive.alpha=0", "model.geometric_stiffness=false",
                                    "mechanism.links.coupler.mass_points=" + std::to_string(n)});
    Model model = build_model(scene);
    model.system->set_time(0.0);
    ModesOptions o;
    o.count = 3;
    const auto modes = frozen_modes(*model.system, o);
    const BlockModes& coupler = modes[1];
    ASSERT_EQ(coupler.block.size, n);
    const double L = 0.8, EI = 200e9 * 2e-10, mu = 0.314 / L;
    double worst = 0;
    for (int k = 1; k <= 3; ++k) {
      const double exact = std::pow(k * std::numbers::pi / L, 2) * std::sqrt(EI / mu);
      const double rel = std::abs(coupler.omega[k - 1] - exact) / exact;
      EXPECT_NEAR(rel * n * n / (k * k), std::numbers::pi * std::numbers::pi / 12, 0.07) << "n " << n << " k " << k;
      EXPECT_LT(coupler.omega[k - 1], exact);  // the lumped-mass difference scheme is softer
      worst = std::max(worst, std::abs(coupler.omega[0] - std::pow(std::numbers::pi / L, 2) * std::sqrt(EI / mu)));
    }
    if (previous > 0) EXPECT_LT(worst, 0.3 * previous) << n;
    previous = worst;
  }
}

}  // namespace
}  // namespace flexlink
