// Warnings about results no material could give: a stress above kMaxPlausibleStress (5 GPa) names
// the link, its stress and when; below it nothing is said. Unit slips in the input: every
// implausible length (tests/cli/check_unit_warnings.sh runs the CLI on a scene in millimetres).
#include <gtest/gtest.h>

#include <string>

#include "analyses/Warnings.hpp"
#include "core/Scene.hpp"

namespace flexlink {
namespace {

TEST(AnalysesUnitWarnings, StressPastAnyMaterialIsNamed) {
  std::vector<LinkDeflection> links{{"crank", 0.4, 1e-4, 0.1, 6.63e11, 0.25}, {"rocker", 0.6, 1e-4, 0.1, 4.9e9, 0.3}};
  const std::vector<std::string> w = result_warnings(links);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("the crank's stress 6.63e+05 MPa (t = 0.25 s) passes the strength of any structural material"),
            std::string::npos)
      << w[0];
  links[0].max_stress = 2e9;  // a strong steel's: no warning
  EXPECT_TRUE(result_warnings(links).empty());
}

TEST(AnalysesUnitWarnings, EveryImplausibleLengthIsNamed) {
  const Scene s = load_scene(std::string(FLEXLINK_SOURCE_DIR) + "/input/vesal_fourbar.yaml",
                             {"mechanism.links.crank.length=300", "mechanism.links.coupler.length=800",
                              "mechanism.links.rocker.length=600", "mechanism.ground_length=700"});
  std::string lengths;
  for (const std::string& w : input_warnings(s))
    if (w.find("read in metres") != std::string::npos) lengths = w;
  for (const char* part : {"the crank is 300 m long", "the coupler is 800 m long", "the rocker is 600 m long",
                           "the ground is 700 m long"})
    EXPECT_NE(lengths.find(part), std::string::npos) << part << " in: " << lengths;
}

TEST(AnalysesUnitWarnings, SectionDeepAgainstItsLink) {
  const std::string seed = std::string(FLEXLINK_SOURCE_DIR) + "/input/vesal_fourbar.yaml";
  auto depth_warning = [](const Scene& s) {
    for (const std::string& w : input_warnings(s))
      if (w.find("beam theory") != std::string::npos) return w;
    return std::string();
  };
  // 0.1 x 0.3 m is 1/3 of the crank: beyond 1/10; the seed's own 8 mm is 2.7 %.
  const std::string w = depth_warning(load_scene(seed, {"mechanism.section={circle: {diameter: 0.1}}"}));
  EXPECT_NE(w.find("the crank's section is 0.1 m deep on a 0.3 m link (33.3 % of its length)"), std::string::npos) << w;
  EXPECT_NE(w.find("the rocker's section is 0.1 m deep on a 0.6 m link"), std::string::npos) << w;
  EXPECT_NE(w.find("the coupler's section is 0.1 m deep on a 0.8 m link"), std::string::npos) << w;
  EXPECT_EQ(depth_warning(load_scene(seed, {"mechanism.section={circle: {diameter: 0.07}}"})).find("coupler"),
            std::string::npos);  // 8.75 % of 0.8 m: not the coupler
  EXPECT_TRUE(depth_warning(load_scene(seed)).empty());
}

}  // namespace
}  // namespace flexlink
