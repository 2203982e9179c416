#include "analyses/Accuracy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "analyses/FrozenModes.hpp"
#include "core/Error.hpp"
#include "core/SceneReader.hpp"
#include "integrators/IntegratorRegistry.hpp"

namespace flexlink {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The monodromy's scheme for a damped scene: generalized-alpha at rho_inf = 0.8 (docs/analyses.md,
// "Accuracy"). Per revolution of N steps an unresolved mode's multiplier is at most 0.8^N (1e-5 at
// N = 50), where the trapezoidal rule keeps it near 1; a smaller rho_inf damps the resolved modes
// more and converges worse: on the damped seed at 10 rad/s rho(N) at N = 250..8000 has differences
// shrinking by 3.8-4.0 per halving at 0.8, by 2.2-3.6 at 0.5, and is not monotone at 0.
constexpr double kDampedRhoInf = 0.8;
// The first guess of the steps is this many times below the phase-error estimate: peaks usually
// converge faster than that estimate says (the undamped seed's at 5..60 rad/s had estimated errors of
// 1e-8..1e-7 at the full guess), and the refinement grows a guess that is too small at a fraction of
// the cost of starting too high.
constexpr double kGuessDivisor = 4;

IntegratorParams scheme_params(bool damped) {
  if (damped) return GeneralizedAlphaParams{.rho_inf = kDampedRhoInf};
  return NewmarkParams{};
}

}  // namespace

AccuracySpec accuracy_spec(const Scene& scene) {
  AccuracySpec spec;
  const std::optional<SceneNode> node = scene.root.find("accuracy");
  if (!node) return spec;
  auto read_target = [&spec](const SceneNode& n) {
    spec.target = n.positive();
    if (!(spec.target < 0.5) || spec.target < 1e-10)
      n.fail(fmt::format("accuracy {:g} is outside [1e-10, 0.5): a relative error", spec.target));
  };
  if (!node->is_map()) {
    read_target(*node);
    return spec;
  }
  node->allow({"target", "steps_per_revolution"});
  if (auto t = node->find("target")) read_target(*t);
  if (auto s = node->find("steps_per_revolution")) {
    bool word = false;
    try {
      word = s->text() == "auto";
    } catch (const Error&) {
      word = false;
    }
    if (!word) spec.steps_per_revolution = s->integer(2, 100000000L);
  }
  return spec;
}

FloquetScheme floquet_scheme(const Scene& scene) {
  FloquetScheme f;
  f.damped = scene.damping.mass > 0 || scene.damping.stiffness > 0;
  f.order = 2;  // both schemes are second order
  f.consistent = !f.damped;
  f.name = integrators().describe(scheme_params(f.damped));
  return f;
}

std::unique_ptr<Integrator> make_floquet_integrator(const Scene& scene) {
  return integrators().make(scheme_params(floquet_scheme(scene).damped));
}

std::unique_ptr<Integrator> default_integrator(const Scene& scene) {
  if (scene.model.element == "hermite_fe") return integrators().make(GeneralizedAlphaParams{});  // rho_inf 0.8
  return integrators().make(default_integrator_params());
}

PeakTracker::PeakTracker(const ElasticModel& model, std::vector<LinkCycle> links, double theta0, double omega)
    : model_(model), links_(std::move(links)), theta0_(theta0), omega_(omega) {
  for (LinkCycle& l : links_) {
    l.peak_deflection = l.peak_stress = 0;
    l.peak_deflection_point = l.peak_stress_point = 0;
    l.peak_deflection_deg = l.peak_stress_deg = 0;
  }
}

// The largest |p(s)| over s in [0, 1] of the cubic Hermite interpolant with p(0) = f0, p(1) = f1,
// p'(0) = d0, p'(1) = d1 (rates times the step), and where it is.
std::pair<double, double> hermite_peak(double f0, double f1, double d0, double d1) {
  // p(s) = f0 + d0 s + c2 s^2 + c3 s^3
  const double c2 = 3 * (f1 - f0) - 2 * d0 - d1, c3 = 2 * (f0 - f1) + d0 + d1;
  auto p = [&](double x) { return f0 + x * (d0 + x * (c2 + x * c3)); };
  double best = std::abs(f1), at = 1;
  if (std::abs(f0) > best) best = std::abs(f0), at = 0;
  // p'(s) = d0 + 2 c2 s + 3 c3 s^2 = 0
  const double a = 3 * c3, b = 2 * c2, c = d0;
  auto consider = [&](double x) {
    if (x > 0 && x < 1 && std::abs(p(x)) > best) best = std::abs(p(x)), at = x;
  };
  if (std::abs(a) > 1e-14 * (std::abs(b) + std::abs(c))) {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      if (q != 0) consider(c / q);
      consider(q / a);
    }
  } else if (b != 0) {
    consider(-c / b);
  }
  return {best, at};
}

