// Every registered integrator on the seed scene: built from a minimal YAML, run, compared; the
// stability bound from omega_max; refusal of an unstable explicit step; a run that explodes stops
// with a clear error and leaves no output that looks complete.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/Stability.hpp"
#include "integrators/IntegratorRegistry.hpp"

namespace flexlink {
namespace {

const std::string seed = FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml";

// All deflections at the end of the scene.
Vector final_deflection(const std::vector<std::string>& overrides) {
  const Scene scene = load_scene(seed, overrides);
  Model model = build_model(scene);
  Vector last;
  simulate(scene, model, [&](const State& s, const RigidState&) { last = s.u; });
  return last;
}

TEST(IntegratorRegistry, BuildsAndRunsEveryIntegratorFromAMinimalYaml) {
  // 0.05 s with dt = 1e-4 s (inside the explicit schemes' bounds) and dt = 2.5e-5 s, against a
  // fine exponential-midpoint reference: every scheme runs, stays finite, and converges. (At
  // omega_max dt = 1.2 the second-order schemes' phase error on the ringing top modes is several
  // per cent; docs/benchmarks.md has the full picture.)
  auto with = [&](const std::string& type, const std::string& steps) {
    std::vector<std::string> o = {"time.end=0.05", "time.steps=" + steps, "integrator={type: " + type + "}"};
    return o;
  };
  const Vector ref = final_deflection(with("exponential_midpoint", "5000"));
  ASSERT_GT(ref.cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_GE(integrators().keys().size(), 8u);
  for (const std::string& key : integrators().keys()) {
    const Vector coarse = final_deflection(with(key, "500"));
    const Vector fine = final_deflection(with(key, "2000"));
    ASSERT_TRUE(coarse.allFinite() && fine.allFinite()) << key;
    const double e1 = (coarse - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
    const double e2 = (fine - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
    std::printf("  %-22s relative error at t = 0.05 s: %.3e (dt 1e-4), %.3e (dt 2.5e-5)\n", key.c_str(), e1, e2);
    EXPECT_LT(e1, 0.1) << key;
    EXPECT_LT(e2, 0.1) << key;
  }
  // The higher-order and exact-step schemes are in their asymptotic range already.
  for (const char* key : {"rk4", "dopri5", "exponential_midpoint"}) {
    const double e1 = (final_deflection(with(key, "500")) - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
    const double e2 = (final_deflection(with(key, "2000")) - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
    EXPECT_LT(e2, e1 / 10) << key << ": a 4x smaller step must pay";
  }
}

TEST(IntegratorRegistry, EveryIntegratorGivesTheSameTrajectoryOnBothModelForms) {
  // The moment form (dense mass: explicit schemes factor M, exponential_midpoint takes its matrix-
  // exponential path) and the load form (diagonal mass, modal path) are algebraically identical.
  for (const std::string& key : integrators().keys()) {
    const std::vector<std::string> o = {"time.end=0.02", "time.steps=200", "integrator={type: " + key + "}"};
    std::vector<std::string> m = o;
    m.push_back("model.form=moment");
    const Vector a = final_deflection(o), b = final_deflection(m);
    const double diff = (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff();
    std::printf("  %-22s load vs moment form: %.2e\n", key.c_str(), diff);
    EXPECT_LT(diff, 1e-12) << key;
  }
}

TEST(IntegratorRegistry, UnknownTypeListsTheValidOnes) {
  try {
    const Scene scene = load_scene(seed, {"integrator={type: rk5}"});
    build_model(scene);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown type 'rk5'"), std::string::npos) << what;
    EXPECT_NE(what.find("rk4"), std::string::npos) << what;
    EXPECT_NE(what.find("exponential_midpoint"), std::string::npos) << what;
  }
}

TEST(Stability, OmegaMaxIsTheSameForBothModelForms) {
  // The load form is the moment form left-multiplied by an invertible matrix: same eigenvalues.
  const StabilityReport load = stability_report(load_scene(seed));
  const StabilityReport moment = stability_report(load_scene(seed, {"model.form=moment"}));
  EXPECT_NEAR(load.omega_max_start, moment.omega_max_start, 1e-9 * load.omega_max_start);
  EXPECT_NEAR(load.omega_max, moment.omega_max, 1e-9 * load.omega_max);
  EXPECT_GT(load.omega_max_start, 1e4);
  EXPECT_GE(load.omega_max, load.omega_max_start);
  // central_difference, rk4, and Newmark's presets with beta < 1/4 (omega dt <= 1/sqrt(gamma/2 - beta)):
  // linear acceleration sqrt(12), Fox-Goodwin sqrt(6).
  ASSERT_EQ(load.explicit_bounds.size(), 4u);
  for (const ExplicitBound& b : load.explicit_bounds)
    EXPECT_NEAR(b.stable_dt * load.omega_max, b.omega_dt, 1e-12 * b.omega_dt);
  EXPECT_EQ(load.explicit_bounds[2].integrator, "newmark preset=linear_acceleration");
  EXPECT_NEAR(load.explicit_bounds[2].omega_dt, std::sqrt(12.0), 1e-12);
  EXPECT_EQ(load.explicit_bounds[3].integrator, "newmark preset=fox_goodwin");
  EXPECT_NEAR(load.explicit_bounds[3].omega_dt, std::sqrt(6.0), 1e-12);
  // The scene's own scheme is listed when its parameters make it conditionally stable.
  const StabilityReport own = stability_report(load_scene(seed, {"integrator.beta=0.2"}));
  ASSERT_EQ(own.explicit_bounds.size(), 5u);
  EXPECT_EQ(own.explicit_bounds[4].integrator, "newmark(beta=0.2, gamma=0.5) (this scene)");
  EXPECT_NEAR(own.explicit_bounds[4].omega_dt, 1 / std::sqrt(0.05), 1e-12);
}

TEST(Stability, RunRefusesAnExplicitStepBeyondTheBoundAndAcceptsOneInside) {
  const StabilityReport r = stability_report(load_scene(seed, {"integrator={type: rk4}"}));
  const double stable_dt = r.integrator_omega_dt / r.omega_max;
  const long inside = static_cast<long>(std::ceil(3.0 / stable_dt)) + 1;
  try {
    require_stable_step(load_scene(seed, {"integrator={type: rk4}"}));
    FAIL() << "no refusal";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dt = 0.1 s exceeds its stable step"), std::string::npos) << what;
    EXPECT_NE(what.find("--force"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(require_stable_step(load_scene(seed, {"integrator={type: rk4}", "time.steps=" + std::to_string(inside)})));
  EXPECT_NO_THROW(require_stable_step(load_scene(seed)));  // Newmark: unconditionally stable
}

TEST(Stability, ExplodingRunStopsNamingTheStepAndWritesNoCompleteOutput) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flexlink_test_explode";
  std::filesystem::remove_all(dir);
  const Scene scene = load_scene(seed, {"integrator={type: central_difference}", "time.steps=3000"});
  try {
    run_scene(scene, dir);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("step "), std::string::npos) << what;
    EXPECT_NE(what.find("t = "), std::string::npos) << what;
  }
  for (const char* f : {"deflection.csv", "moment.csv", "stress.csv", "reactions.csv", "summary.json"})
    EXPECT_FALSE(std::filesystem::exists(dir / f)) << f;
  std::filesystem::remove_all(dir);
}

TEST(StressTest, UnconditionallyStableSchemesSurviveHalfSecondSteps) {
  for (const char* type : {"newmark", "hht", "generalized_alpha", "exponential_midpoint"}) {
    const Vector u = final_deflection({"time.steps=6", std::string("integrator={type: ") + type + "}"});
    EXPECT_TRUE(u.allFinite()) << type;
    EXPECT_LT(u.cwiseAbs().maxCoeff(), 1e-4) << type;  // seed deflections are ~1e-5 m
  }
}

TEST(StressTest, WilsonThetaOvershootsInTheFirstStepAsDtSquared) {
  // Wilson-theta is unconditionally stable but its first step overshoots a stiff mode's
  // displacement by O((omega dt)^2) (Hilber & Hughes, Earthquake Eng. Struct. Dyn. 6, 1978): on the
  // seed, whose consistent initial acceleration is large on the crank's first point (drive torque
  // over l), dt = 0.1 s gives a centimetre-sized, unphysical first step.
  auto first_step = [](const std::string& steps) {
    const Scene scene = load_scene(seed, {"time.steps=" + steps, "integrator={type: wilson_theta}"});
    Model model = build_model(scene);
    double worst = 0;
    long n = 0;
    simulate(scene, model, [&](const State& s, const RigidState&) {
      if (n++ == 1) worst = s.u.cwiseAbs().maxCoeff();
    });
    return worst;
  };
  const double big = first_step("30"), small = first_step("300");
  std::printf("  wilson first-step max |v|: %.3e m (dt 0.1 s), %.3e m (dt 0.01 s)\n", big, small);
  EXPECT_GT(big, 1e-2);
  EXPECT_NEAR(big / small, 100.0, 10.0);
}

TEST(StressTest, StiffAndSoftMaterialAgreeAcrossIntegrators) {
  // E x 1000 (omega_max 3.8e5 rad/s) and E / 100 over 0.3 s: the frozen-midpoint exponential step at
  // dt = 1e-3 s and 1e-4 s agree. For E / 100 RK4 converges onto it. For E x 1000 RK4 inside its
  // bound is still several per cent off (phase error on the top modes, omega_max t = 1e5 rad); a
  // tight dopri5 run (rtol 1e-9, 13 s, docs/benchmarks.md) agrees with the exponential step to 8e-7.
  for (auto [E, rk4_steps] : {std::pair{2.0e14, 45000L}, std::pair{2.0e9, 3000L}}) {
    const std::string e = fmt::format("mechanism.material.E={:g}", E);
    auto run = [&](const char* type, long steps) {
      return final_deflection({e, "time.end=0.3", fmt::format("time.steps={}", steps), fmt::format("integrator={{type: {}}}", type)});
    };
    const Vector a = run("exponential_midpoint", 300), b = run("exponential_midpoint", 3000);
    const Vector r1 = run("rk4", rk4_steps), r2 = run("rk4", 4 * rk4_steps);
    const double scale = b.cwiseAbs().maxCoeff();
    const double self = (a - b).cwiseAbs().maxCoeff() / scale;
    const double e1 = (r1 - b).cwiseAbs().maxCoeff() / scale, e2 = (r2 - b).cwiseAbs().maxCoeff() / scale;
    std::printf("  E = %g: max |v(0.3 s)| = %.3e m; exponential dt 1e-3 vs 1e-4: %.2e; rk4 %ld / %ld steps: %.2e / %.2e\n",
                E, scale, self, rk4_steps, 4 * rk4_steps, e1, e2);
    EXPECT_LT(self, 1e-5);
    if (E < 1e12) {
      EXPECT_LT(e2, e1 / 16);
      EXPECT_LT(e2, 1e-7);
    }
  }
}

}  // namespace
}  // namespace flexlink
