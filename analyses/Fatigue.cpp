#include "analyses/Fatigue.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "core/Error.hpp"
#include "core/FatigueMaterial.hpp"
#include "fatigue/MeanStress.hpp"
#include "fatigue/Rainflow.hpp"
#include "fatigue/SnCurve.hpp"
#include "output/FatigueReport.hpp"
#include "output/JsonText.hpp"
#include "output/OutputDirectory.hpp"
#include "output/Recorder.hpp"

namespace flexlink {

namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// A JSON number, or null for a value that is not finite (never NaN or Inf in an output).
std::string num(double x) { return std::isfinite(x) ? fmt::format("{}", x == 0 ? 0.0 : x) : "null"; }
// A CSV field: empty for a value that is not finite.
std::string csv(double x) { return std::isfinite(x) ? fmt::format("{}", x == 0 ? 0.0 : x) : ""; }

// What one link is assessed with.
struct LinkMaterial {
  Strengths strengths;
  std::optional<SnCurve> curve;
};

// The fatigue properties of an elastic link, every key the rule needs present: InputError naming
// the first missing one at the material's file:line:col.
LinkMaterial link_material(const Scene& scene, const std::string& link, MeanStressRule rule) {
  const FatigueMaterial f = link_fatigue_material(scene.mechanism, link);
  auto missing = [&](const std::string& what) {
    throw InputError(f.where, fmt::format("link {}: the fatigue analysis needs {} in {}", link, what, f.path));
  };
  LinkMaterial m;
  m.strengths.ultimate = f.ultimate_strength;
  m.strengths.yield = f.yield_strength;
  if (f.endurance_limit > 0) {
    m.strengths.endurance = f.endurance_limit;
  } else if (f.raw_endurance_limit > 0) {
    const MarinFactors k{.surface = f.marin[0], .size = f.marin[1], .load = f.marin[2], .temperature = f.marin[3],
                         .reliability = f.marin[4], .miscellaneous = f.marin[5]};
    m.strengths.endurance = endurance_limit(f.raw_endurance_limit, k);
  } else {
    missing("endurance_limit (Pa, after the Marin factors; or marin: {raw_endurance_limit: Pa, ...})");
  }
  if ((rule == MeanStressRule::goodman || rule == MeanStressRule::gerber) && !(f.ultimate_strength > 0))
    missing(fmt::format("ultimate_strength (Pa) for the {} mean-stress rule", to_string(rule)));
  if (rule == MeanStressRule::soderberg && !(f.yield_strength > 0))
    missing("yield_strength (Pa) for the soderberg mean-stress rule");
  try {
    if (f.basquin_sigma_f > 0) m.curve = SnCurve::basquin(f.basquin_sigma_f, f.basquin_b, m.strengths.endurance);
    else if (!f.sn_table.empty()) m.curve = SnCurve::table(f.sn_table, m.strengths.endurance);
    else missing("an S-N curve: basquin: {sigma_f: Pa, b: exponent} or sn_table: [[cycles, Pa], ...]");
  } catch (const std::invalid_argument& e) {
    throw InputError(f.where, fmt::format("link {}: {}", link, e.what()));
  }
  return m;
}

// steady_cycle's recording for the fatigue analysis: the summary's extremes (RecordRows) and, per
// assessed link, both fibres' stresses at every computed step of the closing revolution.
class FatigueRecording : public CycleRecording {
 public:
  FatigueRecording(MeanStressRule rule, const CycleOptions& options) : rule_(rule), options_(options) {}
  void start(const Scene& scene, const ElasticModel& model) override {
    model_ = &model;
    rows_.emplace(scene, model);
    materials_.assign(model.element_count(), {});
    history_.assign(model.element_count(), {});
    stations_.assign(model.element_count(), {});
    for (int k = 0; k < model.element_count(); ++k) {
      const LinkElement& e = model.element(k);
      if (e.dofs() == 0) continue;
      const unsigned need = kStress | kAxialStress;
      if ((e.output_fields() & need) != need || !(e.stress_per_moment() > 0)) {
        const SceneNode l = scene.mechanism.at("links").at(e.name());
        throw InputError(l.where(), fmt::format("link {}: the fatigue analysis needs the fibre stresses N/A +- M c/I, so the "
                                                "section's area and fibre distance (circle, rectangle, or I with area "
                                                "and fibre_distance)",
                                                e.name()));
      }
      // A stepped link is assessed with the link's material: a segment of another material is not.
      if (const auto segments = scene.mechanism.at("links").at(e.name()).find("segments"))
        for (const SceneNode& segment : segments->items())
          if (segment.has("material"))
            segment.at("material").fail(fmt::format("link {}: the fatigue analysis assesses a link with the fatigue "
                                                    "properties of its own (or the mechanism's) material; a segment "
                                                    "of its own material is not assessed",
                                                    e.name()));
      materials_[k] = link_material(scene, e.name(), rule_);
      stations_[k] = e.stations();
      // Both fibres of every station at steps + 1 instants, allocated once.
      history_[k].reserve(static_cast<std::size_t>(steps_per_revolution(scene, options_) + 1) * 2 *
                          static_cast<std::size_t>(e.station_count()));
    }
  }
  void record(const RigidState&, const Vector&) override {}
  void observe(double t, const Vector& u) override {
    rows_->observe(t, u);
    for (int k = 0; k < model_->element_count(); ++k) {
      if (!materials_[k]) continue;
      model_->local_values(k, u, local_);
      model_->element(k).output(local_, kStress | kAxialStress, station_);
      std::vector<double>& h = history_[k];
      for (Eigen::Index i = 0; i < station_.stress.size(); ++i) {
        h.push_back(fibre_stress(station_, i, true));
        h.push_back(fibre_stress(station_, i, false));
      }
    }
  }
  const std::vector<LinkExtremes>& extremes() const override { return rows_->extremes(); }

