#pragma once
// The scene layer's half of the integrator registry: one `integrator:` map (its type known) ->
// that scheme's typed parameters. Each reader allows only its scheme's keys, takes its defaults
// from the params struct (integrators/IntegratorParams.hpp) and reports a refused value
// (problem()) at the key's file:line:col. Only IntegratorParse.cpp includes the scene reader.
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class SceneNode;

NewmarkParams parse_newmark(const SceneNode& node);
WilsonThetaParams parse_wilson_theta(const SceneNode& node);
HhtParams parse_hht(const SceneNode& node);
GeneralizedAlphaParams parse_generalized_alpha(const SceneNode& node);
CentralDifferenceParams parse_central_difference(const SceneNode& node);
RungeKutta4Params parse_rk4(const SceneNode& node);
DormandPrinceParams parse_dopri5(const SceneNode& node);
ExponentialMidpointParams parse_exponential_midpoint(const SceneNode& node);
ModalExponentialParams parse_modal_exponential(const SceneNode& node);

}  // namespace flexlink