void PeakTracker::take(LinkCycle& l, bool stress, const Field& before, const Field& now, double t0, double t1) {
  const double h = t1 - t0;
  double& peak = stress ? l.peak_stress : l.peak_deflection;
  int& point = stress ? l.peak_stress_point : l.peak_deflection_point;
  double& deg = stress ? l.peak_stress_deg : l.peak_deflection_deg;
  for (Eigen::Index i = 0; i < now.value.size(); ++i) {
    const auto [v, s] = first_ ? std::pair<double, double>{std::abs(now.value[i]), 1.0}
                               : hermite_peak(before.value[i], now.value[i], h * before.rate[i], h * now.rate[i]);
    if (v > peak) peak = v, point = static_cast<int>(i) + 1, deg = crank_deg(theta0_, omega_, t0 + s * h);
  }
}

void PeakTracker::observe(const State& x) {
  if (deflection_.empty()) deflection_.resize(links_.size()), stress_.resize(links_.size());
  for (int k = 0; k < model_.element_count(); ++k) {
    LinkCycle& l = links_[k];
    if (l.rigid) continue;
    const unsigned fields = kDeflection | (l.has_stress ? kStress : 0u);
    Field d, sg;
    model_.local_values(k, x.u, local_);
    model_.element(k).output(local_, fields, station_);
    d.value = station_.deflection;
    if (l.has_stress) sg.value = station_.stress;
    model_.local_values(k, x.v, local_);
    model_.element(k).output(local_, fields, station_);
    d.rate = station_.deflection;
    if (l.has_stress) sg.rate = station_.stress;
    take(l, false, deflection_[k], d, t_, x.t);
    if (l.has_stress) take(l, true, stress_[k], sg, t_, x.t);
    deflection_[k] = std::move(d);
    stress_[k] = std::move(sg);
  }
  first_ = false;
  t_ = x.t;
}

double CycleErrors::worst() const {
  double w = 0;
  auto take = [&w](double e) {
    if (std::isfinite(e)) w = std::max(w, e);
  };
  take(rho_absolute);
  for (double e : deflection) take(e);
  for (double e : stress) take(e);
  return w;
}

namespace {

}  // namespace

Estimate estimate_of(double c4, double c2, double f, int order, double ratio) {
  Estimate e;
  if (!std::isfinite(c2) || !std::isfinite(f)) return e;
  const double d2 = f - c2;
  if (d2 == 0) return {0.0, 0.0};
  double p = order;
  if (std::isfinite(c4)) {
    const double d1 = c2 - c4;
    p = (d1 == 0 || (d1 > 0) != (d2 > 0)) ? 1.0
                                          : std::clamp(ratio == 2 ? std::log2(std::abs(d1 / d2))  // as before the ratio
                                                                  : std::log(std::abs(d1 / d2)) / std::log(ratio),
                                                       1.0, double(order));
  }
  e.error = std::abs(d2) / (std::pow(ratio, p) - 1);
  e.next = e.error / std::pow(ratio, p);
  return e;
}

namespace {

double relative(double error, double value) {
  if (!std::isfinite(error)) return kNaN;
  if (error == 0) return 0;
  return std::abs(value) > 0 ? error / std::abs(value) : kNaN;
}

}  // namespace

