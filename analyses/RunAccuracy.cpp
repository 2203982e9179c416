#include "analyses/RunAccuracy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "analyses/Accuracy.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/Stability.hpp"
#include "analyses/Warnings.hpp"
#include "core/Error.hpp"
#include "output/Fields.hpp"

namespace flexlink {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// As the steady state's (analyses/Accuracy.cpp): the first guess is this many times below the
// phase-error estimate, and the refinement grows it; the growth stops at 16 times the guess.
constexpr double kGuessDivisor = 4;
constexpr int kMaxRefinements = 6;
constexpr long kMaxSteps = 2000000000L;  // time.steps' upper limit (core/Scene.cpp)

std::string integrator_type(const Scene& scene) {
  if (!scene.integrator || !scene.integrator->is_map() || !scene.integrator->has("type")) return "";
  try {
    return scene.integrator->at("type").text();
  } catch (const std::exception&) {
    return "";
  }
}

double number_or(const Scene& scene, const char* key, double fallback) {
  try {
    return scene.integrator->number(key, fallback);
  } catch (const std::exception&) {
    return fallback;
  }
}

bool conditionally_stable(const Model& model) { return std::isfinite(model.integrator->stability_limit()); }

// The stable step of a conditionally stable scheme (infinity otherwise).
double stable_dt(const Scene& scene, Model& model) {
  if (!conditionally_stable(model)) return std::numeric_limits<double>::infinity();
  const StabilityReport& r = stability_of(scene, model);
  return r.integrator_omega_dt / r.omega_max;
}

long round_up(double n, long multiple) {
  const double c = std::clamp(std::ceil(n), static_cast<double>(multiple), static_cast<double>(kMaxSteps));
  long steps = static_cast<long>(c);
  if (steps % multiple) steps += multiple - steps % multiple;
  return std::min(steps, kMaxSteps - kMaxSteps % multiple);
}

// The scene at another step count (the same span).
Scene at_steps(const Scene& scene, long steps) {
  Scene s = scene;
  s.steps = steps;
  s.dt_ = s.t_end / static_cast<double>(steps);
  return s;
}

// A run without output at `steps`: its peaks; nothing when it breaks down (explosion, toggle).
std::optional<RunPeaks> quiet_run(const Scene& scene, Model& model, long steps, const std::function<void()>& interrupt) {
  const Scene s = at_steps(scene, steps);
  RunPeakTracker tracker(s, *model.system);
  try {
    simulate(s, model, [&](const State& x, const RigidState&) {
      tracker.observe(x);
      if (interrupt) interrupt();
    });
  } catch (const NumericalError&) {
    return std::nullopt;
  } catch (const KinematicsError&) {
    return std::nullopt;
  }
  return tracker.peaks();
}

// One value's estimated error (absolute) and the one predicted at the next refinement, from the
// peaks of up to three runs (q, c coarser; f the finest) and the sampled maximum of f.
struct ValueEstimate {
  double error = kNaN, next = kNaN;
};
ValueEstimate value_estimate(double q, double c, double f, double sampled, int order, double ratio) {
  const Estimate e = estimate_of(q, c, f, order, ratio);
  const double sampling = std::abs(f - sampled);
  return {e.error + sampling, e.next + sampling / std::pow(ratio, order)};
}

double relative(double error, double value) {
  if (!std::isfinite(error)) return kNaN;
  if (error == 0) return 0;
  return value > 0 ? error / value : kNaN;
}

// Per link and field, the relative estimated errors of the run whose peaks are `fine` from the
// coarser `half` (and `quarter`, may be null; `ratio` between levels), and the worst predicted at
// the next refinement. With `of_coarse`, the errors are those of `half` instead (the reported run
// with a finer partner): |f - c| r^p / (r^p - 1) plus its own sampling error.
struct LevelErrors {
  std::vector<std::array<double, 3>> all, settled;  // deflection, moment, stress
  double worst = 0, worst_next = 0;
  std::string worst_name;
  // The worst value's difference grew as the step halved (|f - c| > |c - q|): more steps do not
  // help there (rounding at a very small step, or a peak that moves between instants).
  bool worst_diverges = false;
};
LevelErrors level_errors(const RunPeaks* quarter, const RunPeaks& half, const RunPeaks& fine, int order, double ratio,
                         const std::vector<std::string>& names, bool of_coarse = false) {
  LevelErrors out;
  static const char* kField[3] = {"max |deflection|", "max |moment|", "max |stress|"};
  auto one = [&](const std::vector<PeakSet>* q, const std::vector<PeakSet>& c, const std::vector<PeakSet>& f,
                 std::vector<std::array<double, 3>>& to, const char* part) {
    to.assign(f.size(), {kNaN, kNaN, kNaN});
    for (std::size_t k = 0; k < f.size(); ++k)
      for (int i = 0; i < 3; ++i) {
        const PeakSet& own = of_coarse ? c[k] : f[k];
        if (!(own.sampled[i] > 0)) continue;  // a field the link does not report, or zero
        double error = kNaN, next = kNaN;
        if (of_coarse) {
          const double r = std::pow(ratio, order);
          error = std::abs(f[k].peak[i] - c[k].peak[i]) * r / (r - 1) + std::abs(c[k].peak[i] - c[k].sampled[i]);
        } else {
          const ValueEstimate e = value_estimate(q ? (*q)[k].peak[i] : kNaN, c[k].peak[i], f[k].peak[i], f[k].sampled[i], order, ratio);
          error = e.error, next = e.next;
        }
        to[k][i] = relative(error, own.sampled[i]);
        const double rel_next = relative(next, own.sampled[i]);
        if (std::isfinite(to[k][i]) && to[k][i] > out.worst) {
          out.worst = to[k][i], out.worst_name = fmt::format("the {}'s {}{}", k < names.size() ? names[k] : "link", kField[i], part);
          out.worst_diverges = !of_coarse && q && std::abs(f[k].peak[i] - c[k].peak[i]) > std::abs(c[k].peak[i] - (*q)[k].peak[i]);
        }
        if (std::isfinite(rel_next)) out.worst_next = std::max(out.worst_next, rel_next);
      }
  };
  one(quarter ? &quarter->all : nullptr, half.all, fine.all, out.all, "");
  if (!fine.settled.empty()) one(quarter ? &quarter->settled : nullptr, half.settled, fine.settled, out.settled, " (settled)");
  return out;
}

// The first frozen frequencies at t = 0; none when the eigen solve is refused (the moment form's
// blocks above the dense limit) or fails: the guess then rests on the span alone.
FirstFrequencies first_of(Model& model) {
  try {
    model.system->set_time(0.0);
    return first_frequencies(*model.system);
  } catch (const InputError&) {
    return {};
  } catch (const NumericalError&) {
    return {};
  }
}

std::vector<std::string> link_names(const ElasticModel& model) {
  std::vector<std::string> names;
  for (int k = 0; k < model.element_count(); ++k) names.push_back(model.element(k).name());
  return names;
}

}  // namespace

