// Accuracy of the constant-speed analyses (analyses/Accuracy, docs/analyses.md "Accuracy"): the
// steady state's scheme maps unresolved damped modes as the physics does, rho converges in the step,
// the matrix-free path gives the dense path's multipliers, the automatic step count meets its target
// against an independent reference, and the estimated errors are honest.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include "TestSupport.hpp"
#include "analyses/Accuracy.hpp"
#include "analyses/Integrate.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/Stability.hpp"
#include "analyses/SteadyRun.hpp"
#include "analyses/SteadyState.hpp"
#include "integrators/IntegratorRegistry.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kRod = FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml";
const std::string kRodFe = FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek_fe.yaml";
const std::string kSeedFe = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar_fe.yaml";

Propagator floquet(const Scene& scene, const Model& model) {
  return {[&scene] { return make_floquet_integrator(scene); },
          [&scene, &model] { return make_linear_solver(scene.solver, model.system->symmetric()); },
          floquet_scheme(scene).consistent};
}

SteadyState shoot_at(const Scene& scene, long steps, int dense_limit = 300) {
  Model model = build_model(scene);
  ShootingOptions o;
  o.period = 2 * kPi / constant_speed(scene);
  o.steps = steps;
  o.dense_state_limit = dense_limit;
  return shoot(*model.system, floquet(scene, model), o);
}

Scene rod(int points, double mass_damping, double stiffness_damping = 0, double omega = 150) {
  return load_scene(kRod, {fmt::format("mechanism.links.rod.mass_points={}", points),
                           fmt::format("damping.rayleigh_mass={}", mass_damping),
                           fmt::format("damping.rayleigh_stiffness={}", stiffness_damping),
                           fmt::format("mechanism.drive.omega={}", omega)});
}

// The lumped rod's mass is constant and C = a M: u = exp(-a t / 2) w turns the system into an
// undamped periodic one for w, whose multipliers lie on the unit circle outside its unstable zones,
// so every multiplier of u has modulus exp(-a T / 2) (0.6578 at 150 rad/s, a = 20 1/s).
TEST(AnalysesAccuracy, MassDampedRodMultipliersConvergeToExpMinusAT2) {
  const Scene scene = rod(21, 20.0);
  const double T = 2 * kPi / 150, exact = std::exp(-20.0 * T / 2);
  std::vector<double> err;
  for (long n : {200L, 400L, 800L, 1600L, 3200L, 6400L, 12800L}) {
    const SteadyState st = shoot_at(scene, n);
    ASSERT_EQ(st.verdict, Verdict::stable) << n;
    err.push_back(std::abs(st.rho - exact) / exact);
    RecordProperty(fmt::format("rho_{}", n), fmt::format("{:.10g}", st.rho));
  }
  // Every mode has the same physical modulus, so rho is the largest numerical modulus over the
  // whole spectrum, set by the modes the step barely resolves (omega dt ~ 1: 21 points reach
  // omega_max = 1.5e5 rad/s): the error halves with the step (first order) until the step resolves
  // them all (here by 1.67..2.2 per halving). It reaches 3.1e-4 at 12 800 steps.
  for (std::size_t i = 0; i + 1 < err.size(); ++i) EXPECT_GT(err[i] / err[i + 1], 1.5) << i;
  EXPECT_GT(err.front() / err.back(), 40.0);  // 64 for first order over six halvings
  EXPECT_LT(err.back(), 4e-4);
  // The trapezoidal rule maps the rod's unresolved modes near 1 instead (the defect corrected here).
  Model model = build_model(scene);
  ShootingOptions o;
  o.period = T;
  o.steps = 200;
  const Propagator newmark{[] { return integrators().make(NewmarkParams{}); },
                           [&] { return make_linear_solver(scene.solver, model.system->symmetric()); }, true};
  const SteadyState trapezoid = shoot(*model.system, newmark, o);
  EXPECT_GT(trapezoid.rho, exact + 0.1);
}