CycleErrors richardson(const CycleValues* quarter, const CycleValues& half, const CycleValues& fine, int order) {
  CycleErrors e;
  const bool resonant = fine.state.verdict == Verdict::resonant || half.state.verdict == Verdict::resonant ||
                        (quarter && quarter->state.verdict == Verdict::resonant);
  if (resonant || half.steps * 2 != fine.steps || (quarter && quarter->steps * 2 != half.steps)) {
    e.deflection.assign(fine.links.size(), kNaN);
    e.stress.assign(fine.links.size(), kNaN);
    return e;
  }
  double next = 0;
  auto value = [&](double c4, double c2, double f, bool absolute) {
    const Estimate x = estimate_of(quarter ? c4 : kNaN, c2, f, order);
    const double r = absolute ? x.next : relative(x.next, f);
    if (std::isfinite(r)) next = std::max(next, r);
    return x.error;
  };
  const double rho_error = value(quarter ? quarter->state.rho : kNaN, half.state.rho, fine.state.rho, true);
  e.rho = relative(rho_error, fine.state.rho);
  e.rho_absolute = rho_error;
  for (std::size_t k = 0; k < fine.links.size(); ++k) {
    const LinkCycle& f = fine.links[k];
    const LinkCycle& c = half.links[k];
    const LinkCycle* q = quarter ? &quarter->links[k] : nullptr;
    e.deflection.push_back(f.rigid ? kNaN
                                   : relative(value(q ? q->peak_deflection : kNaN, c.peak_deflection, f.peak_deflection, false),
                                              f.peak_deflection));
    e.stress.push_back(f.rigid || !f.has_stress
                           ? kNaN
                           : relative(value(q ? q->peak_stress : kNaN, c.peak_stress, f.peak_stress, false), f.peak_stress));
  }
  e.predicted_next = next;
  return e;
}

long initial_steps(double omega_matters, double omega, double target) {
  const double w = std::max(omega_matters, omega);
  const double per_revolution = 2 * std::numbers::pi * w / (omega * std::sqrt(12 * target)) / kGuessDivisor;
  const double n = std::clamp(std::ceil(per_revolution), 32.0, 1e8);
  const long steps = static_cast<long>(n);
  return steps + (steps % 8 ? 8 - steps % 8 : 0);
}

FirstFrequencies first_frequencies(const ElasticModel& model) {
  ModesOptions mo;
  mo.count = 1;
  FirstFrequencies f;
  f.lowest = std::numeric_limits<double>::infinity();
  for (const BlockModes& b : frozen_modes(model, mo))
    if (b.omega.size() > 0 && std::isfinite(b.omega[0]) && b.omega[0] > 0)
      f.lowest = std::min(f.lowest, b.omega[0]), f.highest = std::max(f.highest, b.omega[0]);
  if (!std::isfinite(f.lowest)) f.lowest = 0;
  return f;
}