  const std::optional<LinkMaterial>& material(int k) const { return materials_[k]; }
  // Link k's history: [step][station][fibre], steps + 1 steps (the last closes the cycle).
  const std::vector<double>& history(int k) const { return history_[k]; }
  const Eigen::VectorXd& stations(int k) const { return stations_[k]; }

 private:
  MeanStressRule rule_;
  CycleOptions options_;
  const ElasticModel* model_ = nullptr;
  std::optional<RecordRows> rows_;
  std::vector<std::optional<LinkMaterial>> materials_;
  std::vector<std::vector<double>> history_;
  std::vector<Eigen::VectorXd> stations_;
  Eigen::VectorXd local_;
  StationOutput station_;
};

bool verdict_has_life(const std::string& verdict) { return verdict == "stable" || verdict == "undamped-neutral"; }

}  // namespace

std::string no_life_reason(const LinkFatigue& l) {
  if (!l.assessed || l.has_life) return "";
  return fmt::format("no fatigue life at this speed: the steady cycle is {} (rho = {:.6g}), so it is not the stress "
                     "the link sees in operation",
                     l.verdict, l.rho);
}

FatigueSummary fatigue_cycle(const Scene& scene, const CycleOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  FatigueSummary f;
  f.mean_stress = fatigue_mean_stress(scene.root);
  const MeanStressRule rule = mean_stress_rule(f.mean_stress);
  FatigueRecording recording(rule, options);
  f.cycle = steady_cycle(scene, options, recording);
  if (f.cycle.verdict == "resonant")
    throw NumericalError(resonance_message(f.cycle.omega) + ", and no fatigue life");
  const long steps = f.cycle.steps;  // the closing sample (step `steps`) repeats step 0
  std::vector<double> series(static_cast<std::size_t>(steps));
  for (std::size_t k = 0; k < f.cycle.links.size(); ++k) {
    const LinkCycle& c = f.cycle.links[k];
    LinkFatigue l;
    l.name = c.name;
    l.verdict = c.verdict;
    l.rho = c.rho;
    const auto& material = recording.material(static_cast<int>(k));
    l.assessed = material.has_value();
    if (l.assessed) {
      l.endurance_limit = material->strengths.endurance;
      l.ultimate_strength = material->strengths.ultimate;
      l.yield_strength = material->strengths.yield;
    }
    l.has_life = l.assessed && verdict_has_life(c.verdict);
    if (!l.has_life) {
      f.links.push_back(l);
      f.critical_history.emplace_back();
      continue;
    }
    const std::vector<double>& h = recording.history(static_cast<int>(k));
    const std::size_t width = h.size() / static_cast<std::size_t>(steps + 1);  // stations x 2
    l.min_safety_factor = kInf;
    l.damage_per_revolution = -1;
    std::size_t critical = 0;
    for (std::size_t j = 0; j < width; ++j) {
      for (long s = 0; s < steps; ++s) series[s] = h[static_cast<std::size_t>(s) * width + j];
      FatiguePoint p;
      p.link = static_cast<int>(k);
      p.point = static_cast<int>(j / 2) + 1;
      p.top = j % 2 == 0;
      p.x = recording.stations(static_cast<int>(k))[static_cast<Eigen::Index>(j / 2)];
      const auto [lo, hi] = std::minmax_element(series.begin(), series.end());
      p.min = *lo;
      p.max = *hi;
      p.range = p.max - p.min;
      p.mean = 0.5 * (p.max + p.min);  // the midrange of the largest cycle (Shigley's sigma_m)
      const std::vector<RainflowCycle> cycles = rainflow_periodic(series);
      p.cycles = static_cast<int>(cycles.size());
      p.safety_factor = kInf;
      for (const RainflowCycle& rc : cycles)
        p.safety_factor = std::min(p.safety_factor, safety_factor(rule, rc.amplitude(), rc.mean(), material->strengths));
      p.damage = miner_damage(cycles, rule, material->strengths, *material->curve);
      p.life = p.damage > 0 ? 1 / p.damage : kInf;
      l.max_abs_stress = std::max({l.max_abs_stress, std::abs(p.max), std::abs(p.min)});
      if (p.safety_factor < l.min_safety_factor || j == 0) {
        l.min_safety_factor = p.safety_factor;
        l.critical_point = p.point;
        l.critical_top = p.top;
        l.critical_mean = p.mean;
        l.critical_range = p.range;
        l.critical_x = p.x;
        critical = j;
      }
      if (p.damage > l.damage_per_revolution) {
        l.damage_per_revolution = p.damage;
        l.life_point = p.point;
        l.life_top = p.top;
      }
      f.points.push_back(p);
    }
    l.life_revolutions = l.damage_per_revolution > 0 ? 1 / l.damage_per_revolution : kInf;
    l.life_hours = l.life_revolutions * f.cycle.period / 3600;
    l.yield_safety_factor = l.yield_strength > 0 && l.max_abs_stress > 0 ? l.yield_strength / l.max_abs_stress
                            : l.yield_strength > 0                       ? kInf
                                                                         : 0;
    std::vector<double> ch(static_cast<std::size_t>(steps) + 1);
    for (long s = 0; s <= steps; ++s) ch[s] = h[static_cast<std::size_t>(s) * width + critical];
    f.critical_history.push_back(std::move(ch));
    f.links.push_back(l);
  }
  f.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

namespace {

void write_fatigue_csv(const fs::path& dir, const FatigueSummary& f, std::size_t& bytes, long& rows) {
  AtomicFile file(dir, "fatigue.csv");
  auto out = std::back_inserter(file.buffer());
  fmt::format_to(out, "link,point,x,fibre,mean,range,max,min,cycles,damage_per_revolution,safety_factor,"
                      "life_revolutions,life_hours\n");
  rows = 0;
  for (const FatiguePoint& p : f.points) {
    fmt::format_to(out, "{},{},{},{},{},{},{},{},{},{},{},{},{}\n", f.links[p.link].name, p.point, csv(p.x),
                   p.top ? "top" : "bottom",
                   csv(p.mean), csv(p.range), csv(p.max), csv(p.min), p.cycles, csv(p.damage), csv(p.safety_factor),
                   csv(p.life), csv(p.life * f.cycle.period / 3600));
    ++rows;
    file.flush_if_large();
  }
  file.commit();
  bytes = file.bytes();
}

void write_summary(const fs::path& dir, const Scene& scene, const FatigueSummary& f, std::size_t csv_bytes,
                   long csv_rows, std::size_t report_bytes) {
  AtomicFile file(dir, "summary.json");
  auto out = std::back_inserter(file.buffer());
  const CycleSummary& s = f.cycle;
  fmt::format_to(out, "{{\n  \"analysis\": \"fatigue\",\n  \"scene\": \"{}\",\n", json_escape(scene.file));
  fmt::format_to(out, "  \"omega\": {},\n  \"rpm\": {},\n  \"period\": {},\n  \"steps_per_revolution\": {},\n",
                 num(s.omega), num(s.omega * 30 / kPi), num(s.period), s.steps);
  fmt::format_to(out, "  \"rho\": {},\n  \"verdict\": \"{}\",\n  \"residual\": {},\n", num(s.rho), s.verdict,
                 num(s.residual));
  fmt::format_to(out, "  \"mean_stress\": \"{}\",\n  \"wall_seconds\": {:.6g},\n  \"links\": {{", f.mean_stress,
                 f.wall_seconds);
  for (std::size_t k = 0; k < f.links.size(); ++k) {
    const LinkFatigue& l = f.links[k];
    fmt::format_to(out, "{}\n    \"{}\": {{", k ? "," : "", json_escape(l.name));
    if (!l.assessed) {
      fmt::format_to(out, "\"assessed\": false}}");
      continue;
    }
    fmt::format_to(out, "\"verdict\": \"{}\", \"rho\": {}, \"endurance_limit\": {}, \"ultimate_strength\": {}, "
                        "\"yield_strength\": {}",
                   l.verdict, num(l.rho), num(l.endurance_limit), num(l.ultimate_strength > 0 ? l.ultimate_strength : NAN),
                   num(l.yield_strength > 0 ? l.yield_strength : NAN));
    if (!l.has_life) {
      fmt::format_to(out, ", \"life\": null, \"no_life\": \"{}\"}}", json_escape(no_life_reason(l)));
      continue;
    }
    fmt::format_to(out,
                   ", \"min_safety_factor\": {}, \"critical_point\": {}, \"critical_fibre\": \"{}\", "
                   "\"critical_x\": {}, \"critical_mean\": {}, \"critical_range\": {}, \"damage_per_revolution\": {}, \"life_point\": {}, "
                   "\"life_fibre\": \"{}\", \"infinite_life\": {}, \"life_revolutions\": {}, \"life_hours\": {}, "
                   "\"max_abs_stress\": {}, \"yield_safety_factor\": {}}}",
                   num(l.min_safety_factor), l.critical_point, l.critical_top ? "top" : "bottom", num(l.critical_x), num(l.critical_mean),
                   num(l.critical_range), num(l.damage_per_revolution), l.life_point, l.life_top ? "top" : "bottom",
                   std::isfinite(l.life_revolutions) ? "false" : "true", num(l.life_revolutions), num(l.life_hours),
                   num(l.max_abs_stress), num(l.yield_strength > 0 ? l.yield_safety_factor : NAN));
  }
  fmt::format_to(out, "\n  }},\n  \"files\": [\n    {{\"name\": \"fatigue.csv\", \"bytes\": {}, \"rows\": {}}}", csv_bytes,
                 csv_rows);
  if (report_bytes > 0) fmt::format_to(out, ",\n    {{\"name\": \"report.html\", \"bytes\": {}}}", report_bytes);
  fmt::format_to(out, "\n  ]\n}}\n");
  file.commit();
}

// The report's data: per link with a life, the critical point's cycle and rainflow count, every
// point's largest cycle, the strengths.
FatigueReport fatigue_report(const Scene& scene, const FatigueSummary& f) {
  FatigueReport r;
  r.scene_name = scene.name;
  r.rule = f.mean_stress;
  const CycleSummary& c = f.cycle;
  r.summary = {{"scene", scene.file},
               {"crank speed", fmt::format("{:.6g} rad/s ({:.6g} rpm), period {:.6g} s", c.omega, c.omega * 30 / kPi, c.period)},
               {"steady state", fmt::format("{} steps per revolution, rho = {:.8g} ({})", c.steps, c.rho, c.verdict)},
               {"mean-stress rule", f.mean_stress}};
  for (std::size_t k = 0; k < f.links.size(); ++k) {
    const LinkFatigue& l = f.links[k];
    if (!l.assessed) continue;
    if (!l.has_life) {
      r.summary.emplace_back(l.name, no_life_reason(l));
      continue;
    }
    FatigueReportLink x;
    x.name = l.name;
    x.headline = fmt::format("safety factor {:.4g} at point {}, {} fibre (x = {:.4g} m); {}; yield safety factor {}",
                             l.min_safety_factor, l.critical_point, l.critical_top ? "top" : "bottom", l.critical_x,
                             std::isfinite(l.life_revolutions)
                                 ? fmt::format("life {:.3g} revolutions ({:.3g} h)", l.life_revolutions, l.life_hours)
                                 : std::string("infinite life"),
                             l.yield_strength > 0 ? fmt::format("{:.4g}", l.yield_safety_factor) : std::string("n/a"));
    r.summary.emplace_back(l.name, x.headline);
    const std::vector<double>& h = f.critical_history[k];
    for (std::size_t s = 0; s < h.size(); ++s) {
      x.crank_deg.push_back(crank_deg(c.theta0, c.omega, c.period * static_cast<double>(s) / static_cast<double>(c.steps)));
      x.stress.push_back(h[s]);
    }
    if (!h.empty())
      for (const RainflowCycle& rc : rainflow_periodic(std::span<const double>(h.data(), h.size() - 1))) {
        x.ranges.push_back(rc.range());
        x.counts.push_back(rc.count);
      }
    for (const FatiguePoint& p : f.points)
      if (p.link == static_cast<int>(k)) x.mean.push_back(p.mean), x.amplitude.push_back(p.range / 2);
    x.critical_mean = l.critical_mean;
    x.critical_amplitude = l.critical_range / 2;
    x.endurance = l.endurance_limit;
    x.ultimate = l.ultimate_strength;
    x.yield = l.yield_strength;
    r.links.push_back(std::move(x));
  }
  return r;
}

}  // namespace

FatigueSummary fatigue_scene(const Scene& scene, const fs::path& out_dir, const CycleOptions& options) {
  OutputDirectory dir(out_dir);
  FatigueSummary f = fatigue_cycle(scene, options);
  std::size_t bytes = 0;
  long rows = 0;
  write_fatigue_csv(dir.staging(), f, bytes, rows);
  std::vector<std::string> names{"fatigue.csv"};
  std::size_t report_bytes = 0;
  if (options.report) {
    report_bytes = write_fatigue_report(dir.staging(), fatigue_report(scene, f));
    names.push_back("report.html");
  }
  write_summary(dir.staging(), scene, f, bytes, rows, report_bytes);
  dir.publish(names, "summary.json");
  return f;
}

namespace {

// "finite", "infinite" or "none" (no life at that speed).
const char* life_kind(const LinkFatigue& l) {
  return !l.has_life ? "none" : std::isfinite(l.life_revolutions) ? "finite" : "infinite";
}

}  // namespace

std::vector<FatigueAtSpeed> fatigue_sweep_scene(const std::string& scene_file, const std::vector<std::string>& overrides,
                                                const fs::path& out_dir, const std::vector<double>& speeds, int jobs,
                                                const CycleOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  OutputDirectory dir(out_dir);  // locked before the first speed
  const Scene first = load_scene(scene_file, overrides);
  constant_speed(first);  // a drive that is not constant_speed is refused before any speed
  auto scene_at = [&](double omega) {
    std::vector<std::string> o = overrides;
    for (std::string& x : at_speed(first, omega)) o.push_back(std::move(x));  // omega or omega_rpm scenes
    return load_scene(scene_file, o);
  };
  const int n = static_cast<int>(speeds.size());
  std::vector<FatigueAtSpeed> results(n);
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex lock;
  auto work = [&] {
    for (int k = next++; k < n; k = next++) {
      try {
        results[k].omega = speeds[k];
        try {
          results[k].result = fatigue_cycle(scene_at(speeds[k]), options);
        } catch (const NumericalError& e) {  // resonance: no cycle at this speed, the others go on
          results[k].error = e.what();
        }
      } catch (...) {
        std::lock_guard<std::mutex> g(lock);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < sweep_jobs(n, jobs); ++j) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);

  // The assessed links, from the first speed with a result.
  std::vector<std::string> links;
  for (const FatigueAtSpeed& r : results)
    if (r.error.empty()) {
      for (const LinkFatigue& l : r.result.links)
        if (l.assessed) links.push_back(l.name);
      break;
    }
  auto link_at = [](const FatigueAtSpeed& r, const std::string& name) -> const LinkFatigue* {
    if (!r.error.empty()) return nullptr;
    for (const LinkFatigue& l : r.result.links)
      if (l.name == name) return &l;
    return nullptr;
  };
  AtomicFile table(dir.staging(), "fatigue_sweep.csv");
  auto out = std::back_inserter(table.buffer());
  fmt::format_to(out, "omega,rpm,verdict");
  for (const std::string& l : links)
    fmt::format_to(out, ",{0}.life,{0}.min_safety_factor,{0}.critical_point,{0}.life_revolutions,{0}.life_hours", l);
  fmt::format_to(out, "\n");
  for (const FatigueAtSpeed& r : results) {
    fmt::format_to(out, "{},{},{}", csv(r.omega), csv(r.omega * 30 / kPi), r.error.empty() ? r.result.cycle.verdict : "resonant");
    for (const std::string& name : links) {
      const LinkFatigue* l = link_at(r, name);
      if (!l) {
        fmt::format_to(out, ",none,,,,");
        continue;
      }
      fmt::format_to(out, ",{},{},{},{},{}", life_kind(*l), l->has_life ? csv(l->min_safety_factor) : "",
                     l->has_life ? std::to_string(l->critical_point) : "", l->has_life ? csv(l->life_revolutions) : "",
                     l->has_life ? csv(l->life_hours) : "");
    }
    fmt::format_to(out, "\n");
  }
  table.commit();
  const std::size_t table_bytes = table.bytes();

  AtomicFile summary(dir.staging(), "summary.json");
  auto js = std::back_inserter(summary.buffer());
  fmt::format_to(js, "{{\n  \"analysis\": \"fatigue_sweep\",\n  \"scene\": \"{}\",\n  \"speeds\": {},\n",
                 json_escape(scene_file), n);
  fmt::format_to(js, "  \"mean_stress\": \"{}\",\n", fatigue_mean_stress(first.root));
  fmt::format_to(js, "  \"wall_seconds\": {:.6g},\n  \"links\": {{",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  for (std::size_t i = 0; i < links.size(); ++i) {
    double sf = kInf, sf_omega = NAN, life = kInf, life_omega = NAN;
    int without = 0;
    for (const FatigueAtSpeed& r : results) {
      const LinkFatigue* l = link_at(r, links[i]);
      if (!l || !l->has_life) {
        ++without;
        continue;
      }
      if (l->min_safety_factor < sf) sf = l->min_safety_factor, sf_omega = r.omega;
      if (l->life_revolutions < life) life = l->life_revolutions, life_omega = r.omega;
    }
    fmt::format_to(js,
                   "{}\n    \"{}\": {{\"min_safety_factor\": {}, \"min_safety_factor_omega\": {}, "
                   "\"shortest_life_revolutions\": {}, \"shortest_life_omega\": {}, \"speeds_without_life\": {}}}",
                   i ? "," : "", json_escape(links[i]), num(sf), num(sf_omega), num(life), num(life_omega), without);
  }
  fmt::format_to(js, "\n  }},\n  \"files\": [\n    {{\"name\": \"fatigue_sweep.csv\", \"bytes\": {}, \"rows\": {}}}\n  ]\n}}\n",
                 table_bytes, n);
  summary.commit();
  dir.publish({"fatigue_sweep.csv"}, "summary.json");
  return results;
}

}  // namespace flexlink
