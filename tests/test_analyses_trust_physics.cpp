// Physics traps (issue 14): extremes over every computed step and after the start-up, warnings for
// a step that does not resolve a link, the toggle measure of every mechanism, and gravity checked
// against the static beam and the static moment of the linkage's weight.
#include <gtest/gtest.h>

#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "TestSupport.hpp"
#include "analyses/MotionWatch.hpp"
#include "analyses/Stability.hpp"
#include "analyses/Warnings.hpp"
#include "core/Error.hpp"
#include "mechanisms/SliderCrank.hpp"

namespace fs = std::filesystem;

namespace flexlink {
namespace {

using test::fresh_dir;
using test::read_file;

const std::string kSource = FLEXLINK_SOURCE_DIR;

void expect_same(const ExtremeSet& a, const ExtremeSet& b, const std::string& what) {
  EXPECT_EQ(a.max_deflection, b.max_deflection) << what;
  EXPECT_EQ(a.max_deflection_point, b.max_deflection_point) << what;
  EXPECT_EQ(a.max_deflection_t, b.max_deflection_t) << what;
  EXPECT_EQ(a.max_moment, b.max_moment) << what;
  EXPECT_EQ(a.max_moment_point, b.max_moment_point) << what;
  EXPECT_EQ(a.max_moment_t, b.max_moment_t) << what;
  EXPECT_EQ(a.max_stress, b.max_stress) << what;
  EXPECT_EQ(a.max_stress_point, b.max_stress_point) << what;
  EXPECT_EQ(a.max_stress_t, b.max_stress_t) << what;
}

// max |v| and |stress| per link over the steps with t >= from, straight from the elements' output
// mapping at every step of a simulation; `every` > 1: only the steps a recording of every k-th
// step would keep.
std::vector<ExtremeSet> brute_extremes(const Scene& scene, double from = 0, long every = 1) {
  Model m = build_model(scene);
  std::vector<ExtremeSet> x(m.system->element_count());
  long step = 0;
  Eigen::VectorXd local;
  StationOutput out;
  simulate(scene, m, [&](const State& s, const RigidState& rigid) {
    const bool kept = step % every == 0 || step == scene.steps;
    ++step;
    if (!kept || rigid.t < from) return;
    for (int k = 0; k < m.system->element_count(); ++k) {
      const LinkElement& e = m.system->element(k);
      if (e.dofs() == 0) continue;
      m.system->local_values(k, s.u, local);
      e.output(local, kDeflection | kStress | kMoment, out);
      for (int p = 0; p < e.station_count(); ++p) {
        if (std::abs(out.deflection[p]) > x[k].max_deflection)
          x[k].max_deflection = std::abs(out.deflection[p]), x[k].max_deflection_point = p + 1, x[k].max_deflection_t = rigid.t;
        if (std::abs(out.stress[p]) > x[k].max_stress)
          x[k].max_stress = std::abs(out.stress[p]), x[k].max_stress_point = p + 1, x[k].max_stress_t = rigid.t;
      }
    }
  });
  return x;
}

// The issue: output.every = 100 lowered the rocker's peak stress by 24 %. The summary's extremes
// are now those of every computed step, whatever output.every, output.points or output.links write.
TEST(Extremes, EveryComputedStepWhateverIsWritten) {
  const std::vector<std::string> base{"time.steps=3000"};
  auto run = [&](std::vector<std::string> extra, const std::string& name) {
    std::vector<std::string> o = base;
    o.insert(o.end(), extra.begin(), extra.end());
    return run_scene(load_scene(test::seed_scene_path(), o), fresh_dir(name));
  };
  const RunSummary all = run({"output.every=1"}, "every1");
  const RunSummary sparse = run({"output.every=100"}, "every100");
  const RunSummary point = run({"output.every=100", "output.points=[coupler.7]"}, "point");
  const RunSummary link = run({"output.links=[rocker]"}, "link");
  EXPECT_EQ(sparse.recorded, 31);
  const std::vector<ExtremeSet> brute = brute_extremes(load_scene(test::seed_scene_path(), base));
  const std::vector<ExtremeSet> recorded_only = brute_extremes(load_scene(test::seed_scene_path(), base), 0, 100);
  ASSERT_EQ(all.links.size(), 3u);
  for (std::size_t k = 0; k < all.links.size(); ++k) {
    const std::string name = all.links[k].name;
    EXPECT_TRUE(all.links[k].has_stress && all.links[k].has_moment) << name;
    EXPECT_TRUE(point.links[k].has_stress && link.links[k].has_stress) << name;
    expect_same(sparse.links[k], all.links[k], name + " every=100");
    expect_same(point.links[k], all.links[k], name + " points");
    expect_same(link.links[k], all.links[k], name + " links");
    EXPECT_EQ(all.links[k].max_deflection, brute[k].max_deflection) << name;
    EXPECT_EQ(all.links[k].max_stress, brute[k].max_stress) << name;
    EXPECT_EQ(all.links[k].max_stress_t, brute[k].max_stress_t) << name;
    EXPECT_GT(all.links[k].max_moment, 0) << name;
    // What the recorded steps alone would have said: never more, and here less.
    EXPECT_LE(recorded_only[k].max_stress, all.links[k].max_stress) << name;
  }
  // Measured: the crank's peak stress over every 100th step is 9 % below the one over every step
  // (the coupler's 10 %; the rocker's peak is at the last step, which is always recorded).
  EXPECT_LT(recorded_only[0].max_stress, 0.95 * all.links[0].max_stress) << "crank";
  EXPECT_LT(recorded_only[1].max_stress, 0.95 * all.links[1].max_stress) << "coupler";
}

// output.extremes_after: the settled extremes are those of the steps from then on; the whole-run
// ones do not change; both in summary.json.
TEST(Extremes, SettledAfterAGivenTime) {
  const std::vector<std::string> base{"time.steps=600"};
  std::vector<std::string> with = base;
  with.push_back("output.extremes_after=1.5");
  const fs::path dir = fresh_dir("settled");
  const RunSummary r = run_scene(load_scene(test::seed_scene_path(), with), dir);
  const RunSummary plain = run_scene(load_scene(test::seed_scene_path(), base), fresh_dir("unsettled"));
  const std::vector<ExtremeSet> brute = brute_extremes(load_scene(test::seed_scene_path(), base), 1.5);
  ASSERT_TRUE(r.extremes_after.has_value());
  EXPECT_EQ(*r.extremes_after, 1.5);
  for (std::size_t k = 0; k < r.links.size(); ++k) {
    const LinkExtremes& x = r.links[k];
    ASSERT_TRUE(x.has_settled);
    EXPECT_FALSE(plain.links[k].has_settled);
    expect_same(x, plain.links[k], x.name + " whole run");
    EXPECT_EQ(x.settled.max_deflection, brute[k].max_deflection) << x.name;
    EXPECT_EQ(x.settled.max_deflection_point, brute[k].max_deflection_point) << x.name;
    EXPECT_EQ(x.settled.max_stress, brute[k].max_stress) << x.name;
    EXPECT_EQ(x.settled.max_stress_t, brute[k].max_stress_t) << x.name;
    EXPECT_GE(x.settled.max_stress_t, 1.5) << x.name;
    EXPECT_LE(x.settled.max_stress, x.max_stress) << x.name;
  }
  const std::string json = read_file(dir / "summary.json");
  EXPECT_NE(json.find("\"extremes_after\": 1.5,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"settled\": {\"max_abs_deflection\": "), std::string::npos) << json;
  EXPECT_NE(json.find("\"moment_point\": "), std::string::npos) << json;
}

// {revolutions: r} of a constant-speed drive is r 2 pi / omega seconds.
TEST(Extremes, SettledAfterRevolutions) {
  const std::string file = kSource + "/input/slider_crank_ellenbroek.yaml";
  const Scene revs = load_scene(file, {"output.extremes_after={revolutions: 1.5}"});
  ASSERT_TRUE(revs.output.extremes_after.has_value());
  EXPECT_DOUBLE_EQ(*revs.output.extremes_after, 1.5 * 2 * std::numbers::pi / 150.0);
  auto message = [&](const std::string& file_, const std::vector<std::string>& o) {
    try {
      load_scene(file_, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(file, {"output.extremes_after={revolutions: 4}"}).find("not before the end of the run"),
            std::string::npos);
  EXPECT_NE(message(test::seed_scene_path(), {"output.extremes_after={revolutions: 1}"}).find("constant-speed drive"),
            std::string::npos);
  EXPECT_NE(message(test::seed_scene_path(), {"output.extremes_after=-1"}).find("must not be negative"), std::string::npos);
}

// A step with fewer than 10 steps per period of a link's lowest frequency warns (the seed scene's
// 30 steps of 0.1 s against the crank's 1080 rad/s: 0.058 steps); enough steps do not.
TEST(Warnings, StepThatDoesNotResolveALinkFrequency) {
  const Scene coarse = load_scene(test::seed_scene_path());
  Model m = build_model(coarse);
  const std::vector<std::string>& w = model_warnings(coarse, m);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("fewer than 10 steps per period"), std::string::npos) << w[0];
  for (const char* link : {"crank", "coupler", "rocker"}) EXPECT_NE(w[0].find(link), std::string::npos) << w[0];
  // The advice: the step count of 10 steps per period of the crank's frequency (max over the run).
  const auto at = w[0].find("use time.steps >= ");
  ASSERT_NE(at, std::string::npos) << w[0];
  const long needed = std::stol(w[0].substr(at + 18));
  EXPECT_GT(needed, 5000);
  EXPECT_LT(needed, 5300);
  const Scene fine = load_scene(test::seed_scene_path(), {fmt::format("time.steps={}", needed)});
  Model mf = build_model(fine);
  EXPECT_TRUE(model_warnings(fine, mf).empty());
  // Only the crank is left unresolved between the coupler's and the crank's limits.
  const Scene middle = load_scene(test::seed_scene_path(), {"time.steps=2000"});
  Model mm = build_model(middle);
  const std::vector<std::string>& wm = model_warnings(middle, mm);
  ASSERT_EQ(wm.size(), 1u);
  EXPECT_NE(wm[0].find("crank"), std::string::npos);
  EXPECT_EQ(wm[0].find("coupler"), std::string::npos);
  EXPECT_EQ(wm[0].find("rocker"), std::string::npos);
}

// The moment form's links are non-symmetric blocks, which the frozen-mode solver takes only up to
// its dense limit (400 DOFs): a 450-point moment-form coupler runs, and the resolution check is
// simply not made for it instead of failing the run.
TEST(Warnings, ResolutionCheckNeverFailsAMomentFormRun) {
  const Scene s = load_scene(test::seed_scene_path(),
                             {"model.form=moment", "mechanism.links.coupler.mass_points=450", "time.steps=10"});
  Model m = build_model(s);
  EXPECT_NO_THROW(model_warnings(s, m));
  EXPECT_NO_THROW(run_scene(s, m, fresh_dir("moment_450")));
}

// A forced run past the stable step: the warning once, and the stability walk of the check reused
// by the run (model.stability, one object).
TEST(Warnings, ForcedStepWarnedOnceWithOneStabilityWalk) {
  const Scene s = load_scene(test::seed_scene_path(), {"integrator.type=rk4", "time.end=0.01", "time.steps=42"});
  Model m = build_model(s);
  EXPECT_THROW(require_stable_step(s, m), InputError);
  ASSERT_TRUE(m.stability.has_value());
  const StabilityReport* walked = &*m.stability;
  const std::vector<std::string> before = model_warnings(s, m);
  EXPECT_EQ(&stability_of(s, m), walked);
  const RunSummary r = run_scene(s, m, fresh_dir("forced"));
  EXPECT_EQ(&*m.stability, walked);
  long forced = 0;
  for (const std::string& w : r.warnings) forced += w.find("forced past the stable step") != std::string::npos;
  EXPECT_EQ(forced, 1);
  ASSERT_FALSE(before.empty());
  EXPECT_NE(before[0].find("forced past the stable step"), std::string::npos);
}

// Every mechanism gives a toggle measure; at a change point it falls to 0 (a local minimum of |g|
// between two computed instants, which MotionWatch searches by golden section: the open branch of
// the dedicated four-bar continues on the other side with the same sign), the linkage's too.
TEST(Toggle, EveryMechanismGivesAMeasure) {
  for (const char* name : {"vesal_fourbar", "slider_crank_ellenbroek", "quick_return_shaper", "linkage_vesal_fourbar",
                           "linkage_slider_crank_ellenbroek", "linkage_quick_return_shaper", "watt_sixbar"}) {
    const Model m = build_model(load_scene(kSource + "/input/" + name + ".yaml"));
    const double g = m.mechanism->toggle_measure(m.mechanism->drive().at(0.0));
    EXPECT_TRUE(std::isfinite(g)) << name;
    EXPECT_GT(std::abs(g), 1e-3) << name;
    EXPECT_LE(std::abs(g), 1.0 + 1e-12) << name;
    MotionWatch watch(*m.mechanism);
    EXPECT_TRUE(watch.active()) << name;
  }
  // The parallelogram four-bar of tests/bad_inputs/92 and the same as a linkage: change point at 180 deg.
  const double deg = std::numbers::pi / 180;
  const std::string four_bar = R"(schema: 1
mechanism:
  type: four_bar
  ground_length: 0.8
  branch: open
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, fibre_distance: 0.004}
  links:
    crank:   {length: 0.3, mass: 0.118, mass_points: 5}
    coupler: {length: 0.8, mass: 0.314, mass_points: 13}
    rocker:  {length: 0.3, mass: 0.235, mass_points: 10}
  drive: {law: constant_speed, theta0_deg: 10, omega: 1}
time: {end: 1.0, steps: 10}
)";
  const Model fb = build_model(load_scene(test::write_scene(four_bar, "_fb")));
  const double far_before = std::abs(fb.mechanism->toggle_measure({0, 170 * deg, 0, 0}));
  const double before = std::abs(fb.mechanism->toggle_measure({0, 179.9 * deg, 0, 0}));
  const double after = std::abs(fb.mechanism->toggle_measure({0, 180.1 * deg, 0, 0}));
  const double far_after = std::abs(fb.mechanism->toggle_measure({0, 190 * deg, 0, 0}));
  EXPECT_LT(before, 0.01);
  EXPECT_LT(after, 0.01);
  EXPECT_GT(far_before, 10 * before);
  EXPECT_GT(far_after, 10 * after);
  const std::string linkage = R"(schema: 1
mechanism:
  type: linkage
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, fibre_distance: 0.004}
  points:
    O1: [0.0, 0.0]
    O2: [0.8, 0.0]
    A:  [0.29544232590366243, 0.05209445330007912]
    B:  [1.0954423259036624, 0.05209445330007912]
  links:
    crank:   {points: [O1, A], length: 0.3, mass: 0.118, mass_points: 5}
    coupler: {points: [A, B], length: 0.8, mass: 0.314, mass_points: 13}
    rocker:  {points: [O2, B], length: 0.3, mass: 0.235, mass_points: 10}
  joints:
    O1: {type: revolute, links: [ground, crank]}
    A:  {type: revolute, links: [crank, coupler]}
    B:  {type: revolute, links: [coupler, rocker]}
    O2: {type: revolute, links: [ground, rocker]}
  driven_joint: O1
  drive: {law: constant_speed, theta0_deg: 10, omega: 1}
time: {end: 1.0, steps: 10}
)";
  const Model lk = build_model(load_scene(test::write_scene(linkage, "_lk")));
  double previous = std::abs(lk.mechanism->toggle_measure({0, 90 * deg, 0, 0}));
  for (double a : {150.0, 170.0, 179.0, 179.9}) {
    const double g = std::abs(lk.mechanism->toggle_measure({0, a * deg, 0, 0}));
    EXPECT_LT(g, previous) << a;
    previous = g;
  }
  EXPECT_LT(previous, 1e-2);
}

