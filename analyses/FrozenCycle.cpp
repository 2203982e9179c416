// `flexlink modes`: the frozen frequencies over a revolution, modes.csv, report and summary.
#include "analyses/CycleParts.hpp"
#include "output/CsvField.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <limits>

#include "analyses/FrozenModes.hpp"
#include "analyses/HighestFrequency.hpp"
#include "analyses/LowestModes.hpp"
#include "core/Error.hpp"
#include "output/AnalysisReport.hpp"
#include "output/OutputDirectory.hpp"
#include "output/Recorder.hpp"

namespace flexlink {

namespace fs = std::filesystem;
using namespace cycle_parts;

// A first frequency that rounding in K alone moves by more than 1 % (analyses/HighestFrequency's
// eigenvalue_resolution; a very fine lumped_fd link: lambda_max / lambda_1 grows like N^4) is
// refused, not written.
void require_resolved(const SecondOrderSystem& sys, const BlockModes& b, const std::string& link) {
  const double lambda1 = b.omega[0] * std::abs(b.omega[0]);
  const double resolution = eigenvalue_resolution(sys, b.block);
  if (!(std::abs(lambda1) >= resolution))
    throw NumericalError(fmt::format(
        "modes: the first frequency of link {} is not resolved in double precision (rounding in K moves it by up "
        "to about {:.3g} rad/s: lambda_max / |lambda_1| is above 4.5e13 with {} DOFs); use fewer mass points",
        link, std::sqrt(resolution / 100), b.block.size));
}

std::vector<int> own_mode_sets(std::size_t links, const std::vector<ModeSet>& sets) {
  std::vector<int> own(links, -1);
  for (std::size_t i = 0; i < sets.size(); ++i)
    if (!sets[i].coupled()) own[sets[i].links.front()] = static_cast<int>(i);
  return own;
}

ModesTable frozen_cycle(Model& model, double omega, const CycleOptions& o, std::vector<ModeSet>& sets) {
  ModesTable table;
  const ElasticModel& m = *model.system;
  const double T = 2 * kPi / omega;
  const double theta0 = model.mechanism->drive().at(0.0).theta;
  ModesOptions mo;
  mo.count = o.modes;
  sets.clear();
  for (int j = 0; j < o.angles; ++j) {
    if (o.between_steps) o.between_steps();  // Ctrl-C between the eigen solves
    const double t = T * j / o.angles;
    model.system->set_time(t);
    table.t.push_back(t);
    table.theta_deg.push_back(crank_deg(theta0, omega, t));
    // The same blocks at every instant; Ctrl-C inside the eigen solves and between the angles.
    const std::vector<BlockModes> blocks = frozen_modes(m, mo, ModesRun{o.between_steps, false});
    if (j == 0)
      for (const BlockModes& b : blocks) {
        ModeSet set{.name = m.elements_name(b.block.offset, b.block.size),
                    .links = m.elements_in(b.block.offset, b.block.size),
                    .omega_min = std::vector<double>(b.omega.size(), std::numeric_limits<double>::infinity()),
                    .omega_max = std::vector<double>(b.omega.size(), -std::numeric_limits<double>::infinity()),
                    .omega_min_estimated_error = {},
                    .omega_max_estimated_error = {}};
        require_resolved(m, b, set.name);
        sets.push_back(std::move(set));
      }
    std::vector<std::vector<double>> row(sets.size());
    for (std::size_t k = 0; k < blocks.size() && k < sets.size(); ++k) {
      const Eigen::VectorXd& w = blocks[k].omega;
      row[k].assign(w.data(), w.data() + std::min<Eigen::Index>(w.size(), sets[k].omega_min.size()));
      for (std::size_t i = 0; i < row[k].size(); ++i) {
        sets[k].omega_min[i] = std::min(sets[k].omega_min[i], row[k][i]);
        sets[k].omega_max[i] = std::max(sets[k].omega_max[i], row[k][i]);
      }
    }
    table.omega.push_back(std::move(row));
  }
  return table;
}

CycleSummary modes_cycle(const Scene& scene, const CycleOptions& o, ModesTable& table) {
  const auto start = std::chrono::steady_clock::now();
  const double omega = constant_speed(scene);
  Model model = build_model(scene);
  CycleSummary s;
  s.omega = omega;
  s.period = 2 * kPi / omega;
  s.steps = o.angles;
  s.theta0 = model.mechanism->drive().at(0.0).theta;
  s.links = link_list(scene, *model.system);
  s.mechanism = model.mechanism->describe();
  s.dofs = model.system->size();
  table = frozen_cycle(model, omega, o, s.modes);
  s.frequencies_not_estimated = estimate_frequencies(scene, o, omega, s.modes);
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

namespace {
std::string estimate_text(const std::vector<double>& e, std::size_t i) {
  return i < e.size() && std::isfinite(e[i]) ? fmt::format("{:.2g}", e[i]) : std::string("n/a");
}
}  // namespace

CycleSummary modes_scene(const Scene& scene, const fs::path& out_dir, const CycleOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  OutputDirectory dir(out_dir);
  ModesTable table;
  CycleSummary s = modes_cycle(scene, o, table);
  OutputSet files(dir);
  {
    AtomicFile f(dir.staging(), "modes.csv");
    auto out = std::back_inserter(f.buffer());
    fmt::format_to(out, "crank_deg,t");
    for (const ModeSet& set : s.modes)
      for (std::size_t i = 0; i < set.omega_min.size(); ++i)
        fmt::format_to(out, ",{}", csv_field(fmt::format("{}.omega{}", set.name, i + 1)));
    fmt::format_to(out, "\n");
    for (std::size_t j = 0; j < table.t.size(); ++j) {
      fmt::format_to(out, "{},{}", csv(table.theta_deg[j]), csv(table.t[j]));
      for (std::size_t k = 0; k < s.modes.size(); ++k)
        for (std::size_t i = 0; i < s.modes[k].omega_min.size(); ++i)
          fmt::format_to(out, ",{}", csv(i < table.omega[j][k].size() ? table.omega[j][k][i] : NAN));
      fmt::format_to(out, "\n");
    }
    f.commit();
    files.add({"modes.csv", f.bytes(), static_cast<long>(table.t.size())});
  }
  if (o.report) {
    ModesReport rep;
    rep.scene_name = scene.name;
    rep.summary = cycle_lines(scene, s);
    rep.summary.emplace_back("frozen instants", std::to_string(o.angles));
    rep.crank_deg = table.theta_deg;
    for (std::size_t k = 0; k < s.modes.size(); ++k) {
      const ModeSet& set = s.modes[k];
      if (set.omega_min.empty()) continue;
      ModesReport::Link rl{.name = set.name, .omega = {}};
      for (std::size_t i = 0; i < set.omega_min.size(); ++i) {
        std::vector<double> w;
        for (std::size_t j = 0; j < table.t.size(); ++j) w.push_back(i < table.omega[j][k].size() ? table.omega[j][k][i] : NAN);
        rl.omega.push_back(std::move(w));
      }
      rep.summary.emplace_back(set.name, fmt::format("omega1 {:.6g} .. {:.6g} rad/s over the revolution{} (est. error {} .. {})",
                                                     set.omega_min[0], set.omega_max[0],
                                                     set.coupled() ? " (the coupled links)" : "",
                                                     estimate_text(set.omega_min_estimated_error, 0),
                                                     estimate_text(set.omega_max_estimated_error, 0)));
      rep.links.push_back(std::move(rl));
    }
    files.add({"report.html", write_modes_report(dir.staging(), rep), -1});
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.files = files.publish(cycle_document(scene.file, s, "modes"));
  return s;
}

}  // namespace flexlink
