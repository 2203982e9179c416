// The seed scene end to end: the two forms agree, Newmark converges at second order, a slowly
// driven crank reaches Euler-Bernoulli's static deflection, and the seed's figure statements.
#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/SparseLU>

#include "TestSupport.hpp"
#include "mechanisms/FourBar.hpp"

namespace flexlink {
namespace {

using test::relative_difference;
using test::run_in_memory;

TEST(SeedScene, LoadFormAndMomentFormGiveTheSameTrajectory) {
  for (const char* damping : {"0", "2e-4"}) {
    const std::string b = std::string("damping.rayleigh_stiffness=") + damping;
    const auto load = run_in_memory({"time.steps=300", b, "model.form=load"});
    const auto moment = run_in_memory({"time.steps=300", b, "model.form=moment"});
    EXPECT_LE(relative_difference(load, moment), 1e-10) << "damping b = " << damping;
  }
}

// The fast path (load form, banded solver, in-place assembly, factorization reuse) equals the
// reference path (the seed's dense moment form, dense LU) with every option on.
TEST(SeedScene, FastPathEqualsReferencePathWithEveryOptionOn) {
  const std::vector<std::string> options{"time.steps=400", "damping.rayleigh_mass=3", "damping.rayleigh_stiffness=2e-5",
                                         "integrator.gamma=0.6", "integrator.beta=0.3025",
                                         "model.initial_acceleration=zero", "mechanism.branch=crossed"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), options.begin(), options.end());
    return run_in_memory(extra);
  };
  const auto fast = with({"model.form=load", "solver.type=auto"});
  const auto reference = with({"model.form=moment", "solver.type=dense"});
  EXPECT_LE(relative_difference(fast, reference), 1e-10);
  for (const char* scene : {"/input/quick_return_shaper.yaml", "/input/slider_crank_ellenbroek.yaml"}) {
    const std::string file = std::string(FLEXLINK_SOURCE_DIR) + scene;
    const auto a = run_in_memory(load_scene(file, {"time.steps=300", "model.form=load", "solver.type=auto"}));
    const auto b = run_in_memory(load_scene(file, {"time.steps=300", "model.form=moment", "solver.type=dense"}));
    EXPECT_LE(relative_difference(a, b), 1e-10) << scene;
  }
}

// Newmark (average acceleration) converges at second order on a damped variant: halving dt
// divides the difference between successive solutions by 4. The comparison starts at t = 0.5 s:
// the load switched on at t = 0 excites the stiff, overdamped high modes in a layer a few ms thick,
// which the trapezoidal rule (not L-stable) resolves only when dt is below the layer's time scale;
// over that layer the measured rate is 1.3-1.9 at these steps (order reduction), after it 2.00.
TEST(SeedScene, NewmarkConvergesAtSecondOrderOnADampedVariant) {
  std::vector<test::Trajectory> runs;
  for (int steps : {3000, 6000, 12000, 24000})
    runs.push_back(run_in_memory({"time.steps=" + std::to_string(steps), "damping.rayleigh_mass=5",
                                  "damping.rayleigh_stiffness=1e-4"}));
  // Compare on the coarse grid.
  auto difference = [&](const test::Trajectory& coarse, const test::Trajectory& fine) {
    const std::size_t ratio = (fine.u.size() - 1) / (coarse.u.size() - 1);
    double diff = 0, scale = 0;
    for (std::size_t n = 0; n < coarse.u.size(); ++n) {
      if (coarse.t[n] < 0.5) continue;
      diff = std::max(diff, (coarse.u[n] - fine.u[n * ratio]).cwiseAbs().maxCoeff());
      scale = std::max(scale, fine.u[n * ratio].cwiseAbs().maxCoeff());
    }
    return diff / scale;
  };
  const double e0 = difference(runs[0], runs[1]), e1 = difference(runs[1], runs[2]),
               e2 = difference(runs[2], runs[3]);
  EXPECT_NEAR(std::log2(e0 / e1), 2.0, 0.05) << e0 << " " << e1;
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.02) << e1 << " " << e2;
}

// A slowly, uniformly accelerated crank (omega grows to 1e-3 rad/s: omega^2 loads are 0.1 % of the
// alpha loads, the P-delta and centrifugal terms below 1e-6 of the elastic stiffness), with the
// start-up vibration damped out, bends as Euler-Bernoulli's pinned beam under the same inertia
// load q(x) = -rho A alpha x and end moment M(0) = -T:
//   EI v'' = M(x),  M(x) = -rho A alpha (x^3 - L^2 x) / 6 - T (1 - x/L),  v(0) = v(L) = 0.
// Two parts are checked: the dynamic deflection equals the model's quasi-static one K^-1 F (the
// damping's lag a v' is ~6e-6 of it), and that converges to the beam at second order in N.
TEST(SeedScene, SlowlyAcceleratedCrankReachesTheStaticPinnedBeam) {
  double previous = 0, rate = 0;
  for (int n : {5, 10, 20, 40}) {
    const Scene scene = load_scene(test::seed_scene_path(),
                                   {"mechanism.drive.omega0=0", "mechanism.drive.alpha=0.001", "time.end=1",
                                    "time.steps=1000", "damping.rayleigh_mass=2000",
                                    "damping.rayleigh_stiffness=1e-5",
                                    // gamma > 1/2 dissipates the unresolved high modes the
                                    // step load excites at t = 0 (omega_max dt ~ 1e3 at N = 40)
                                    "integrator.gamma=0.6", "integrator.beta=0.3025",
                                    "mechanism.links.crank.mass_points=" + std::to_string(n)});
    Model model = build_model(scene);
    Vector u;
    RigidState last;
    simulate(scene, model, [&](const State& s, const RigidState& r) { u = s.u, last = r; });
    // The model's quasi-static deflection at the last instant.
    SparseMatrix K = model.system->pattern();
    model.system->assemble(0, 0, 1, K);
    Vector F;
    model.system->load(F);
    const Vector quasi_static = Eigen::SparseLU<SparseMatrix>(K).solve(F);

    const LinkElement& crank = model.system->element(0);
    const double L = 0.3, EI = 200e9 * 2e-10, rhoA = 0.118 / L, alpha = 0.001, T = last.drive_torque;
    const double k = -rhoA * alpha / (6 * EI);
    double lag = 0, error = 0, scale = 0;
    for (int j = 0; j < n; ++j) {
      const double x = crank.stations()[j];
      const double v_load = k * (std::pow(x, 5) / 20 - L * L * std::pow(x, 3) / 6 + 7 * std::pow(L, 4) * x / 60);
      const double v_torque = -T / EI * (x * x / 2 - x * x * x / (6 * L) - L * x / 3);
      lag = std::max(lag, std::abs(u[j] - quasi_static[j]));
      error = std::max(error, std::abs(quasi_static[j] - v_load - v_torque));
      scale = std::max(scale, std::abs(v_load + v_torque));
    }
    EXPECT_LT(lag / scale, 1e-5) << "N = " << n;
    error /= scale;
    if (previous > 0) {
      EXPECT_LT(error, previous) << "N = " << n;
      rate = std::log2(previous / error);
    }
    previous = error;
  }
  EXPECT_NEAR(rate, 2.0, 0.05);  // N = 20 -> 40
  EXPECT_LT(previous, 2e-4);     // N = 40: within 0.02 % of Euler-Bernoulli
}

}  // namespace
}  // namespace flexlink