// --- Gravity ---------------------------------------------------------------------------------

// A link at rest and horizontal under gravity sags like the static pinned-pinned beam under its
// uniform weight w = m g / L: v(x) = -w x (L^3 - 2 L x^2 + x^3) / (24 EI), 5 w L^4 / (384 EI) at
// mid-span. The parallelogram four-bar at crank angle 90 deg at rest: the coupler is horizontal and
// carries no axial force (crank and rocker vertical), so K u = F is that beam.
double sag_error(int points, double* mid_ratio) {
  const std::string text = fmt::format(R"(schema: 1
gravity: [0, -9.81]
mechanism:
  type: four_bar
  ground_length: 0.8
  branch: open
  material: {{E: 200.0e9, density: 7800}}
  section: {{I: 2.0e-10, fibre_distance: 0.004}}
  links:
    crank:   {{length: 0.3, mass: 0.118, mass_points: 5}}
    coupler: {{length: 0.8, mass: 0.314, mass_points: {}}}
    rocker:  {{length: 0.3, mass: 0.235, mass_points: 10}}
  drive: {{law: constant_speed, theta0_deg: 90, omega: 0}}
time: {{end: 1.0, steps: 10}}
)",
                                       points);
  Model m = build_model(load_scene(test::write_scene(text, std::to_string(points))));
  m.system->set_time(0.0);
  SparseMatrix K = m.system->pattern();
  m.system->assemble(0.0, 0.0, 1.0, K);
  Vector F(m.system->size());
  m.system->load(F);
  Eigen::SparseLU<SparseMatrix> lu(K);
  const Vector u = lu.solve(F);
  const int c = 1;  // the coupler
  const LinkElement& e = m.system->element(c);
  Eigen::VectorXd local;
  m.system->local_values(c, u, local);
  StationOutput out;
  e.output(local, kDeflection, out);
  const double L = 0.8, EI = 200.0e9 * 2.0e-10, w = 0.314 * 9.81 / L;
  double worst = 0, peak = 5 * w * std::pow(L, 4) / (384 * EI);
  for (int p = 0; p < e.station_count(); ++p) {
    const double x = e.stations()[p];
    const double exact = -w * x * (L * L * L - 2 * L * x * x + x * x * x) / (24 * EI);
    EXPECT_LT(out.deflection[p], 0) << "sags downward (the coupler's chord y is global +y) at " << x;
    worst = std::max(worst, std::abs(out.deflection[p] - exact) / peak);
    if (std::abs(x - L / 2) < 1e-12) *mid_ratio = -out.deflection[p] / peak;
  }
  return worst;
}

