#include "integrators/IntegratorRegistry.hpp"

#include "core/Error.hpp"
#include "integrators/CentralDifference.hpp"
#include "integrators/DormandPrince.hpp"
#include "integrators/ExponentialMidpoint.hpp"
#include "integrators/GeneralizedAlpha.hpp"
#include "integrators/IntegratorParse.hpp"
#include "integrators/ModalExponential.hpp"
#include "integrators/Newmark.hpp"
#include "integrators/RungeKutta4.hpp"
#include "integrators/WilsonTheta.hpp"

namespace flexlink {

namespace {

// The entry of the scheme whose parameters are Params: `type` from Params::type, defaults from
// Params{}, parse and make given, describe(Params).
template <class Params, class Scheme>
IntegratorEntry entry(std::string help, Params (*parse)(const SceneNode&)) {
  return IntegratorEntry{
      .name = Params::type,
      .help = std::move(help),
      .defaults = Params{},
      .parse = [parse](const SceneNode& node) -> IntegratorParams { return parse(node); },
      .make = [](const IntegratorParams& params) -> std::unique_ptr<Integrator> {
        const Params& p = std::get<Params>(params);
        if (auto q = problem(p)) throw Error(std::string(Params::type) + "." + q->key + ": " + q->message);
        return std::make_unique<Scheme>(p);
      },
      .describe = [](const IntegratorParams& params) { return flexlink::describe(std::get<Params>(params)); }};
}

}  // namespace

void IntegratorRegistry::add(IntegratorEntry e) {
  const std::string key = e.name;
  entries_.emplace(key, std::move(e));
}

std::vector<std::string> IntegratorRegistry::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, e] : entries_) out.push_back(k);
  return out;
}

const IntegratorEntry& IntegratorRegistry::at(const std::string& type) const {
  const auto it = entries_.find(type);
  if (it == entries_.end()) throw Error("no integrator '" + type + "' is registered");
  return it->second;
}

std::unique_ptr<Integrator> IntegratorRegistry::make(const IntegratorParams& params) const {
  return at(integrator_type(params)).make(params);
}

std::string IntegratorRegistry::describe(const IntegratorParams& params) const {
  return at(integrator_type(params)).describe(params);
}

const IntegratorRegistry& integrators() {
  static const IntegratorRegistry registry = [] {
    IntegratorRegistry r;
    r.add(entry<NewmarkParams, Newmark>(
        "Newmark beta-gamma (presets average_acceleration, linear_acceleration, fox_goodwin)", parse_newmark));
    r.add(entry<WilsonThetaParams, WilsonTheta>("Wilson theta (theta, default 1.4), implicit", parse_wilson_theta));
    r.add(entry<HhtParams, GeneralizedAlpha>("Hilber-Hughes-Taylor (alpha in [-1/3, 0], default -0.05), implicit",
                                             parse_hht));
    r.add(entry<GeneralizedAlphaParams, GeneralizedAlpha>(
        "Chung-Hulbert generalized-alpha (rho_inf in [0, 1], default 0.8), implicit", parse_generalized_alpha));
    r.add(entry<CentralDifferenceParams, CentralDifference>("central difference, explicit (omega dt <= 2)",
                                                            parse_central_difference));
    r.add(entry<RungeKutta4Params, RungeKutta4>("classical Runge-Kutta 4, explicit (omega dt <= 2.83)", parse_rk4));
    r.add(entry<DormandPrinceParams, DormandPrince>(
        "adaptive Dormand-Prince 5(4), explicit, local error control (rtol, atol, atol_velocity)", parse_dopri5));
    r.add(entry<ExponentialMidpointParams, ExponentialMidpoint>(
        "exact step of the system frozen at the step's midpoint (load linear), per link; large steps",
        parse_exponential_midpoint));
    r.add(entry<ModalExponentialParams, ModalExponential>(
        "exponential Runge-Kutta in each link's constant modal basis (order 2 or 4), damped or not; large steps",
        parse_modal_exponential));
    return r;
  }();
  return registry;
}

}  // namespace flexlink