RunScheme run_scheme(const Scene& scene) {
  RunScheme s;
  const std::string type = integrator_type(scene);
  if (type == "dopri5") s.adaptive = true, s.order = 5;
  else if (type == "rk4") s.order = 4;
  else if (type == "modal_exponential") s.order = static_cast<int>(number_or(scene, "order", 2));
  else if (type == "newmark") s.order = number_or(scene, "gamma", 0.5) > 0.5 ? 1 : 2;
  return s;  // newmark (gamma = 1/2), hht, generalized_alpha, wilson_theta, central_difference, exponential_midpoint: 2
}

RunPeakTracker::RunPeakTracker(const Scene& scene, const ElasticModel& model) : model_(model) {
  const int links = model.element_count();
  fields_.assign(links, 0u);
  last_.resize(links);
  peaks_.all.assign(links, {});
  for (int k = 0; k < links; ++k) {
    const LinkElement& e = model.element(k);
    if (e.dofs() == 0) continue;
    fields_[k] = (e.output_fields() & kDeflection) | (reports_moment(scene.output, e) ? kMoment : 0u) |
                 (reports_stress(scene.output, e) ? kStress : 0u);
  }
  settled_ = scene.output.extremes_after.has_value();
  if (settled_) settled_from_ = *scene.output.extremes_after - 1e-9 * scene.dt(), peaks_.settled.assign(links, {});
}