TEST(Gravity, HorizontalLinkAtRestSagsLikeTheStaticBeam) {
  double mid13 = 0, mid49 = 0;
  const double e13 = sag_error(13, &mid13), e49 = sag_error(49, &mid49);
  std::printf("gravity sag at mid-span / (5 w L^4 / 384 EI): %.6f (13 points), %.6f (49 points); largest error over "
              "the points / the exact peak: %.3g, %.3g\n", mid13, mid49, e13, e49);
  EXPECT_NEAR(mid13, 1.0, 0.02);
  EXPECT_NEAR(mid49, 1.0, 0.002);
  EXPECT_LT(e13, 0.02);
  EXPECT_LT(e49, e13 / 8);  // discretisation error, O(h^2): (14/50)^2 = 0.078
}

// Without gravity the same scene at rest has no load at all.
TEST(Gravity, NoneByDefault) {
  Model m = build_model(load_scene(test::seed_scene_path()));
  EXPECT_EQ(m.mechanism->gravity(), Eigen::Vector2d::Zero());
  RigidState r;
  m.mechanism->evaluate({0, 0.5, 0, 0}, r);
  EXPECT_EQ(r.drive_torque, 0.0);
}

// At rest the drive torque holds the weight: T = dV/dtheta, V = -sum m_i g . r_Gi(theta) the
// potential of every mass (links, rigid links, sliders, blocks), by central differences of the
// rigid kinematics.
double potential(const Mechanism& mech, double theta, const Eigen::Vector2d& g, double slider_mass) {
  RigidState r;
  mech.evaluate({0, theta, 0, 0}, r);
  double V = 0;
  for (int k = 0; k < mech.link_count(); ++k) {
    const LinkInertia& l = mech.link(k);
    const Eigen::Vector2d ex(std::cos(r.motion[k].theta), std::sin(r.motion[k].theta));
    V -= g.dot(l.mass * r.motion[k].origin + l.first_moment * ex);
  }
  if (slider_mass > 0) {  // the slider at the rod's far end
    const int rod = mech.link_count() - 1;
    const Eigen::Vector2d ex(std::cos(r.motion[rod].theta), std::sin(r.motion[rod].theta));
    V -= slider_mass * g.dot(r.motion[rod].origin + mech.link(rod).length * ex);
  }
  return V;
}