// The same block through the dense monodromy and through the matrix-free Arnoldi iteration, on both
// sides of the default dense limit (a state of 300): the lumped rod at 99 and 121 points, the
// finite-element rod at 32 and 34 elements, mass and stiffness damping.
TEST(AnalysesAccuracy, MatrixFreeMultipliersEqualTheDenseOnes) {
  std::vector<Scene> scenes{rod(99, 20.0), rod(121, 20.0)};
  for (int elements : {32, 34})
    scenes.push_back(load_scene(kRodFe, {fmt::format("mechanism.links.rod.elements={}", elements),
                                         "damping.rayleigh_mass=20", "damping.rayleigh_stiffness=1e-6"}));
  for (const Scene& scene : scenes) {
    const SteadyState dense = shoot_at(scene, 200, 1 << 20);
    const SteadyState krylov = shoot_at(scene, 200, 0);
    ASSERT_EQ(dense.blocks.size(), 1u);
    EXPECT_FALSE(dense.blocks[0].krylov);
    EXPECT_TRUE(krylov.blocks[0].krylov);
    EXPECT_EQ(dense.verdict, Verdict::stable);
    ASSERT_EQ(krylov.verdict, dense.verdict) << scene.file << " rho " << krylov.rho << " dense " << dense.rho;
    EXPECT_NEAR(krylov.rho, dense.rho, 1e-6) << dense.blocks[0].block.size << " DOFs";
    EXPECT_LT((krylov.start.u - dense.start.u).norm(), 1e-7 * dense.start.u.norm());
    // The default limit takes whichever path the block's size calls for, with the same answer.
    const SteadyState by_default = shoot_at(scene, 200);
    EXPECT_NEAR(by_default.rho, dense.rho, 1e-6);
  }
  // The lumped rod's rho is exp(-a T / 2) on the matrix-free side of the limit too, to the first-order
  // convergence of MassDampedRodMultipliersConvergeToExpMinusAT2 (6.2e-4 at 6400 steps there).
  const double exact = std::exp(-20.0 * (2 * kPi / 150) / 2);
  EXPECT_NEAR(shoot_at(scenes[1], 6400).rho, exact, 1e-3 * exact);
}

// No damping in the scene: the verdict is undamped-neutral whatever the scene's transient scheme
// (a dissipative one would report "stable" from its numerical damping alone).
TEST(AnalysesAccuracy, AnUndampedSceneStaysNeutral) {
  for (const char* integrator : {"{type: newmark}", "{type: generalized_alpha, rho_inf: 0.5}"}) {
    const Scene scene = load_scene(kRod, {std::string("integrator=") + integrator});
    CycleOptions o;
    o.steps_per_revolution = 200;
    o.angles = 4;
    const CycleSummary s = cycle_at_speed(scene, o);
    EXPECT_EQ(s.verdict, "undamped-neutral") << integrator << " rho " << s.rho;
    EXPECT_NEAR(s.rho, 1.0, 1e-8);
  }
}

// The seed four-bar at a constant 10 rad/s, damped, with no step count: rho and the peaks against
// references computed another way. Peaks: a transient from rest with the scene's own scheme
// (Newmark's average acceleration) at 20 000 steps per revolution until it has settled (change per
// revolution below 1e-11), its largest values over the next revolution taken at the steps. rho: the
// dense monodromy of that fine Newmark map (at 20 000 steps per revolution every mode with a
// multiplier near the largest is resolved, and the trapezoidal rule is accurate for it).
const char* kSeed10 = R"(schema: 1
mechanism:
  type: four_bar
  ground_length: 0.7
  branch: open
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, fibre_distance: 0.004}
  links:
    crank:   {length: 0.3, mass: 0.118, mass_points: 5}
    coupler: {length: 0.8, mass: 0.314, mass_points: 13}
    rocker:  {length: 0.6, mass: 0.235, mass_points: 10}
  drive: {law: constant_speed, theta0_deg: 30, omega: 10}
model: {form: load, coriolis: false, initial_acceleration: consistent}
damping: {rayleigh_mass: 5.0, rayleigh_stiffness: 2.0e-5}
time: {end: 3.0, steps: 30}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
)";

