#pragma once
// The integrators' typed configuration: one plain struct per registered `integrator.type`, with
// the scheme's defaults written here and nowhere else. The scene layer turns an `integrator:` map
// into one of these (integrators/IntegratorParse.cpp); everything below it, and every analysis
// that wants a scheme of its own, builds from these values (integrators().make(params)).
// No YAML here: this header is plain C++.
#include <optional>
#include <string>
#include <variant>

namespace flexlink {

// Newmark's beta-gamma family; the default is the average acceleration (trapezoidal) rule.
struct NewmarkParams {
  static constexpr const char* type = "newmark";
  double beta = 0.25, gamma = 0.5;
};
// The presets of `type: newmark, preset: NAME`: average_acceleration (1/4, 1/2),
// linear_acceleration (1/6, 1/2), fox_goodwin (1/12, 1/2). Empty for any other name.
std::optional<NewmarkParams> newmark_preset(const std::string& name);

struct WilsonThetaParams {
  static constexpr const char* type = "wilson_theta";
  double theta = 1.4;
};

// Hilber-Hughes-Taylor: alpha in [-1/3, 0] (alpha <= 0 dissipates).
struct HhtParams {
  static constexpr const char* type = "hht";
  double alpha = -0.05;
};

// Chung-Hulbert generalized-alpha by its spectral radius at infinity, rho_inf in [0, 1].
struct GeneralizedAlphaParams {
  static constexpr const char* type = "generalized_alpha";
  double rho_inf = 0.8;
};

struct CentralDifferenceParams {
  static constexpr const char* type = "central_difference";
};

struct RungeKutta4Params {
  static constexpr const char* type = "rk4";
};

// Local error control of the adaptive Dormand-Prince pair: displacements to atol (m), velocities to
// atol_velocity (m/s; when not given, 1000 atol), both relative to rtol.
struct DormandPrinceParams {
  static constexpr const char* type = "dopri5";
  double rtol = 1e-6, atol = 1e-9;
  std::optional<double> atol_velocity;
  double velocity_tolerance() const { return atol_velocity ? *atol_velocity : 1e3 * atol; }
};

struct ExponentialMidpointParams {
  static constexpr const char* type = "exponential_midpoint";
};

struct ModalExponentialParams {
  static constexpr const char* type = "modal_exponential";
  int order = 2;  // 2 or 4
};

using IntegratorParams =
    std::variant<NewmarkParams, WilsonThetaParams, HhtParams, GeneralizedAlphaParams, CentralDifferenceParams,
                 RungeKutta4Params, DormandPrinceParams, ExponentialMidpointParams, ModalExponentialParams>;

// The registry key of a parameter set (`integrator.type`).
std::string integrator_type(const IntegratorParams& params);

// A parameter that a scheme refuses: the key it belongs to and the words of the refusal. The scene
// layer reports it at that key's file:line:col, make() as an Error.
struct ParamProblem {
  std::string key, message;
};
std::optional<ParamProblem> problem(const NewmarkParams& p);
std::optional<ParamProblem> problem(const WilsonThetaParams& p);
std::optional<ParamProblem> problem(const HhtParams& p);
std::optional<ParamProblem> problem(const GeneralizedAlphaParams& p);
std::optional<ParamProblem> problem(const CentralDifferenceParams& p);
std::optional<ParamProblem> problem(const RungeKutta4Params& p);
std::optional<ParamProblem> problem(const DormandPrinceParams& p);
std::optional<ParamProblem> problem(const ExponentialMidpointParams& p);
std::optional<ParamProblem> problem(const ModalExponentialParams& p);

// What Integrator::name() of the scheme built from these values says, e.g.
// "newmark(beta=0.25, gamma=0.5)" (summaries and reports print it).
std::string describe(const NewmarkParams& p);
std::string describe(const WilsonThetaParams& p);
std::string describe(const HhtParams& p);
std::string describe(const GeneralizedAlphaParams& p);
std::string describe(const CentralDifferenceParams& p);
std::string describe(const RungeKutta4Params& p);
std::string describe(const DormandPrinceParams& p);
std::string describe(const ExponentialMidpointParams& p);
std::string describe(const ModalExponentialParams& p);

}  // namespace flexlink