TEST(Gravity, DriveTorqueAtRestIsTheStaticMoment) {
  const Eigen::Vector2d g(2.0, -9.81);
  struct Case {
    const char* scene;
    bool slider;
  };
  for (const Case& c : {Case{"vesal_fourbar", false}, Case{"linkage_vesal_fourbar", false},
                        Case{"slider_crank_ellenbroek", true}}) {
    const Model m = build_model(load_scene(kSource + "/input/" + c.scene + ".yaml", {"gravity=[2.0, -9.81]"}));
    const Mechanism& mech = *m.mechanism;
    const double ms = c.slider ? dynamic_cast<const SliderCrank&>(mech).slider_mass() : 0.0;
    for (double theta : {0.3, 1.1, 2.5, 4.0}) {
      RigidState r;
      mech.evaluate({0, theta, 0, 0}, r);
      const double h = 1e-5;
      const double dV = (potential(mech, theta + h, g, ms) - potential(mech, theta - h, g, ms)) / (2 * h);
      EXPECT_NEAR(r.drive_torque, dV, 1e-6 * std::max(1.0, std::abs(dV))) << c.scene << " at " << theta;
      EXPECT_GT(std::abs(r.drive_torque), 1e-3) << c.scene;
      // Every link's weight reaches the elements with the rigid motion.
      for (const LinkMotion& lm : r.motion) EXPECT_EQ(lm.gravity, g) << c.scene;
    }
  }
  // The dedicated four-bar and the same as a linkage: one torque and one set of ground forces.
  const Model a = build_model(load_scene(kSource + "/input/vesal_fourbar.yaml", {"gravity=[2.0, -9.81]"}));
  const Model b = build_model(load_scene(kSource + "/input/linkage_vesal_fourbar.yaml", {"gravity=[2.0, -9.81]"}));
  RigidState ra, rb;
  a.mechanism->evaluate({0, 0.9, 0.7, 0.2}, ra);
  b.mechanism->evaluate({0, 0.9, 0.7, 0.2}, rb);
  EXPECT_NEAR(ra.drive_torque, rb.drive_torque, 1e-9 * std::abs(ra.drive_torque));
}

}  // namespace
}  // namespace flexlink
