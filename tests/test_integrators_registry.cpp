// The integrator registry's typed configuration: the defaults are the documented ones
// (docs/integrators.md's table), every registered type goes parse -> make -> describe and back to
// the same words, make() refuses what the scene reader refuses, and no header under integrators/
// includes the scene reader (the schemes are built from plain values only).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/Error.hpp"
#include "integrators/IntegratorParse.hpp"
#include "integrators/IntegratorRegistry.hpp"
#include "MechanismTestKit.hpp"

namespace flexlink {
namespace {

IntegratorParams parse(const std::string& yaml) { return integrators().parse(testkit::yaml_node(yaml, "integrator")); }

TEST(IntegratorParams, DefaultsAreTheDocumentedOnes) {
  // A scene without `integrator:` runs Newmark's average acceleration.
  const auto nm = std::get<NewmarkParams>(default_integrator_params());
  EXPECT_EQ(nm.beta, 0.25);
  EXPECT_EQ(nm.gamma, 0.5);
  const auto& r = integrators();
  EXPECT_EQ(std::get<NewmarkParams>(r.defaults("newmark")).beta, 0.25);
  EXPECT_EQ(std::get<NewmarkParams>(r.defaults("newmark")).gamma, 0.5);
  EXPECT_EQ(std::get<WilsonThetaParams>(r.defaults("wilson_theta")).theta, 1.4);
  EXPECT_EQ(std::get<HhtParams>(r.defaults("hht")).alpha, -0.05);
  EXPECT_EQ(std::get<GeneralizedAlphaParams>(r.defaults("generalized_alpha")).rho_inf, 0.8);
  const auto dp = std::get<DormandPrinceParams>(r.defaults("dopri5"));
  EXPECT_EQ(dp.rtol, 1e-6);
  EXPECT_EQ(dp.atol, 1e-9);
  EXPECT_FALSE(dp.atol_velocity.has_value());
  EXPECT_EQ(dp.velocity_tolerance(), 1e3 * dp.atol);  // 1000 atol
  EXPECT_EQ(std::get<ModalExponentialParams>(r.defaults("modal_exponential")).order, 2);
  // Newmark's presets.
  EXPECT_EQ(newmark_preset("average_acceleration")->beta, 0.25);
  EXPECT_EQ(newmark_preset("linear_acceleration")->beta, 1.0 / 6);
  EXPECT_EQ(newmark_preset("fox_goodwin")->beta, 1.0 / 12);
  EXPECT_EQ(newmark_preset("fox_goodwin")->gamma, 0.5);
  EXPECT_FALSE(newmark_preset("fox_godwin").has_value());
  // The help texts quote the same defaults.
  EXPECT_NE(r.help("wilson_theta").find("default 1.4"), std::string::npos);
  EXPECT_NE(r.help("hht").find("default -0.05"), std::string::npos);
  EXPECT_NE(r.help("generalized_alpha").find("default 0.8"), std::string::npos);
}

TEST(IntegratorParams, EveryTypeRoundTripsParseMakeDescribe) {
  const std::vector<std::string> keys = integrators().keys();
  ASSERT_EQ(keys.size(), 9u);
  for (const std::string& key : keys) {
    const IntegratorEntry& e = integrators().at(key);
    EXPECT_EQ(e.name, key);
    EXPECT_EQ(integrator_type(e.defaults), key);
    // `{type: key}` parses to the defaults, and the scheme built from them says so.
    const IntegratorParams p = parse("{type: " + key + "}");
    EXPECT_EQ(integrator_type(p), key);
    EXPECT_EQ(p.index(), e.defaults.index()) << key;
    const std::string words = integrators().describe(p);
    EXPECT_EQ(words, integrators().describe(e.defaults)) << key;
    const auto scheme = integrators().make(p);
    EXPECT_EQ(scheme->name(), words) << key;
  }
  // Words of a few non-default sets (summaries print them).
  EXPECT_EQ(integrators().describe(parse("{type: newmark}")), "newmark(beta=0.25, gamma=0.5)");
  EXPECT_EQ(integrators().make(parse("{type: newmark, preset: fox_goodwin}"))->name(), "newmark(beta=0.0833333, gamma=0.5)");
  EXPECT_EQ(integrators().make(parse("{type: newmark, preset: linear_acceleration, gamma: 0.6}"))->name(),
            "newmark(beta=0.166667, gamma=0.6)");
  EXPECT_EQ(integrators().make(parse("{type: hht, alpha: -0.1}"))->name(), "hht(alpha=-0.1)");
  EXPECT_EQ(integrators().make(parse("{type: generalized_alpha, rho_inf: 0.5}"))->name(), "generalized_alpha(rho_inf=0.5)");
  EXPECT_EQ(integrators().make(parse("{type: wilson_theta, theta: 2}"))->name(), "wilson_theta(theta=2)");
  EXPECT_EQ(integrators().make(parse("{type: dopri5, atol: 1e-8}"))->name(),
            "dopri5(rtol=1e-06, atol=1e-08, atol_velocity=1e-05)");
  EXPECT_EQ(integrators().make(parse("{type: dopri5, atol_velocity: 3e-4}"))->name(),
            "dopri5(rtol=1e-06, atol=1e-09, atol_velocity=0.0003)");
  EXPECT_EQ(integrators().make(parse("{type: modal_exponential, order: 4}"))->name(), "modal_exponential(order=4)");
  // The parsed values themselves.
  const auto fg = std::get<NewmarkParams>(parse("{type: newmark, preset: fox_goodwin, beta: 0.2}"));
  EXPECT_EQ(fg.beta, 0.2);
  EXPECT_EQ(fg.gamma, 0.5);
  EXPECT_EQ(std::get<GeneralizedAlphaParams>(parse("{type: generalized_alpha, rho_inf: 0}")).rho_inf, 0.0);
}

TEST(IntegratorParams, TheSchemesPropertiesFollowTheirParameters) {
  // Newmark: unconditionally stable for the average acceleration, 1/sqrt(gamma/2 - beta) below it.
  EXPECT_TRUE(std::isinf(integrators().make(NewmarkParams{})->stability_limit()));
  EXPECT_NEAR(integrators().make(*newmark_preset("linear_acceleration"))->stability_limit(), std::sqrt(12.0), 1e-12);
  EXPECT_NEAR(integrators().make(*newmark_preset("fox_goodwin"))->stability_limit(), std::sqrt(6.0), 1e-12);
  EXPECT_EQ(integrators().make(CentralDifferenceParams{})->stability_limit(), 2.0);
  EXPECT_NEAR(integrators().make(RungeKutta4Params{})->stability_limit(), 2 * std::sqrt(2.0), 1e-15);
  EXPECT_TRUE(integrators().make(NewmarkParams{})->ends_on_equilibrium());
  EXPECT_FALSE(integrators().make(GeneralizedAlphaParams{})->ends_on_equilibrium());
}

TEST(IntegratorParams, MakeRefusesWhatTheSceneRefuses) {
  auto make_error = [](const IntegratorParams& p) -> std::string {
    try {
      integrators().make(p);
    } catch (const InputError&) {
      return "InputError";  // make() knows no file: a plain Error
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(make_error(NewmarkParams{.beta = 0.6, .gamma = 0.5}), "newmark.beta: beta must not exceed 1/2");
  EXPECT_EQ(make_error(NewmarkParams{.beta = 0.25, .gamma = 0.4}), "newmark.gamma: gamma < 1/2 makes Newmark's method unstable");
  EXPECT_EQ(make_error(NewmarkParams{.beta = 0.0, .gamma = 0.5}), "newmark.beta: beta 0 must be a positive number");
  EXPECT_NE(make_error(WilsonThetaParams{.theta = 1.36}).find("wilson_theta.theta: theta 1.36 < (1 + sqrt 3)/2"),
            std::string::npos);
  EXPECT_EQ(make_error(HhtParams{.alpha = 0.1}), "hht.alpha: HHT alpha 0.1 is outside [-1/3, 0] (alpha <= 0 dissipates)");
  EXPECT_EQ(make_error(GeneralizedAlphaParams{.rho_inf = std::nan("")}), "generalized_alpha.rho_inf: rho_inf nan is outside [0, 1]");
  EXPECT_EQ(make_error(DormandPrinceParams{.rtol = 1e-15}), "dopri5.rtol: rtol below 1e-14 cannot be met in double precision");
  EXPECT_EQ(make_error(ModalExponentialParams{.order = 3}), "modal_exponential.order: modal_exponential has orders 2 and 4");
  EXPECT_EQ(make_error(ModalExponentialParams{.order = 4}), "");
  // The scene reader refuses the same values at the key's place.
  try {
    parse("{type: newmark, beta: 0.6}");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inline.yaml:1:23: 'integrator.beta': beta must not exceed 1/2"), std::string::npos)
        << e.what();
  }
}

TEST(IntegratorParams, NoIntegratorHeaderIncludesTheSceneReader) {
  namespace fs = std::filesystem;
  int headers = 0;
  for (const auto& f : fs::directory_iterator(fs::path(FLEXLINK_SOURCE_DIR) / "integrators")) {
    if (f.path().extension() != ".hpp") continue;
    ++headers;
    std::ifstream in(f.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("#include", 0) != 0) continue;
      EXPECT_EQ(line.find("SceneReader"), std::string::npos) << f.path() << ": " << line;
      EXPECT_EQ(line.find("yaml"), std::string::npos) << f.path() << ": " << line;
      EXPECT_EQ(line.find("core/Scene.hpp"), std::string::npos) << f.path() << ": " << line;
    }
  }
  EXPECT_GE(headers, 12);
}

}  // namespace
}  // namespace flexlink