TEST(AnalysesAccuracy, SeedAtTenRadPerSecondMeetsItsTargetAgainstAFineTransient) {
  const Scene scene = load_scene(test::write_scene(kSeed10));
  CycleOptions o;
  o.angles = 4;
  const CycleSummary s = cycle_at_speed(scene, o);
  ASSERT_TRUE(s.steps_automatic);
  EXPECT_EQ(s.verdict, "stable");
  EXPECT_LE(s.rho_estimated_error * s.rho, 1e-3);  // rho's target is relative to 1 (docs/yaml.md)
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();

  Model model = build_model(scene);
  const double T = 2 * kPi / 10;
  const long fine = 20000;
  // rho: the fine Newmark map's monodromy.
  ShootingOptions so;
  so.period = T;
  so.steps = fine;
  Propagator newmark{[&] { return integrators().make(integrators().parse(*scene.integrator)); },
                     [&] { return make_linear_solver(scene.solver, model.system->symmetric()); }};
  const SteadyState ref = shoot(*model.system, newmark, so);
  EXPECT_NEAR(s.rho, ref.rho, 1e-3) << "reference " << ref.rho;
  // Peaks: a settled transient, its steps' largest |deflection| and |stress| per link.
  State x;
  x.u = Vector::Zero(model.system->size());
  x.v = x.u;
  model.integrator->start(*model.system, *model.solver, x, true);
  double change = 1;
  int revolutions = 0;
  while (change > 1e-11 && revolutions < 60) {
    const Vector before = x.u;
    integrate(*model.system, *model.integrator, *model.solver, x, revolutions * T, (revolutions + 1) * T, fine);
    change = (x.u - before).norm() / x.u.norm();
    ++revolutions;
  }
  ASSERT_LE(change, 1e-11);
  const ElasticModel& m = *model.system;
  std::vector<double> deflection(m.element_count(), 0.0), stress(m.element_count(), 0.0);
  Eigen::VectorXd local;
  StationOutput out;
  integrate(*model.system, *model.integrator, *model.solver, x, revolutions * T, (revolutions + 1) * T, fine,
            [&](long, const State& st) {
              for (int k = 0; k < m.element_count(); ++k) {
                if (m.element(k).dofs() == 0) continue;
                m.local_values(k, st.u, local);
                m.element(k).output(local, kDeflection | kStress, out);
                deflection[k] = std::max(deflection[k], out.deflection.cwiseAbs().maxCoeff());
                stress[k] = std::max(stress[k], out.stress.cwiseAbs().maxCoeff());
              }
            });
  for (int k = 0; k < m.element_count(); ++k) {
    if (m.element(k).dofs() == 0) continue;
    EXPECT_NEAR(s.links[k].peak_deflection, deflection[k], 1e-3 * deflection[k]) << s.links[k].name;
    EXPECT_NEAR(s.links[k].peak_stress, stress[k], 1e-3 * stress[k]) << s.links[k].name;
    RecordProperty(s.links[k].name + "_deflection", fmt::format("{:.8g} ref {:.8g}", s.links[k].peak_deflection, deflection[k]));
  }
  RecordProperty("steps", std::to_string(s.steps));
  RecordProperty("rho", fmt::format("{:.8g} ref {:.8g}", s.rho, ref.rho));
}

// The estimates are honest: at a given step count the estimated relative error of rho and of every
// peak is within a factor 3 of its true error against a run at 16 times the steps, on three scenes.
TEST(AnalysesAccuracy, EstimatedErrorsAreWithinAFactorThreeOfTheTrueOnes) {
  struct Case {
    Scene scene;
    long steps;
  };
  std::vector<Case> cases;
  cases.push_back({load_scene(test::write_scene(kSeed10)), 400});
  cases.push_back({load_scene(kSeedFe, {"mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 20}",
                                        "damping.rayleigh_mass=5", "damping.rayleigh_stiffness=2e-5"}),
                   320});
  cases.push_back({rod(21, 20.0, 1e-6), 160});
  int checked = 0;
  for (const Case& c : cases) {
    CycleOptions o;
    o.angles = 2;
    o.steps_per_revolution = c.steps;
    const CycleSummary s = cycle_at_speed(c.scene, o);
    o.steps_per_revolution = 16 * c.steps;
    const CycleSummary ref = cycle_at_speed(c.scene, o);
    auto check = [&](double value, double truth, double estimate, const std::string& what) {
      const double true_error = std::abs(value - truth) / std::abs(truth);
      RecordProperty(what, fmt::format("true {:.3g} estimated {:.3g}", true_error, estimate));
      if (true_error < 1e-9) return;  // below what a comparison can resolve
      ASSERT_TRUE(std::isfinite(estimate)) << what;
      EXPECT_LE(estimate, 3 * true_error) << what;
      EXPECT_GE(estimate, true_error / 3) << what;
      ++checked;
    };
    check(s.rho, ref.rho, s.rho_estimated_error, c.scene.file + " rho");
    for (std::size_t k = 0; k < s.links.size(); ++k) {
      if (s.links[k].rigid) continue;
      check(s.links[k].peak_deflection, ref.links[k].peak_deflection, s.links[k].peak_deflection_estimated_error,
            c.scene.file + " " + s.links[k].name + " deflection");
      if (s.links[k].has_stress)
        check(s.links[k].peak_stress, ref.links[k].peak_stress, s.links[k].peak_stress_estimated_error,
              c.scene.file + " " + s.links[k].name + " stress");
    }
  }
  EXPECT_GE(checked, 12);
}

// A scene without an integrator gets a safe one for its model; info's stability note for K(t).
TEST(AnalysesAccuracy, DefaultIntegratorAndTheStabilityNote) {
  std::ifstream in(kSeedFe);
  std::stringstream text;
  text << in.rdbuf();
  const std::string without = std::regex_replace(text.str(), std::regex("integrator:[^\n]*\n"), "");
  const Scene fe = load_scene(test::write_scene(without, "_fe"));
  EXPECT_FALSE(fe.integrator.has_value());
  EXPECT_NE(build_model(fe).integrator->name().find("generalized_alpha"), std::string::npos);
  const Scene seed = load_scene(test::seed_scene_path());
  const StabilityReport r = stability_report(seed);
  EXPECT_TRUE(r.time_varying);
  EXPECT_NE(r.unconditional_note.find("K(t)"), std::string::npos);
}

}  // namespace
}  // namespace flexlink
