#include "integrators/IntegratorRegistry.hpp"

#include "integrators/CentralDifference.hpp"
#include "integrators/DormandPrince.hpp"
#include "integrators/ExponentialMidpoint.hpp"
#include "integrators/GeneralizedAlpha.hpp"
#include "integrators/ModalExponential.hpp"
#include "integrators/Newmark.hpp"
#include "integrators/RungeKutta4.hpp"
#include "integrators/WilsonTheta.hpp"

namespace flexlink {

const IntegratorRegistry& integrators() {
  static const IntegratorRegistry registry = [] {
    IntegratorRegistry r;
    r.add("newmark", "Newmark beta-gamma (presets average_acceleration, linear_acceleration, fox_goodwin)",
          [](const SceneNode& n) { return std::make_unique<Newmark>(n); });
    r.add("wilson_theta", "Wilson theta (theta, default 1.4), implicit",
          [](const SceneNode& n) { return std::make_unique<WilsonTheta>(n); });
    r.add("hht", "Hilber-Hughes-Taylor (alpha in [-1/3, 0], default -0.05), implicit",
          [](const SceneNode& n) { return GeneralizedAlpha::from_yaml(n, true); });
    r.add("generalized_alpha", "Chung-Hulbert generalized-alpha (rho_inf in [0, 1], default 0.8), implicit",
          [](const SceneNode& n) { return GeneralizedAlpha::from_yaml(n, false); });
    r.add("central_difference", "central difference, explicit (omega dt <= 2)",
          [](const SceneNode& n) { return std::make_unique<CentralDifference>(n); });
    r.add("rk4", "classical Runge-Kutta 4, explicit (omega dt <= 2.83)",
          [](const SceneNode& n) { return std::make_unique<RungeKutta4>(n); });
    r.add("dopri5", "adaptive Dormand-Prince 5(4), explicit, local error control (rtol, atol, atol_velocity)",
          [](const SceneNode& n) { return std::make_unique<DormandPrince>(n); });
    r.add("exponential_midpoint",
          "exact step of the system frozen at the step's midpoint (load linear), per link; large steps",
          [](const SceneNode& n) { return std::make_unique<ExponentialMidpoint>(n); });
    r.add("modal_exponential",
          "exponential Runge-Kutta in each link's constant modal basis (order 2 or 4), damped or not; large steps",
          [](const SceneNode& n) { return std::make_unique<ModalExponential>(n); });
    return r;
  }();
  return registry;
}

std::unique_ptr<Integrator> make_integrator(const std::optional<SceneNode>& integrator) {
  return integrator ? integrators().make(*integrator) : std::make_unique<Newmark>(0.25, 0.5);
}

}  // namespace flexlink
