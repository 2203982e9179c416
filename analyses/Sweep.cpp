// `flexlink sweep`: every speed on its own model, in parallel; sweep.csv, report and summary.
#include "analyses/CycleParts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "analyses/Accuracy.hpp"
#include "analyses/CycleChecks.hpp"
#include "analyses/RoundingGuard.hpp"
#include "output/CsvField.hpp"
#include "core/Error.hpp"
#include "output/AnalysisReport.hpp"
#include "output/OutputDirectory.hpp"
#include "output/Recorder.hpp"

namespace flexlink {

namespace fs = std::filesystem;
using namespace cycle_parts;

CycleSummary cycle_at_speed(const Scene& scene, const CycleOptions& o) {
  const double omega = constant_speed(scene);
  Model model = build_model(scene);
  require_rounding(scene, model, o.between_steps);  // analyses/RoundingGuard
  CycleSummary s;
  s.omega = omega;
  s.period = 2 * kPi / omega;
  s.links = link_list(scene, *model.system);
  s.theta0 = model.mechanism->drive().at(0.0).theta;
  // The steps for the accuracy target (analyses/Accuracy); the peaks are the reported cycle's, by
  // steady's rule (the links' stress as link_list has it, between the steps too).
  const StepChoice choice = accurate_cycle(scene, model, propagator_for(scene, model, o), omega, s.theta0, s.links,
                                           steps_per_revolution(scene, o));
  const SteadyState& st = choice.cycle.state;
  set_peaks(s, choice.cycle.links);
  apply_choice(choice, scene, s);
  fill_floquet(*model.system, st, s);
  // A cycle that does not close is no result: its peaks are left empty, its residual column says why.
  if (st.verdict == Verdict::resonant || !(st.residual <= kMaxClosingResidual)) no_peaks(s);
  frozen_cycle(model, omega, o, s.modes);
  return s;
}

int sweep_jobs(int speeds, int jobs) {
  return std::max(1, std::min(speeds, jobs > 0 ? jobs : static_cast<int>(std::thread::hardware_concurrency())));
}

std::vector<CycleSummary> sweep_cycles(const std::function<Scene(double)>& scene_at, const SweepOptions& o,
                                       const std::function<void(int, int)>& on_done) {
  const int n = static_cast<int>(o.speeds.size());
  std::vector<CycleSummary> results(n);
  const int jobs = sweep_jobs(n, o.jobs);
  std::atomic<int> next{0}, done{0};
  std::mutex report;
  std::exception_ptr failure;
  auto work = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        results[i] = cycle_at_speed(scene_at(o.speeds[i]), o.cycle);
        const int d = ++done;
        std::lock_guard<std::mutex> lock(report);
        if (!failure && on_done) on_done(d, n);
      } catch (...) {
        std::lock_guard<std::mutex> lock(report);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

std::vector<SweepColumn> sweep_columns(const CycleSummary& first) {
  std::vector<SweepColumn> c;
  const std::vector<int> own = own_mode_sets(first.links.size(), first.modes);
  // The closing residual of the cycle (empty at a resonant speed: no cycle was computed).
  c.push_back({"residual", [](const CycleSummary& r) { return r.verdict == "resonant" ? double(NAN) : r.residual; }});
  auto frequencies = [&c, &first](std::size_t set) {
    for (std::size_t i = 0; i < first.modes[set].omega_min.size(); ++i)
      for (const bool lo : {true, false})
        c.push_back({fmt::format("{}.omega{}_{}", first.modes[set].name, i + 1, lo ? "min" : "max"),
                     [set, i, lo](const CycleSummary& r) {
                       if (set >= r.modes.size()) return double(NAN);
                       const std::vector<double>& w = lo ? r.modes[set].omega_min : r.modes[set].omega_max;
                       return i < w.size() ? w[i] : NAN;
                     }});
  };
  for (std::size_t k = 0; k < first.links.size(); ++k) {
    const LinkCycle& l = first.links[k];
    if (l.rigid) continue;
    c.push_back({l.name + ".max_abs_deflection", [k](const CycleSummary& r) { return r.links[k].peak_deflection; }});
    c.push_back({l.name + ".max_abs_deflection_estimated_error",
                 [k](const CycleSummary& r) { return r.links[k].peak_deflection_estimated_error; }});
    c.push_back({l.name + ".deflection_crank_deg", [k](const CycleSummary& r) { return r.links[k].peak_deflection_deg; }});
    if (l.has_stress) {
      c.push_back({l.name + ".max_abs_stress", [k](const CycleSummary& r) { return r.links[k].peak_stress; }});
      c.push_back({l.name + ".max_abs_stress_estimated_error",
                   [k](const CycleSummary& r) { return r.links[k].peak_stress_estimated_error; }});
      c.push_back({l.name + ".stress_crank_deg", [k](const CycleSummary& r) { return r.links[k].peak_stress_deg; }});
    }
    c.push_back({l.name + ".rho", [k](const CycleSummary& r) { return r.links[k].rho; }});
    if (own[k] >= 0) frequencies(own[k]);
  }
  for (std::size_t set = 0; set < first.modes.size(); ++set)
    if (first.modes[set].coupled()) frequencies(set);
  return c;
}

std::vector<CycleSummary> sweep_scene(const std::string& scene_file, const std::vector<std::string>& overrides,
                                      const fs::path& out_dir, const SweepOptions& o,
                                      const std::function<void(int, int)>& on_done) {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(o.speeds.size());
  if (n == 0) throw InputError("--speed", "no speed to sweep");
  const Scene first = load_scene(scene_file, overrides);
  constant_speed(first);  // refuses another drive law before any work
  // Locked before the first speed: a second writer is refused at once, not after the sweep.
  OutputDirectory dir(out_dir);
  const int jobs = sweep_jobs(n, o.jobs);
  const std::vector<CycleSummary> results = sweep_cycles(
      [&](double omega) {
        std::vector<std::string> ov = overrides;
        for (std::string& o : at_speed(first, omega)) ov.push_back(std::move(o));
        return load_scene(scene_file, ov);
      },
      o, on_done);

  OutputSet files(dir);
  const std::vector<LinkCycle>& links = results.front().links;
  {
    AtomicFile f(dir.staging(), "sweep.csv");
    auto out = std::back_inserter(f.buffer());
    const std::vector<SweepColumn> columns = sweep_columns(results.front());
    fmt::format_to(out, "omega,rpm,rho,verdict,rho_estimated_error,steps_per_revolution");
    for (const SweepColumn& c : columns) fmt::format_to(out, ",{}", csv_field(c.name));
    fmt::format_to(out, "\n");
    for (const CycleSummary& r : results) {
      fmt::format_to(out, "{},{},{},{},{},{}", csv(r.omega), csv(rpm_of(r.omega)), csv(r.rho), r.verdict,
                     csv(r.rho_estimated_error), r.steps);
      for (const SweepColumn& c : columns) fmt::format_to(out, ",{}", csv(c.value(r)));
      fmt::format_to(out, "\n");
    }
    f.commit();
    files.add({"sweep.csv", f.bytes(), n});
  }
  const std::vector<CampbellCrossing> crossings = campbell_crossings(results, o.harmonics);
  const std::vector<std::pair<double, double>> zones = unstable_zones(results);
  int unstable = 0, resonant = 0;
  double rho_max = 0, rho_max_at = 0, rho_max_error = NAN;
  // The accuracy over the speeds: the largest estimated errors (NaN-free), the steps' range.
  double worst_rho = 0, worst_peak = 0;
  long steps_min = 0, steps_max = 0;
  for (const CycleSummary& r : results) {
    unstable += r.verdict == "parametrically unstable";
    resonant += r.verdict == "resonant";
    if (r.rho > rho_max) rho_max = r.rho, rho_max_at = r.omega, rho_max_error = r.rho_estimated_error;
    if (std::isfinite(r.rho_estimated_error)) worst_rho = std::max(worst_rho, r.rho_estimated_error);
    for (const LinkCycle& l : r.links)
      for (double e : {l.peak_deflection_estimated_error, l.peak_stress_estimated_error})
        if (std::isfinite(e)) worst_peak = std::max(worst_peak, e);
    steps_min = steps_min ? std::min(steps_min, r.steps) : r.steps;
    steps_max = std::max(steps_max, r.steps);
  }
  if (o.cycle.report) {
    SweepReport rep;
    rep.scene_name = first.name;
    rep.summary = {{"scene", first.file},
                   {"speeds", fmt::format("{} from {:.6g} to {:.6g} rad/s ({:.6g} to {:.6g} rpm)", n, o.speeds.front(),
                                          o.speeds.back(), o.speeds.front() * 30 / kPi, o.speeds.back() * 30 / kPi)},
                   {"stability", fmt::format("{} parametrically unstable, {} resonant; max rho = {:.8g} at {:.6g} rad/s",
                                             unstable, resonant, rho_max, rho_max_at)},
                   {"Campbell", fmt::format("{} crossings of k omega, k = 1..{}", crossings.size(), o.harmonics)},
                   {"accuracy", fmt::format("target {:g}; {}..{} steps per revolution; largest estimated error of rho {:.2g} "
                                            "(relative), of the peaks {:.2g} (sweep.csv has each speed's)",
                                            results.front().accuracy_target, steps_min, steps_max, worst_rho, worst_peak)}};
    for (const CycleSummary& r : results) rep.omega.push_back(r.omega), rep.rho.push_back(r.rho);
    // Shaded half a speed step beyond the unstable speeds, so a single one shows.
    const double half = n > 1 ? 0.5 * (o.speeds.back() - o.speeds.front()) / (n - 1) : 0.5;
    for (const auto& [a, z] : zones)
      rep.unstable_zones.emplace_back(std::max(o.speeds.front(), a - half), std::min(o.speeds.back(), z + half));
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (links[k].rigid) continue;
      SweepReport::Link l{.name = links[k].name, .has_stress = links[k].has_stress, .peak = {}};
      for (const CycleSummary& r : results) l.peak.push_back(l.has_stress ? r.links[k].peak_stress : r.links[k].peak_deflection);
      rep.links.push_back(std::move(l));
    }
    const std::vector<ModeSet>& sets = results.front().modes;
    for (std::size_t k = 0; k < sets.size(); ++k) {
      SweepReport::Campbell c{.name = sets[k].name, .omega_min = {}, .omega_max = {}};
      c.omega_min.resize(sets[k].omega_min.size());
      c.omega_max.resize(sets[k].omega_min.size());
      for (const CycleSummary& r : results)
        for (std::size_t i = 0; i < c.omega_min.size(); ++i) {
          const ModeSet* x = k < r.modes.size() ? &r.modes[k] : nullptr;
          c.omega_min[i].push_back(x && i < x->omega_min.size() ? x->omega_min[i] : NAN);
          c.omega_max[i].push_back(x && i < x->omega_max.size() ? x->omega_max[i] : NAN);
        }
      rep.campbell.push_back(std::move(c));
    }
    rep.harmonics = o.harmonics;
    rep.rpm = o.rpm;
    rep.crossings = crossings;
    files.add({"report.html", write_sweep_report(dir.staging(), rep), -1});
  }
  // summary.json: the speed range, the stability chart's zones, the Campbell crossings and, per
  // link, the worst speed for stress.
  ResultDoc d = ResultDoc::object();
  d["analysis"] = "sweep";
  d["scene"] = first.file;
  d["speeds"] = n;
  d["omega_from"] = o.speeds.front();
  d["omega_to"] = o.speeds.back();
  d["jobs"] = jobs;
  d["unstable_speeds"] = unstable;
  d["resonant_speeds"] = resonant;
  d["rho_max"] = rho_max;
  d["rho_max_omega"] = rho_max_at;
  d["rho_max_estimated_error"] = rho_max_error;
  {
    ResultDoc& a = d["accuracy"] = ResultDoc::object();  // analyses/Accuracy, per speed in sweep.csv
    a["target"] = results.front().accuracy_target;
    a["steps_per_revolution_min"] = steps_min;
    a["steps_per_revolution_max"] = steps_max;
    a["rho_estimated_error_max"] = worst_rho;
    a["peaks_estimated_error_max"] = worst_peak;
  }
  ResultDoc& z = d["unstable_zones"] = ResultDoc::array();
  for (const auto& [from, to] : zones) {
    ResultDoc& e = z.push(ResultDoc::object());
    e["omega_from"] = from;
    e["omega_to"] = to;
  }
  d["harmonics"] = o.harmonics;
  ResultDoc& cr = d["crossings"] = ResultDoc::array();
  for (const CampbellCrossing& c : crossings) {
    ResultDoc& e = cr.push(ResultDoc::object());
    e["link"] = c.link;
    e["mode"] = c.mode;
    e["k"] = c.k;
    e["omega"] = c.omega;
    e["rpm"] = rpm_of(c.omega);
    e["frequency"] = c.frequency;
    e["band_min"] = c.band_min;
    e["band_max"] = c.band_max;
  }
  d["wall_seconds"] =
      std::stod(fmt::format("{:.6g}", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
  ResultDoc& worst = d["links"] = ResultDoc::object();
  for (std::size_t k = 0; k < links.size(); ++k) {
    if (links[k].rigid) continue;
    // NaN (written null) when no speed has a steady peak: every one resonant.
    double peak = NAN, at = NAN, error = NAN;
    for (const CycleSummary& r : results) {
      const double v = links[k].has_stress ? r.links[k].peak_stress : r.links[k].peak_deflection;
      if (std::isfinite(v) && !(v <= peak))
        peak = v, at = r.omega,
        error = links[k].has_stress ? r.links[k].peak_stress_estimated_error : r.links[k].peak_deflection_estimated_error;
    }
    ResultDoc& l = worst[links[k].name] = ResultDoc::object();
    l[links[k].has_stress ? "max_abs_stress" : "max_abs_deflection"] = peak;
    l[links[k].has_stress ? "max_abs_stress_estimated_error" : "max_abs_deflection_estimated_error"] = error;
    l["omega"] = at;
  }
  files.publish(std::move(d));
  return results;
}

}  // namespace flexlink