StepChoice choose_and_run(const std::function<CycleValues(long, bool)>& run, long explicit_steps, double target,
                          const FirstFrequencies& first, double omega, int order) {
  StepChoice choice;
  choice.target = target;
  choice.omega_matters = first.lowest;
  choice.omega_highest = first.highest;
  const double omega_matters = first.lowest;
  std::map<long, CycleValues> done;  // unreported cycles by their step count
  auto at = [&](long steps) -> const CycleValues& {
    auto it = done.find(steps);
    if (it == done.end()) it = done.emplace(steps, run(steps, false)).first;
    return it->second;
  };
  // The estimate of the cycle at n from n / 4, n / 2 and n (two levels when n is not a multiple of 4).
  auto errors_at = [&](long n, const CycleValues& fine) {
    if (n % 4 == 0 && n >= 8) return richardson(&at(n / 4), at(n / 2), fine, order);
    if (n % 2 == 0) return richardson(nullptr, at(n / 2), fine, order);
    return CycleErrors{};
  };
  long n = explicit_steps;
  if (n <= 0) {
    choice.automatic = true;
    n = initial_steps(omega_matters, omega, target);
    // The growth stops at 4 times the phase-error estimate's count (kGuessDivisor 4: 16 times the
    // first guess), at least 4096: an undamped scene near a resonance has peaks that move with any
    // change of the discrete frequencies (the damped seed's 100-speed sweep never reaches it; the
    // undamped one went to 41 752 steps at 22.6 rad/s without it). Beyond it the values carry their
    // estimate and a warning.
    const long cap = std::max<long>(4096, 16 * n);
    // The cycle at n / 2 with its estimate (from n / 8 and n / 4) predicts the error at n; n grows
    // until the prediction meets the target.
    for (int refinement = 0; refinement < 6; ++refinement) {
      const CycleErrors e = errors_at(n / 2, at(n / 2));
      const double predicted = e.predicted_next;
      if (at(n / 2).state.verdict == Verdict::resonant || !(predicted > target)) break;
      // Grow by the ratio the order says, with a margin; at least by half.
      const double grow = std::max(1.5, 1.2 * std::sqrt(predicted / target));
      if (n >= cap) break;
      const double next = std::min(std::ceil(static_cast<double>(n) * grow), static_cast<double>(cap));
      n = static_cast<long>(next);
      n += n % 8 ? 8 - n % 8 : 0;
    }
  }
  if (n >= 8 && n % 4 == 0) at(n / 4), at(n / 2);  // before the reported cycle, which is last
  else if (n % 2 == 0) at(n / 2);
  choice.cycle = run(n, true);
  choice.steps = n;
  choice.coarse_steps = n / 2;
  choice.errors = errors_at(n, choice.cycle);
  const double worst = choice.errors.worst();
  if (worst > target)
    choice.warnings.push_back(fmt::format(
        "{} steps per revolution{}: the estimated error of the steady state's rho (absolute) or peaks (relative) is {:.2g}, above "
        "the accuracy target {:.2g} (accuracy: in the scene); {}",
        n, choice.automatic ? " (chosen automatically, after the largest refinement)" : "", worst, target,
        choice.automatic ? "the values carry their estimate" : "use more steps per revolution, or accuracy.steps_per_revolution: auto"));
  // A verdict within its own error of rho = 1 is not decided by the discretisation.
  const double rho = choice.cycle.state.rho;
  if (std::isfinite(choice.errors.rho) && choice.cycle.state.verdict != Verdict::neutral &&
      std::abs(rho - 1) < 3 * choice.errors.rho * rho)
    choice.warnings.push_back(fmt::format(
        "rho = {:.8g} is within three times its estimated error ({:.2g}) of 1: the verdict '{}' is not certain at this step",
        rho, choice.errors.rho, to_string(choice.cycle.state.verdict)));
  // run's steps-per-period check, for a given count (an automatic one is checked by its refinement).
  if (!choice.automatic && first.highest > 0) {
    const double per_period = static_cast<double>(n) * omega / first.highest;
    if (per_period < 10)
      choice.warnings.push_back(fmt::format(
          "{} steps per revolution take {:.3g} steps per period of a link's lowest natural frequency ({:.6g} rad/s), "
          "fewer than 10, so the link's vibration is not resolved and its peaks can be missed; use at least {:.0f} steps "
          "per revolution, or accuracy.steps_per_revolution: auto",
          n, per_period, first.highest, std::ceil(10 * first.highest / omega)));
  }
  return choice;
}

StepChoice accurate_cycle(const Scene& scene, Model& model, const Propagator& propagator, double omega, double theta0,
                          const std::vector<LinkCycle>& links, long explicit_steps, const RecordVisitor& record) {
  const AccuracySpec spec = accuracy_spec(scene);
  const FloquetScheme scheme = floquet_scheme(scene);
  model.system->set_time(0.0);
  const FirstFrequencies first = first_frequencies(*model.system);
  ShootingOptions so;
  so.t0 = 0;
  so.period = 2 * std::numbers::pi / omega;
  auto run = [&](long steps, bool reported) {
    so.steps = steps;
    CycleValues v;
    v.steps = steps;
    PeakTracker peaks(*model.system, links, theta0, omega);
    v.state = shoot(*model.system, propagator, so, [&](long k, const State& x) {
      peaks.observe(x);
      if (reported && record) record(k, steps, x);
    });
    v.links = peaks.links();
    return v;
  };
  return choose_and_run(run, explicit_steps, spec.target, first, omega, scheme.order);
}

void apply_choice(const StepChoice& choice, const Scene& scene, CycleSummary& s) {
  s.steps = choice.steps;
  s.rho_estimated_error = choice.errors.rho;
  s.accuracy_target = choice.target;
  s.steps_automatic = choice.automatic;
  s.refinement_steps = choice.coarse_steps;
  s.floquet_scheme = floquet_scheme(scene).name;
  s.resolved_omega = resolved_frequency(s.period / static_cast<double>(choice.steps));
  s.omega_matters = choice.omega_matters;
  s.omega_highest = choice.omega_highest;
  s.warnings = choice.warnings;
  for (std::size_t k = 0; k < s.links.size(); ++k) {
    if (k < choice.errors.deflection.size()) s.links[k].peak_deflection_estimated_error = choice.errors.deflection[k];
    if (k < choice.errors.stress.size()) s.links[k].peak_stress_estimated_error = choice.errors.stress[k];
  }
}

}  // namespace flexlink
