// The rounding guard (analyses/RoundingGuard): eps lambda_max / lambda_1 per link. A lumped_fd
// coupler of 7 800 points (the seed's peak deflection moves by -12 % there) is warned in run with
// the link, its points and what to use instead; steady and sweep refuse such a link; 130 points
// (the seed) are silent; the estimate follows 0.16 N^4.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "TestSupport.hpp"
#include "analyses/RoundingGuard.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/SteadyRun.hpp"
#include "analyses/Warnings.hpp"
#include "core/Error.hpp"

namespace flexlink {
namespace {

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(RoundingGuard, EstimateFollowsTheFourthPowerOfThePoints) {
  double previous = 0;
  for (int points : {130, 1000, 3900, 7800}) {
    Model model = build_model(load_scene(test::seed_scene_path(),
                                         {"mechanism.links.coupler.mass_points=" + std::to_string(points)}));
    const std::vector<RoundingLoss> losses = rounding_losses(model);
    ASSERT_EQ(losses.size(), 3u);  // crank, coupler, rocker
    const RoundingLoss& c = losses[1];
    EXPECT_EQ(c.names, "coupler");
    // lambda_max / lambda_1 of the pinned beam's finite differences: (2 N / pi)^4 within 30 %.
    const double expected = std::pow(2.0 * points / std::numbers::pi, 4);
    EXPECT_NEAR(c.lambda_max / c.lambda_1 / expected, 1.0, 0.3) << points;
    EXPECT_NEAR(c.error, std::numeric_limits<double>::epsilon() * c.lambda_max / c.lambda_1, 1e-3 * c.error);
    EXPECT_GT(c.error, previous);
    previous = c.error;
  }
}

TEST(RoundingGuard, RunWarnsAboutASevenThousandEightHundredPointLink) {
  Model model = build_model(load_scene(test::seed_scene_path(), {"mechanism.links.coupler.mass_points=7800"}));
  const std::vector<std::string> w = rounding_warnings(load_scene(test::seed_scene_path(),
                                                                  {"mechanism.links.coupler.mass_points=7800"}),
                                                       model);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(has(w[0], "the coupler's 7800 points")) << w[0];
  EXPECT_TRUE(has(w[0], "digits")) << w[0];
  EXPECT_TRUE(has(w[0], "hermite_fe")) << w[0];
  EXPECT_TRUE(has(w[0], "at most about")) << w[0];
  // and model_warnings (what run lists in summary.json and prints) carries it
  const Scene scene = load_scene(test::seed_scene_path(), {"mechanism.links.coupler.mass_points=7800"});
  Model again = build_model(scene);
  bool found = false;
  for (const std::string& s : model_warnings(scene, again)) found = found || has(s, "the coupler's 7800 points");
  EXPECT_TRUE(found);
  // The seed's 13 points: nothing.
  const Scene seed = load_scene(test::seed_scene_path());
  Model small = build_model(seed);
  EXPECT_TRUE(rounding_warnings(seed, small).empty());
  EXPECT_NO_THROW(require_rounding(seed, small));
}

TEST(RoundingGuard, SteadyAndSweepRefuseSuchALink) {
  const std::string file = FLEXLINK_SOURCE_DIR "/input/slider_crank_ellenbroek.yaml";
  const Scene fine = load_scene(file, {"mechanism.links.rod.mass_points=7800"});
  try {
    cycle_at_speed(fine, CycleOptions{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(has(what, "mass_points")) << what;  // the key, with where it was set
    EXPECT_TRUE(has(what, "the rod's 7800 points")) << what;
    EXPECT_TRUE(has(what, "hermite_fe")) << what;
  }
  Model model = build_model(fine);
  EXPECT_THROW(require_rounding(fine, model), InputError);
  // 500 points are accepted.
  const Scene resolved = load_scene(file, {"mechanism.links.rod.mass_points=500"});
  Model ok = build_model(resolved);
  EXPECT_NO_THROW(require_rounding(resolved, ok));
}

}  // namespace
}  // namespace flexlink