namespace {
// The largest |value| of the parabola through three equally spaced samples a, b, c when b is the
// largest of the three in modulus and the parabola has its vertex between a and c; |b| otherwise.
double parabola_peak(double a, double b, double c) {
  const double curvature = a - 2 * b + c;
  if (!(std::abs(b) >= std::abs(a) && std::abs(b) >= std::abs(c)) || curvature == 0) return std::abs(b);
  const double s = -(c - a) / (2 * curvature);
  if (!(std::abs(s) <= 1)) return std::abs(b);
  return std::max(std::abs(b), std::abs(b - (c - a) * (c - a) / (8 * curvature)));
}
}  // namespace

void RunPeakTracker::observe(const State& x) {
  static constexpr unsigned kField[3] = {kDeflection, kMoment, kStress};
  const bool settled = settled_ && x.t >= settled_from_;
  // The middle sample of the last three counts as settled when the first of them is.
  const bool settled_before = settled_ && t_ >= settled_from_ && steps_ >= 2 && t_before_ >= settled_from_;
  for (int k = 0; k < model_.element_count(); ++k) {
    const unsigned fields = fields_[k];
    if (!fields) continue;
    model_.local_values(k, x.u, local_);
    model_.element(k).output(local_, fields, station_);
    const Eigen::VectorXd* value[3] = {&station_.deflection, &station_.moment, &station_.stress};
    for (int i = 0; i < 3; ++i) {
      if (!(fields & kField[i])) continue;
      Field& f = last_[k][i];  // value: the sample before the last, rate: the last
      const Eigen::VectorXd& now = *value[i];
      PeakSet& a = peaks_.all[k];
      for (Eigen::Index j = 0; j < now.size(); ++j) {
        const double at_step = std::abs(now[j]);
        a.sampled[i] = std::max(a.sampled[i], at_step);
        a.peak[i] = std::max(a.peak[i], at_step);
        double between = at_step;
        if (steps_ >= 2) {
          between = parabola_peak(f.value[j], f.rate[j], now[j]);
          a.peak[i] = std::max(a.peak[i], between);
        }
        if (settled) {
          PeakSet& st = peaks_.settled[k];
          st.sampled[i] = std::max(st.sampled[i], at_step);
          st.peak[i] = std::max({st.peak[i], at_step, settled_before ? between : 0.0});
        }
      }
      if (steps_ >= 1) f.value = std::move(f.rate);
      f.rate = now;
    }
  }
  ++steps_;
  t_before_ = t_;
  t_ = x.t;
}

