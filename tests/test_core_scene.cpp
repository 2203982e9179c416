// Scene loading: defaults, overrides, and errors that name where they come from.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "TestSupport.hpp"
#include "core/Error.hpp"

namespace flexlink {
namespace {

std::string error_of(const std::string& file, const std::vector<std::string>& overrides = {}) {
  try {
    const Scene s = load_scene(file, overrides);
    build_model(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, SeedSceneReadsTheSeedsNumbers) {
  const Scene s = load_scene(test::seed_scene_path());
  EXPECT_EQ(s.name, "vesal_fourbar");
  EXPECT_EQ(s.steps, 30);
  EXPECT_DOUBLE_EQ(s.t_end, 3.0);
  EXPECT_EQ(s.model.form, "load");
  EXPECT_EQ(s.model.initial_acceleration, "consistent");
  const LinkSpec coupler = parse_link(s.mechanism, "coupler");
  EXPECT_DOUBLE_EQ(coupler.mass, 0.314);
  EXPECT_EQ(coupler.mass_points, 13);
  EXPECT_DOUBLE_EQ(coupler.E * coupler.I, 40.0);
  EXPECT_DOUBLE_EQ(coupler.fibre_distance, 0.004);
}

TEST(Scene, OverridesAreTypedLikeTheFile) {
  const Scene s = load_scene(test::seed_scene_path(), {"time.steps=3000", "solver.type=umfpack"});
  EXPECT_EQ(s.steps, 3000);
  EXPECT_EQ(s.solver, "umfpack");
  EXPECT_EQ(error_of(test::seed_scene_path(), {"time.steps=many"}),
            "--set time.steps: 'time.steps': expected a number, found 'many'");
}

TEST(Scene, UnknownKeyNamesFileLineColumnAndTheClosestKey) {
  std::ifstream in(test::seed_scene_path());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("ground_length"), 13, "ground_lenght");
  const std::string file = test::write_scene(text);
  const std::string e = error_of(file);
  EXPECT_EQ(e.rfind(file + ":6:3: unknown key 'mechanism.ground_lenght' (did you mean 'ground_length'?)", 0),
            0u)
      << e;
}

TEST(Scene, SectionShapesGiveAreaInertiaAndFibre) {
  const Scene c = load_scene(test::seed_scene_path(), {"mechanism.section={rectangle: {width: 0.01, height: 0.004}}"});
  const LinkSpec r = parse_link(c.mechanism, "rocker");
  EXPECT_DOUBLE_EQ(r.I, 0.01 * 0.004 * 0.004 * 0.004 / 12);
  EXPECT_DOUBLE_EQ(r.fibre_distance, 0.002);
  EXPECT_DOUBLE_EQ(r.mass, 0.235);  // an explicit mass wins over density * area * length
  const Scene d = load_scene(test::seed_scene_path(), {"mechanism.section={circle: {diameter: 0.008}}",
                                                       "mechanism.links.crank={length: 0.3, mass_points: 5}"});
  const LinkSpec circle = parse_link(d.mechanism, "crank");
  EXPECT_NEAR(circle.I, 2.0106e-10, 1e-14);
  EXPECT_DOUBLE_EQ(circle.fibre_distance, 0.004);
  EXPECT_DOUBLE_EQ(circle.mass, 7800 * 3.14159265358979323846 * 0.004 * 0.004 * 0.3);
  EXPECT_NE(error_of(test::seed_scene_path(), {"mechanism.links.crank.mass=null"}).find("has no value"),
            std::string::npos);
}

TEST(Scene, RefusedModelOptionsExplainWhy) {
  EXPECT_NE(error_of(test::seed_scene_path(), {"model.torque_coupling=elastic"}).find("mass matrix singular"),
            std::string::npos);
  EXPECT_NE(error_of(test::seed_scene_path(), {"model.coriolis=true"}).find("second order"), std::string::npos);
}

TEST(Scene, BadValuesAreRefused) {
  EXPECT_NE(error_of(test::seed_scene_path(), {"mechanism.links.coupler.length=-0.8"}).find("must be positive"),
            std::string::npos);
  EXPECT_NE(error_of(test::seed_scene_path(), {"mechanism.links.rocker.mass_points=0"}).find("between 1 and"),
            std::string::npos);
  EXPECT_NE(error_of(test::seed_scene_path(), {"integrator.type=newmarc"}).find("did you mean 'newmark'"),
            std::string::npos);
  EXPECT_NE(error_of(test::seed_scene_path(), {"integrator.gamma=0.4"}).find("unstable"), std::string::npos);
}

}  // namespace
}  // namespace flexlink
