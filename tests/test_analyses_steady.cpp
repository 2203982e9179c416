// The steady cycle of the seed four-bar at constant speed, damped, against the state a long damped
// transient settles to, and the shooting residual.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "TestSupport.hpp"
#include "analyses/Integrate.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/SteadyState.hpp"
#include "integrators/IntegratorRegistry.hpp"
#include "integrators/Newmark.hpp"

namespace flexlink {
namespace {

// The seed four-bar at a constant 20 rad/s with mass-proportional damping a = 30 1/s (every mode
// decays at a/2 = 15 1/s: a factor e^-4.7 per revolution).
const char* kSteadySeed = R"(schema: 1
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
  drive: {law: constant_speed, theta0_deg: 30, omega: 20}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 30.0, rayleigh_stiffness: 1.0e-5}
time: {end: 0.3141592653589793, steps: 200}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
)";

TEST(AnalysesSteady, SeedFourBarCycleEqualsTheSettledTransient) {
  const Scene scene = load_scene(test::write_scene(kSteadySeed));
  Model model = build_model(scene);
  const double T = 2 * std::numbers::pi / 20.0;
  const long steps = 200;
  Propagator p{[&] { return integrators().make(integrators().parse(*scene.integrator)); },
               [&] { return make_linear_solver(scene.solver, model.system->symmetric()); }};
  ShootingOptions o;
  o.period = T;
  o.steps = steps;
  const SteadyState st = shoot(*model.system, p, o);
  ASSERT_EQ(st.verdict, Verdict::stable);
  EXPECT_LT(st.rho, 1.0);
  EXPECT_LT(st.residual, 1e-10);
  EXPECT_GT(st.start.u.norm(), 0.0);

  // The damped transient from rest, revolution by revolution, until the change per revolution is
  // below 1e-12 relative.
  State s;
  s.u = Vector::Zero(model.system->size());
  s.v = Vector::Zero(model.system->size());
  model.integrator->start(*model.system, *model.solver, s, true);
  double change = 1;
  int revolutions = 0;
  while (change > 1e-12 && revolutions < 200) {
    const Vector before = s.u;
    integrate(*model.system, *model.integrator, *model.solver, s, revolutions * T, (revolutions + 1) * T, steps);
    change = (s.u - before).norm() / s.u.norm();
    ++revolutions;
  }
  ASSERT_LE(change, 1e-12) << revolutions;
  EXPECT_LT((s.u - st.start.u).norm(), 1e-8 * s.u.norm());
  EXPECT_LT((s.v - st.start.v).norm(), 1e-8 * s.v.norm());
  // One block per elastic link, all damped.
  EXPECT_EQ(st.blocks.size(), 3u);
  for (const BlockFloquet& b : st.blocks) EXPECT_EQ(b.verdict, Verdict::stable);
}

TEST(AnalysesSteady, MatrixFreeShootingEqualsTheDenseOne) {
  const Scene scene = load_scene(test::write_scene(kSteadySeed));
  Model model = build_model(scene);
  Propagator p{[&] { return integrators().make(integrators().parse(*scene.integrator)); },
               [&] { return make_linear_solver(scene.solver, model.system->symmetric()); }};
  ShootingOptions o;
  o.period = 2 * std::numbers::pi / 20.0;
  o.steps = 200;
  const SteadyState dense = shoot(*model.system, p, o);
  o.dense_state_limit = 0;  // every block through GMRES
  const SteadyState krylov = shoot(*model.system, p, o);
  EXPECT_GT(krylov.krylov_iterations, 0);
  EXPECT_EQ(krylov.copies, 1);
  EXPECT_LT(krylov.residual, 1e-10);
  EXPECT_LT((krylov.start.u - dense.start.u).norm(), 1e-9 * dense.start.u.norm());
  EXPECT_EQ(krylov.verdict, Verdict::stable);
  // The least damped multiplier here is not a physical mode's e^(-a T / 2) = 0.009: the
  // trapezoidal rule damps modes with omega dt >> 1 hardly at all (|lambda| -> 1 as omega dt -> oo),
  // so the crank's under-resolved high modes set rho, and the transient decays at that rate.
  EXPECT_GT(dense.rho, std::exp(-15.0 * o.period));
}

}  // namespace
}  // namespace flexlink