void provisional_steps(Scene& scene, Model& model) {
  if (!scene.steps_automatic || scene.steps > 0) return;
  const AccuracySpec spec = accuracy_spec(scene);
  const FirstFrequencies first = first_of(model);
  const double w = std::max(first.highest, 2 * std::numbers::pi / scene.t_end);
  // The step at which the trapezoidal phase error (w dt)^2 / 12 of the highest first frequency is
  // the target, kGuessDivisor times coarser, and at least kMinStepsPerPeriod steps per its period.
  const double per_period = std::max(2 * std::numbers::pi / std::sqrt(12 * spec.target) / kGuessDivisor, kMinStepsPerPeriod);
  double n = scene.t_end * w / (2 * std::numbers::pi) * per_period;
  scene.steps = round_up(std::max(n, 32.0), 8);
  scene.dt_ = scene.t_end / static_cast<double>(scene.steps);
  // A conditionally stable scheme: every level of the refinement (down to an eighth) is stable.
  if (conditionally_stable(model)) {
    const double stable = stable_dt(scene, model);
    if (std::isfinite(stable) && stable > 0) n = std::max(n, 8 * 1.01 * scene.t_end / stable);
    scene.steps = round_up(std::max(n, 32.0), 8);
    scene.dt_ = scene.t_end / static_cast<double>(scene.steps);
    if (model.stability) model.stability->dt = scene.dt();
  }
}

void prepare_run_accuracy(Scene& scene, Model& model, const std::function<void()>& interrupt) {
  auto acc = std::make_shared<RunAccuracy>();
  const AccuracySpec spec = accuracy_spec(scene);
  acc->target = spec.target;
  acc->scheme = run_scheme(scene);
  acc->automatic = scene.steps_automatic;
  acc->omega_first = first_of(model).highest;
  const std::vector<std::string> names = link_names(*model.system);
  auto at = [&](long steps) -> const RunPeaks* {
    auto it = acc->runs.find(steps);
    if (it == acc->runs.end()) {
      std::optional<RunPeaks> p = quiet_run(scene, model, steps, interrupt);
      if (!p) return nullptr;
      it = acc->runs.emplace(steps, std::move(*p)).first;
    }
    return &it->second;
  };
  if (acc->scheme.adaptive) {
    acc->not_estimated = "the scheme chooses its own steps";
    if (scene.steps_automatic)
      scene.root.at("time").fail("time.steps: auto needs a fixed-step integrator: dopri5 chooses its own steps "
                                 "from its rtol and atol; give time.steps (the output steps)");
    model.accuracy = acc;
    return;
  }
  if (scene.steps_automatic) {
    scene.steps = 0;
    provisional_steps(scene, model);
    long n = acc->first_guess = scene.steps;
    const long cap = std::max<long>(4096, 16 * n);
    const int p = acc->scheme.order;
    for (int refinement = 0; refinement < kMaxRefinements && n < cap; ++refinement) {
      const RunPeaks *e = at(n / 8), *q = at(n / 4), *h = at(n / 2);
      if (!e || !q || !h) break;  // a coarse level broke down: n as it is
      const double predicted = level_errors(e, *q, *h, p, 2, names).worst_next;
      if (!(predicted > acc->target)) break;
      const double grow = std::max(1.5, 1.2 * std::pow(predicted / acc->target, 1.0 / p));
      n = round_up(std::min(std::ceil(static_cast<double>(n) * grow), static_cast<double>(cap)), 8);
    }
    scene.steps = n;
    scene.dt_ = scene.t_end / static_cast<double>(n);
    if (model.stability) model.stability->dt = scene.dt();
    at(n / 4), at(n / 2);
  } else {
    // A given count: the estimate from the runs at half and a quarter of the steps (the quarter for
    // the observed order), or from the run at twice them when half would pass a conditionally
    // stable scheme's stable step.
    const long n = scene.steps;
    const long half = n / 2, quarter = n / 4;
    const double stable = stable_dt(scene, model);
    const bool coarse_ok = half >= 1 && scene.t_end / static_cast<double>(half) <= stable;
    if (coarse_ok) {
      if (quarter >= 1 && scene.t_end / static_cast<double>(quarter) <= stable) at(quarter);
      at(half);
    } else if (n <= kMaxSteps / 2) {
      at(2 * n);
    }
  }
  if (acc->runs.empty()) acc->not_estimated = "the coarser run broke down";
  model.accuracy = acc;
}

