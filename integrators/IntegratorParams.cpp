#include "integrators/IntegratorParams.hpp"

#include <fmt/format.h>

#include <cmath>

namespace flexlink {

std::optional<NewmarkParams> newmark_preset(const std::string& name) {
  if (name == "average_acceleration") return NewmarkParams{};
  if (name == "linear_acceleration") return NewmarkParams{.beta = 1.0 / 6, .gamma = 0.5};
  if (name == "fox_goodwin") return NewmarkParams{.beta = 1.0 / 12, .gamma = 0.5};
  return std::nullopt;
}

std::string integrator_type(const IntegratorParams& params) {
  return std::visit([](const auto& p) { return std::string(p.type); }, params);
}

namespace {

// A value that must be a positive finite number (the scene reader's positive() checks the same).
std::optional<ParamProblem> not_positive(const char* key, double value) {
  if (std::isfinite(value) && value > 0) return std::nullopt;
  return ParamProblem{key, fmt::format("{} {:g} must be a positive number", key, value)};
}

}  // namespace

std::optional<ParamProblem> problem(const NewmarkParams& p) {
  if (auto q = not_positive("beta", p.beta)) return q;
  if (auto q = not_positive("gamma", p.gamma)) return q;
  if (p.gamma < 0.5) return ParamProblem{"gamma", "gamma < 1/2 makes Newmark's method unstable"};
  if (p.beta > 0.5) return ParamProblem{"beta", "beta must not exceed 1/2"};
  return std::nullopt;
}

std::optional<ParamProblem> problem(const WilsonThetaParams& p) {
  if (!(p.theta >= (1.0 + std::sqrt(3.0)) / 2))
    return ParamProblem{"theta", fmt::format("theta {:g} < (1 + sqrt 3)/2 = 1.366 makes Wilson's method only "
                                             "conditionally stable; use theta >= 1.37 (1.4 is the usual value)",
                                             p.theta)};
  // Above a few the scheme is all numerical damping (and tau = theta dt leaves the motion); a huge
  // theta (1e300) would overflow a0 = 6 / tau^2 to 0 and tau to infinity.
  constexpr double kMaxTheta = 10;
  if (p.theta > kMaxTheta)
    return ParamProblem{"theta", fmt::format("theta {:g} is out of range: Wilson's theta lies between 1.37 and {:g} "
                                             "(1.4 is the usual value)",
                                             p.theta, kMaxTheta)};
  return std::nullopt;
}

std::optional<ParamProblem> problem(const HhtParams& p) {
  if (!(p.alpha >= -1.0 / 3 - 1e-15 && p.alpha <= 0))
    return ParamProblem{"alpha", fmt::format("HHT alpha {:g} is outside [-1/3, 0] (alpha <= 0 dissipates)", p.alpha)};
  return std::nullopt;
}

std::optional<ParamProblem> problem(const GeneralizedAlphaParams& p) {
  if (!(p.rho_inf >= 0 && p.rho_inf <= 1))
    return ParamProblem{"rho_inf", fmt::format("rho_inf {:g} is outside [0, 1]", p.rho_inf)};
  return std::nullopt;
}

std::optional<ParamProblem> problem(const CentralDifferenceParams&) { return std::nullopt; }
std::optional<ParamProblem> problem(const RungeKutta4Params&) { return std::nullopt; }
std::optional<ParamProblem> problem(const ExponentialMidpointParams&) { return std::nullopt; }

std::optional<ParamProblem> problem(const DormandPrinceParams& p) {
  if (auto q = not_positive("rtol", p.rtol)) return q;
  if (auto q = not_positive("atol", p.atol)) return q;
  if (auto q = not_positive("atol_velocity", p.velocity_tolerance())) return q;
  if (p.rtol < 1e-14) return ParamProblem{"rtol", "rtol below 1e-14 cannot be met in double precision"};
  return std::nullopt;
}

std::optional<ParamProblem> problem(const ModalExponentialParams& p) {
  if (p.order != 2 && p.order != 4) return ParamProblem{"order", "modal_exponential has orders 2 and 4"};
  return std::nullopt;
}

std::string describe(const NewmarkParams& p) { return fmt::format("newmark(beta={:g}, gamma={:g})", p.beta, p.gamma); }
std::string describe(const WilsonThetaParams& p) { return fmt::format("wilson_theta(theta={:g})", p.theta); }
std::string describe(const HhtParams& p) { return fmt::format("hht(alpha={:g})", p.alpha); }
std::string describe(const GeneralizedAlphaParams& p) {
  return fmt::format("generalized_alpha(rho_inf={:g})", p.rho_inf);
}
std::string describe(const CentralDifferenceParams&) { return "central_difference"; }
std::string describe(const RungeKutta4Params&) { return "rk4"; }
std::string describe(const DormandPrinceParams& p) {
  return fmt::format("dopri5(rtol={:g}, atol={:g}, atol_velocity={:g})", p.rtol, p.atol, p.velocity_tolerance());
}
std::string describe(const ExponentialMidpointParams&) { return "exponential_midpoint"; }
std::string describe(const ModalExponentialParams& p) { return fmt::format("modal_exponential(order={})", p.order); }

}  // namespace flexlink
