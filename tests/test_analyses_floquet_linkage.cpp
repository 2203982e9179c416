// Floquet rates on a whole linkage: the Ellenbroek slider-crank (geometric stiffness on, so the rod's
// stiffness follows its axial force over the cycle) in a parametrically unstable zone and in a stable
// damped one. A transient from rest approaches (or leaves) the periodic cycle x0 like rho^k after k
// revolutions, so ln |x(kT) - x0| against t = kT is a line of slope ln rho / T once the transient's
// other multipliers have died out; the slope is fitted by least squares over later revolutions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <numbers>

#include "analyses/Integrate.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/SteadyState.hpp"
#include "integrators/IntegratorRegistry.hpp"

namespace flexlink {
namespace {

const std::string kScene = FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml";

struct Rates {
  double floquet = 0;    // ln rho / T (1/s)
  double transient = 0;  // fitted slope of the envelope's logarithm (1/s)
  double rho = 0;
  Verdict verdict = Verdict::stable;
};

// The transient from rest against the periodic cycle u_p(t) of the shooting: per revolution k the
// envelope e_k = max over its steps of |u(t) - u_p(t)| (the deviation oscillates at the rod's own
// frequency, several periods per revolution, so the maximum over a revolution is its envelope,
// free of the phase that a complex multiplier turns per revolution); ln e_k against t = kT is
// fitted by least squares over revolutions skip+1..revolutions. Generalized-alpha (rho_inf 0.6)
// damps the rod's unresolved high modes out of the map, and stiffness-proportional damping makes
// the first mode the least damped by far, so one multiplier pair dominates after a few revolutions.
Rates rates(double omega, double rayleigh_mass, double rayleigh_stiffness, long steps, int skip, int revolutions) {
  const Scene scene = load_scene(kScene, {fmt::format("mechanism.drive.omega={}", omega),
                                          fmt::format("damping.rayleigh_mass={}", rayleigh_mass),
                                          fmt::format("damping.rayleigh_stiffness={}", rayleigh_stiffness),
                                          "model.geometric_stiffness=true",
                                          "integrator={type: generalized_alpha, rho_inf: 0.6}"});
  Model model = build_model(scene);
  Propagator p{[&] { return integrators().make(integrators().parse(*scene.integrator)); },
               [&] { return make_linear_solver(scene.solver, model.system->symmetric()); }};
  ShootingOptions o;
  o.period = 2 * std::numbers::pi / omega;
  o.steps = steps;
  std::vector<Vector> cycle(steps + 1);
  const SteadyState st = shoot(*model.system, p, o, [&](long k, const State& x) { cycle[k] = x.u; });
  Rates r;
  r.rho = st.rho;
  r.verdict = st.verdict;
  r.floquet = std::log(st.rho) / o.period;
  auto integrator = integrators().make(integrators().parse(*scene.integrator));
  auto solver = make_linear_solver(scene.solver, model.system->symmetric());
  State s;
  s.u = Vector::Zero(model.system->size());
  s.v = s.u;
  integrator->start(*model.system, *solver, s, true);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (int k = 1; k <= revolutions; ++k) {
    double envelope = 0;
    integrate(*model.system, *integrator, *solver, s, (k - 1) * o.period, k * o.period, steps,
              [&](long j, const State& x) { envelope = std::max(envelope, (x.u - cycle[j]).norm()); });
    if (k <= skip) continue;
    const double t = k * o.period, y = std::log(envelope);
    sx += t, sy += y, sxx += t * t, sxy += t * y, ++n;
  }
  r.transient = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  // Both rates in the test's XML record (--gtest_output=xml), for docs/analyses.md.
  ::testing::Test::RecordProperty("rho", fmt::format("{:.10g}", r.rho));
  ::testing::Test::RecordProperty("floquet_rate", fmt::format("{:.8g}", r.floquet));
  ::testing::Test::RecordProperty("transient_rate", fmt::format("{:.8g}", r.transient));
  return r;
}

TEST(AnalysesFloquetLinkage, UnstableZoneGrowsAtLnRhoOverT) {
  // rho(Phi) > 1 between about 355 and 375 rad/s (flexlink sweep, docs/analyses.md).
  const Rates r = rates(365, 1.0, 2e-6, 400, 6, 20);
  ASSERT_EQ(r.verdict, Verdict::unstable) << r.rho;
  EXPECT_GT(r.floquet, 0.0);
  EXPECT_NEAR(r.transient, r.floquet, 0.01 * r.floquet) << "rho = " << r.rho;
}

TEST(AnalysesFloquetLinkage, StableDampedZoneDecaysAtLnRhoOverT) {
  const Rates r = rates(150, 10.0, 2e-6, 400, 6, 20);
  ASSERT_EQ(r.verdict, Verdict::stable) << r.rho;
  EXPECT_LT(r.floquet, 0.0);
  EXPECT_NEAR(r.transient, r.floquet, 0.01 * std::abs(r.floquet)) << "rho = " << r.rho;
}

}  // namespace
}  // namespace flexlink
