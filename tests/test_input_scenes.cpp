// The scenes in input/ that come with the slider-crank, the quick-return and the crossed four-bar:
// they load, build, and carry the data their comments promise.
#include <gtest/gtest.h>

#include <numbers>

#include "analyses/Simulation.hpp"
#include "mechanisms/SliderCrank.hpp"

namespace flexlink {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(InputScenes, SliderCrankEllenbroekHasTheBenchmarkData) {
  const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml");
  Model model = build_model(scene);
  const auto& sc = dynamic_cast<const SliderCrank&>(*model.mechanism);
  EXPECT_EQ(model.system->element(0).dofs(), 0);  // rigid crank
  EXPECT_EQ(sc.crank_length(), 0.15);
  EXPECT_EQ(sc.rod_length(), 0.3);
  EXPECT_EQ(sc.offset(), 0.0);
  const double rod_mass = 7870 * kPi * 0.006 * 0.006 / 4 * 0.3;
  EXPECT_NEAR(model.system->element(1).mass(), rod_mass, 1e-15);
  EXPECT_NEAR(sc.slider_mass(), rod_mass / 2, 1e-15);
  for (double t : {0.0, 0.01, 0.1}) {
    EXPECT_EQ(sc.drive().at(t).omega, 150.0);
    EXPECT_EQ(sc.drive().at(t).alpha, 0.0);
  }
  EXPECT_NEAR(scene.t_end, 3 * 2 * kPi / 150, 1e-15);  // three crank turns
}

TEST(InputScenes, FourBarCrossedAssemblesThroughout) {
  const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/fourbar_crossed.yaml");
  Model model = build_model(scene);
  EXPECT_NE(model.mechanism->describe().find("crossed branch"), std::string::npos);
  for (long n = 0; n <= scene.steps; ++n) model.system->set_time(scene.t_end * n / scene.steps);  // assembles throughout
}

TEST(InputScenes, QuickReturnShaperBuilds) {
  const Scene scene = load_scene(FLEXLINK_SOURCE_DIR "/input/quick_return_shaper.yaml");
  Model model = build_model(scene);
  EXPECT_EQ(model.system->size(), 15 + 9);  // rigid crank, rocker, link
  EXPECT_EQ(model.system->element(0).dofs(), 0);
}

}  // namespace
}  // namespace flexlink
