// Finite-element links coupled through their hinges: the assembled matrix against a hand assembly,
// symmetry and positive definiteness (CHOLMOD), every mechanism, and the agreement with lumped_fd.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <vector>

#include "TestSupport.hpp"
#include "analyses/Simulation.hpp"
#include "core/LinearSolver.hpp"
#include "elements/HermiteFeLink.hpp"

namespace flexlink {
namespace {

Eigen::MatrixXd dense_local(const LinkElement& e, double cM, double cC, double cK) {
  std::vector<double> v(e.pattern().size());
  e.values(cM, cC, cK, v.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(e.dofs(), e.dofs());
  for (std::size_t k = 0; k < v.size(); ++k) H(e.pattern()[k].first, e.pattern()[k].second) = v[k];
  return H;
}

Eigen::MatrixXd dense_global(const ElasticModel& sys, double cM, double cC, double cK) {
  SparseMatrix H = sys.pattern();
  sys.assemble(cM, cC, cK, H);
  return Eigen::MatrixXd(H);
}

const char* kSliderCrank = R"(schema: 1
mechanism:
  type: slider_crank
  material: {E: 2.0e11, density: 7870}
  section: {rectangle: {width: 0.008, height: 0.008}}
  links:
    crank: {length: 0.15, elements: 2}
    rod:   {length: 0.3, elements: 2}
  slider: {mass: 0.075552}
  drive: {law: constant_speed, theta0_deg: 20, omega: 150}
model: {element: hermite_fe}
damping: {rayleigh_mass: 2.0, rayleigh_stiffness: 1.0e-4}
time: {end: 0.01, steps: 10}
)";

// Slider-crank, 2 elements per link, crank clamped to its shaft. By hand: the crank keeps nodes 1
// and 2 (u, v, phi; node 2's translations global) -> global 0..5; the rod's start shares the crank
// tip's translations (global 3, 4), then its own rotation 6, node 1 (7, 8, 9), and at the slider
// the translation along the guide (10) and the rotation (11). H = sum P_k^T H_k P_k.
TEST(HermiteFeCoupling, SharedHingeAssemblyMatchesAHandAssembly) {
  const Scene scene = load_scene(test::write_scene(kSliderCrank));
  Model m = build_model(scene);
  ElasticModel& sys = *m.system;
  ASSERT_EQ(sys.size(), 12);
  sys.set_time(0.0037);
  const std::vector<std::vector<int>> hand = {{0, 1, 2, 3, 4, 5}, {3, 4, 6, 7, 8, 9, 10, 11}};
  const double cM = 1.7e6, cC = 2.1e3, cK = 1.0;
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(12, 12);
  Eigen::VectorXd f_expected = Eigen::VectorXd::Zero(12);
  for (int k = 0; k < 2; ++k) {
    const LinkElement& e = sys.element(k);
    ASSERT_EQ(e.dofs(), static_cast<int>(hand[k].size())) << e.name();
    const Eigen::MatrixXd Hk = dense_local(e, cM, cC, cK);
    Eigen::VectorXd fk(e.dofs());
    e.load(fk);
    for (int i = 0; i < e.dofs(); ++i) {
      f_expected[hand[k][i]] += fk[i];
      for (int j = 0; j < e.dofs(); ++j) expected(hand[k][i], hand[k][j]) += Hk(i, j);
    }
  }
  const Eigen::MatrixXd H = dense_global(sys, cM, cC, cK);
  EXPECT_LT((H - expected).norm(), 1e-13 * expected.norm());
  EXPECT_LT((H - H.transpose()).norm(), 1e-13 * H.norm());
  Vector f;
  sys.load(f);
  EXPECT_LT((f - f_expected).norm(), 1e-13 * f_expected.norm());
  // The two ends of hinge A really are one point: the crank tip's global translations.
  const auto& crank = dynamic_cast<const HermiteFeLink&>(sys.element(0));
  const auto& rod = dynamic_cast<const HermiteFeLink&>(sys.element(1));
  EXPECT_EQ(sys.dof_map().indices(0)[crank.translation_dof(1, 0)], sys.dof_map().indices(1)[rod.translation_dof(0, 0)]);
  EXPECT_EQ(sys.dof_map().indices(0)[crank.translation_dof(1, 1)], sys.dof_map().indices(1)[rod.translation_dof(0, 1)]);
  // apply() is the assembled matrix.
  const Vector x = Vector::LinSpaced(12, -1, 1);
  Vector y;
  sys.apply(cM, cC, cK, x, y);
  EXPECT_LT((y - H * x).norm(), 1e-12 * (H * x).norm());
}

// The seed four-bar with finite-element links, crank clamped or pinned: the stiffness at the start
// (nearly at rest) is positive definite (the linkage's rigid mode is held by the crank's shaft or,
// pinned, by its chord), the Newmark matrix H = 4/dt^2 M + 2/dt C + K is symmetric positive definite
// during the motion, CHOLMOD factors it, and auto chooses CHOLMOD for the coupled matrix.
TEST(HermiteFeCoupling, FourBarMatrixIsSymmetricPositiveDefinite) {
  for (const std::string root : {"clamped", "pinned"}) {
    const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml",
                                   {"model.crank_root=" + root, "time.steps=30"});
    Model m = build_model(scene);
    ElasticModel& sys = *m.system;
    sys.set_time(0.0);
    const Eigen::MatrixXd K = dense_global(sys, 0, 0, 1);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << root;
    for (double t : {0.5, 1.7, 3.0}) {
      sys.set_time(t);
      const double dt = 1e-3;
      SparseMatrix H = sys.pattern();
      sys.assemble(4 / (dt * dt), 2 / dt, 1, H);
      const Eigen::MatrixXd D(H);
      EXPECT_LT((D - D.transpose()).norm(), 1e-14 * D.norm()) << root << " t = " << t;
      auto cholmod = make_linear_solver("cholmod", true);
      cholmod->analyze(H);
      EXPECT_NO_THROW(cholmod->factorize(H)) << root << " t = " << t;
      auto chosen = make_linear_solver("auto", sys.symmetric());
      chosen->analyze(H);
      chosen->factorize(H);
      EXPECT_NE(chosen->name().find("cholmod"), std::string::npos) << chosen->name();
      // And the solution is the dense one.
      const Vector b = Vector::LinSpaced(sys.size(), 1, 2);
      Vector x;
      cholmod->solve(b, x);
      EXPECT_LT((D * x - b).norm(), 1e-10 * b.norm());
    }
  }
}

// CHOLMOD's symbolic analysis is done once per operator (integrators/Integrator.cpp) and the numeric
// factorization only when a value changed: with the linkage at rest (drive speed 0) every matrix is
// constant, so 100 steps factor H once, crank clamped or pinned (the pinned crank's neighbour reads
// the crank's chord as its guide, and sees that it did not move); moving, every step refactors
// (the chord angles turn the shared hinges' frames, and K_g(t) changes).
TEST(HermiteFeCoupling, FactorsOnlyWhenValuesChange) {
  for (const std::string root : {"clamped", "pinned"}) {
    for (const bool moving : {false, true}) {
      std::vector<std::string> set = {"model.crank_root=" + root, "time.steps=100", "time.end=0.1"};
      if (!moving) set.push_back("mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 0}");
      const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml", set);
      Model m = build_model(scene);
      simulate(scene, m, [](const State&, const RigidState&) {});
      const long newmark = m.solver->factorizations();
      if (moving) EXPECT_GE(newmark, 100) << root;
      else EXPECT_LE(newmark, 2) << root << ": the mass solve of the start and one H";
    }
  }
}

// Mid-span deflection of link `k` (relative to its deformed chord) over a run, from the element's
// output mapping; peak |value| returned.
double midspan_peak(const Scene& scene, int k) {
  Model m = build_model(scene);
  double peak = 0;
  Eigen::VectorXd local;
  StationOutput out;
  simulate(scene, m, [&](const State& s, const RigidState&) {
    m.system->local_values(k, s.u, local);
    m.system->element(k).output(local, kDeflection, out);
    const int mid = static_cast<int>(out.deflection.size()) / 2;
    peak = std::max(peak, std::abs(out.deflection[mid]));
  });
  return peak;
}

// Simeon's slider-crank rod: as the elements are refined (2, 4, 8, 16) the mid-span peak converges
// (successive differences shrink), and the converged finite-element peak and lumped_fd's (N = 41)
// agree within 3 %.
TEST(HermiteFeCoupling, SimeonRodConvergesAndAgreesWithLumpedFd) {
  const std::string file = FLEXLINK_SOURCE_DIR "/input/slider_crank_simeon_fe.yaml";
  std::vector<double> peaks;
  for (int k : {2, 4, 8, 16})
    peaks.push_back(midspan_peak(load_scene(file, {"mechanism.links.rod.elements=" + std::to_string(k)}), 1));
  for (std::size_t i = 2; i < peaks.size(); ++i)
    EXPECT_LT(std::abs(peaks[i] - peaks[i - 1]), std::abs(peaks[i - 1] - peaks[i - 2])) << i;
  const double lumped = midspan_peak(
      load_scene(file, {"model.element=lumped_fd", "mechanism.links.rod={length: 0.3, mass_points: 41}"}), 1);
  EXPECT_NEAR(peaks.back() / lumped, 1.0, 0.03) << peaks.back() << " vs " << lumped;
}

}  // namespace
}  // namespace flexlink