void apply_run_accuracy(const Scene& scene, const Model& model, const RunPeaks& reported, std::vector<LinkExtremes>& links,
                        std::vector<std::string>& warnings) {
  if (!model.accuracy) return;
  const RunAccuracy& acc = *model.accuracy;
  const long n = scene.steps;
  const std::vector<std::string> names = link_names(*model.system);
  const int p = acc.scheme.order;
  std::optional<LevelErrors> e;
  if (acc.not_estimated.empty() && !acc.scheme.adaptive) {
    auto find = [&](long s) -> const RunPeaks* {
      auto it = acc.runs.find(s);
      return it == acc.runs.end() ? nullptr : &it->second;
    };
    if (const RunPeaks* h = find(n / 2); h && n / 2 >= 1) {
      const RunPeaks* q = n / 4 >= 1 ? find(n / 4) : nullptr;
      e = level_errors(q, *h, reported, p, static_cast<double>(n) / static_cast<double>(n / 2), names);
    } else if (const RunPeaks* f = find(2 * n)) {
      e = level_errors(nullptr, reported, *f, p, 2, names, true);
    }
  }
  for (std::size_t k = 0; k < links.size(); ++k) {
    LinkExtremes& l = links[k];
    if (l.rigid || !e) continue;
    auto put = [&](ExtremeSet& x, const std::array<double, 3>& v) {
      x.max_deflection_estimated_error = v[0];
      if (l.has_moment) x.max_moment_estimated_error = v[1];
      if (l.has_stress) x.max_stress_estimated_error = v[2];
    };
    if (k < e->all.size()) put(l, e->all[k]);
    if (l.has_settled && k < e->settled.size()) put(l.settled, e->settled[k]);
  }
  if (!e || !(e->worst > acc.target)) return;
  // One warning for the step: the estimate's, with the steps-per-period one of analyses/Warnings
  // folded in when that holds too (it is then left out of the list).
  const double needed_estimate = std::ceil(1.2 * static_cast<double>(n) * std::pow(e->worst / acc.target, 1.0 / p));
  std::string resolution;
  double needed = needed_estimate;
  if (model.step_resolution && !model.step_resolution->text.empty()) {
    const StepResolution& r = *model.step_resolution;
    resolution = fmt::format(", and it takes fewer than {:g} steps per period of a link's lowest natural frequency, so "
                             "the link's vibration is not resolved and its peaks can be missed ({})",
                             kMinStepsPerPeriod, r.parts);
    needed = std::max(needed, r.needed_steps);
    warnings.erase(std::remove(warnings.begin(), warnings.end(), r.text), warnings.end());
  }
  // Differences that grow as the step halves, where the step resolves every link's lowest frequency:
  // no count follows from the order (below the resolution the count of the steps-per-period check does).
  const bool unresolved = model.step_resolution && !model.step_resolution->text.empty();
  const std::string advice =
      e->worst_diverges && !unresolved
          ? std::string("the peaks' differences grow as the step halves (not yet in the scheme's asymptotic range: an "
                        "undamped vibration whose peak depends on its phase over the run, or rounding at a very small step), "
                        "so these runs do not say how many steps would meet it; " +
                        std::string(acc.automatic ? "a start-up transient is left out of the peaks by output.extremes_after"
                                                  : "time.steps: auto refines the step"))
      : acc.automatic ? std::string("the values carry their estimate")
                    : (needed <= static_cast<double>(kMaxSteps) ? fmt::format("use time.steps >= {:.0f}, or time.steps: auto", needed)
                                                                 : std::string("use a finer step, or time.steps: auto"));
  warnings.push_back(fmt::format(
      "dt = {:.6g} s ({} steps{}): the estimated error of the peaks is {:.2g} ({}), above the accuracy target {:.2g} "
      "(accuracy: in the scene){}; {}",
      scene.dt(), n, acc.automatic ? ", chosen automatically, after the largest refinement" : "", e->worst, e->worst_name,
      acc.target, resolution, advice));
}

}  // namespace flexlink
