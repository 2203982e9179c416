#include "integrators/IntegratorParse.hpp"

#include "core/Registry.hpp"
#include "core/SceneReader.hpp"
#include "integrators/IntegratorRegistry.hpp"

namespace flexlink {

namespace {

// A value the scheme refuses, reported at its key.
template <class Params>
Params checked(const SceneNode& node, const Params& p) {
  if (auto q = problem(p)) node.at(q->key).fail(q->message);
  return p;
}

}  // namespace

NewmarkParams parse_newmark(const SceneNode& node) {
  node.allow({"type", "preset", "beta", "gamma"});
  NewmarkParams p = *newmark_preset(node.choice("preset", "average_acceleration",
                                                {"average_acceleration", "linear_acceleration", "fox_goodwin"}));
  if (node.has("beta")) p.beta = node.at("beta").positive();
  if (node.has("gamma")) p.gamma = node.at("gamma").positive();
  return checked(node, p);
}

WilsonThetaParams parse_wilson_theta(const SceneNode& node) {
  node.allow({"type", "theta"});
  WilsonThetaParams p;
  p.theta = node.number("theta", p.theta);
  return checked(node, p);
}

HhtParams parse_hht(const SceneNode& node) {
  node.allow({"type", "alpha"});
  HhtParams p;
  p.alpha = node.number("alpha", p.alpha);
  return checked(node, p);
}

GeneralizedAlphaParams parse_generalized_alpha(const SceneNode& node) {
  node.allow({"type", "rho_inf"});
  GeneralizedAlphaParams p;
  p.rho_inf = node.number("rho_inf", p.rho_inf);
  return checked(node, p);
}

CentralDifferenceParams parse_central_difference(const SceneNode& node) {
  node.allow({"type"});
  return {};
}

RungeKutta4Params parse_rk4(const SceneNode& node) {
  node.allow({"type"});
  return {};
}

DormandPrinceParams parse_dopri5(const SceneNode& node) {
  node.allow({"type", "rtol", "atol", "atol_velocity"});
  DormandPrinceParams p;
  p.rtol = node.positive("rtol", p.rtol);
  p.atol = node.positive("atol", p.atol);
  if (node.has("atol_velocity")) p.atol_velocity = node.at("atol_velocity").positive();
  return checked(node, p);
}

ExponentialMidpointParams parse_exponential_midpoint(const SceneNode& node) {
  node.allow({"type"});
  return {};
}

ModalExponentialParams parse_modal_exponential(const SceneNode& node) {
  node.allow({"type", "order"});
  ModalExponentialParams p;
  p.order = static_cast<int>(node.integer("order", p.order, 2, 4));
  return checked(node, p);
}

IntegratorParams IntegratorRegistry::parse(const SceneNode& node) const {
  const SceneNode type = node.at("type");
  const std::string key = type.text();
  const auto it = entries_.find(key);
  if (it == entries_.end()) fail_unknown_type(type, keys());
  return it->second.parse(node);
}

}  // namespace flexlink
