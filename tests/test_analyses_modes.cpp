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
#include "analyses/SteadyRun.hpp"
#include "elements/LumpedFdLink.hpp"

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

// lambda_1 of one element's (K, M) for a given rigid motion and coupling, and its output axial force.
double first_lambda(LumpedFdLink& e, const LinkMotion& motion, const LinkCoupling& coupling) {
  e.update(motion, coupling);
  const int n = e.dofs();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n), M = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> v(e.pattern().size());
  e.values(0, 0, 1, v.data());
  for (std::size_t q = 0; q < v.size(); ++q) K(e.pattern()[q].first, e.pattern()[q].second) = v[q];
  e.values(1, 0, 0, v.data());
  for (std::size_t q = 0; q < v.size(); ++q) M(e.pattern()[q].first, e.pattern()[q].second) = v[q];
  return Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(K, M, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

TEST(AnalysesModes, AxialForceTermsMatchTheEulerColumn) {
  // A static pinned-pinned column under an end load P (tension > 0): omega^2(P) = omega0^2 (1 + P/P_E),
  // P_E = pi^2 EI / L^2, to the difference scheme's O(h^2) (python: 5.3e-4 at N = 20, 1.4e-4 at 40,
  // for P/P_E = 0.3). The load enters as the hinge force on the link at its start, chord-x
  // component: a tension pulls the start hinge towards -x.
  for (const int n : {20, 40}) {
    LinkSpec spec;
    spec.name = "rod";
    spec.length = 0.3;
    spec.mass = 0.0667557;
    spec.mass_points = n;
    spec.E = 2e11;
    spec.I = std::numbers::pi * std::pow(0.006, 4) / 64;
    LumpedFdLink rod(spec);
    const double PE = std::numbers::pi * std::numbers::pi * spec.E * spec.I / (spec.length * spec.length);
    const LinkMotion rest;
    const double l0 = first_lambda(rod, rest, LinkCoupling{});
    for (const double ratio : {-0.3, 0.3, 0.6}) {
      LinkCoupling c;
      c.axial_start = -ratio * PE;
      const double l = first_lambda(rod, rest, c);
      EXPECT_NEAR(l / l0 - 1, ratio, 0.8 * std::abs(ratio) / (n * n)) << "n " << n << " P/P_E " << ratio;
      if (ratio > 0) EXPECT_GT(l, l0);
      if (ratio < 0) EXPECT_LT(l, l0);
    }
  }
}

TEST(AnalysesModes, SliderCrankRodFrequencyFollowsItsForceOverTheCycle) {
  // Over the Ellenbroek slider-crank's revolution: omega1^2 of the rod with the geometric terms,
  // minus omega1^2 without them, equals the first-order shift (pi/L)^2 Nbar/mu - thetadot^2 with
  // Nbar = (2/L) int N(x) cos^2(pi x/L) dx the mode-weighted axial force (tension > 0) and
  // -thetadot^2 the centrifugal shift, to the second-order term ~ (Nbar/P_E)^2: the rod is stiffer
  // in tension, softer in compression.
  const std::string file = FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml";
  const Scene on = load_scene(file), off = load_scene(file, {"model.geometric_stiffness=false"});
  Model a = build_model(on), b = build_model(off);
  const int rod = 1;
  const LinkElement& e = a.system->element(rod);
  const double L = e.length(), mu = 0.0667557 / L;
  const double EI = 2e11 * std::numbers::pi * std::pow(0.006, 4) / 64, PE = std::numbers::pi * std::numbers::pi * EI / (L * L);
  ModesOptions o;
  o.count = 1;
  int tension = 0, compression = 0;
  for (int j = 0; j < 24; ++j) {
    const double t = 2 * std::numbers::pi / 150 * j / 24;
    a.system->set_time(t);
    b.system->set_time(t);
    const double w = frozen_modes(*a.system, o).front().omega[0], w0 = frozen_modes(*b.system, o).front().omega[0];
    // The rod's axial force from its rigid loads (docs/model.md): the chord-x force on the segment
    // right of station k is N_k = Q_O + sum_{j<=k} D_x,j (compression positive), with
    // D_x,j = -m_j (R''.e_x - x_j thetadot^2); tension at station i is -(N_{i-1} + N_i)/2.
    const LinkMotion& mo = a.system->rigid().motion[rod];
    const LinkCoupling& co = a.system->rigid().coupling[rod];
    const Eigen::VectorXd& x = e.stations();
    const Eigen::Vector2d ex(std::cos(mo.theta), std::sin(mo.theta));
    const double mj = 0.0667557 / x.size();
    double nbar = 0, left = co.axial_start;
    for (int i = 0; i < x.size(); ++i) {
      const double right = left - mj * (mo.origin_acc.dot(ex) - x[i] * mo.omega * mo.omega);
      nbar += 2.0 / x.size() * (-(left + right) / 2) * std::pow(std::cos(std::numbers::pi * x[i] / L), 2);
      left = right;
    }
    const double thetadot = a.system->rigid().motion[rod].omega;
    const double predicted = std::pow(std::numbers::pi / L, 2) * nbar / mu - thetadot * thetadot;
    const double shift = w * w - w0 * w0;
    EXPECT_NEAR(shift, predicted, 0.1 * std::abs(predicted) + 0.01 * w0 * w0 * std::pow(nbar / PE, 2))
        << "t " << t << " Nbar/P_E " << nbar / PE;
    if (nbar / PE > 0.01) {
      ++tension;
      EXPECT_GT(w * w + thetadot * thetadot, w0 * w0);
    }
    if (nbar / PE < -0.01) {
      ++compression;
      EXPECT_LT(w * w + thetadot * thetadot, w0 * w0);
    }
  }
  EXPECT_GT(tension, 0);
  EXPECT_GT(compression, 0);
}

}  // namespace
}  // namespace flexlink

namespace flexlink {
namespace {

// modes' summary.json names its frozen crank angles `angles` (it takes no time steps per revolution).
TEST(AnalysesModes, SummaryNamesItsFrozenAngles) {
  const std::filesystem::path dir = test::fresh_dir("modes_angles");
  CycleOptions o;
  o.angles = 6;
  o.modes = 1;
  modes_scene(load_scene(test::seed_scene_path(), {"mechanism.drive={law: constant_speed, omega: 20}"}), dir, o);
  const std::string json = test::read_file(dir / "summary.json");
  EXPECT_NE(json.find("\"angles\": 6"), std::string::npos) << json.substr(0, 300);
  EXPECT_EQ(json.find("steps_per_revolution"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace flexlink
