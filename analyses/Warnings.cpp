#include "analyses/Warnings.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "analyses/FrozenModes.hpp"
#include "analyses/LowestModes.hpp"
#include "analyses/RoundingGuard.hpp"
#include "core/Error.hpp"
#include "analyses/Simulation.hpp"
#include "mechanisms/Linkage.hpp"

namespace flexlink {

namespace {

// The number at `node.key` when it is a finite number; nothing otherwise (a bad value is the
// loader's business, not a warning's).
std::optional<double> number_at(const SceneNode& node, const std::string& key) {
  if (!node.is_map() || !node.has(key)) return std::nullopt;
  try {
    return node.at(key).number();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::vector<std::string> input_warnings(const Scene& scene) {
  std::vector<std::string> out;
  const SceneNode& m = scene.mechanism;
  std::vector<SceneNode> materials;
  if (auto mat = m.find("material"); mat && mat->is_map()) materials.push_back(*mat);
  std::vector<std::pair<double, std::string>> long_links;  // the longest first
  std::vector<std::string> deep_sections;
  if (auto links = m.find("links"); links && links->is_map())
    for (const std::string& name : links->keys()) {
      const SceneNode l = links->at(name);
      if (!l.is_map()) continue;
      const std::optional<double> L = number_at(l, "length");
      if (L && *L > kMaxPlausibleLength) long_links.emplace_back(*L, fmt::format("the {} is {:g} m long", name, *L));
      if (auto mat = l.find("material"); mat && mat->is_map()) materials.push_back(*mat);
      // The section's depth in the mechanism's plane: a circle's diameter, a rectangle's height, or
      // twice the fibre distance; the link's own section, else the mechanism's.
      std::optional<SceneNode> section = l.find("section");
      if (!section) section = m.find("section");
      if (!L || !section || !section->is_map() || (l.has("rigid") && l.at("rigid").text() == "true"))
        continue;
      std::optional<double> depth;
      if (auto c = section->find("circle")) depth = number_at(*c, "diameter");
      else if (auto r = section->find("rectangle")) depth = number_at(*r, "height");
      if (auto f = number_at(*section, "fibre_distance"); !depth && f) depth = 2 * *f;
      if (depth && *L > 0 && *depth > kMaxDepthFraction * *L)
        deep_sections.push_back(fmt::format("the {}'s section is {:g} m deep on a {:g} m link ({:.3g} % of its length)",
                                            name, *depth, *L, 100 * *depth / *L));
    }
  if (auto g = number_at(m, "ground_length"); g && *g > kMaxPlausibleLength)
    long_links.emplace_back(*g, fmt::format("the ground is {:g} m long", *g));
  if (auto points = m.find("points"); points && points->is_map())
    for (const std::string& name : points->keys()) {
      const SceneNode p = points->at(name);
      if (!p.is_sequence()) continue;
      const std::vector<SceneNode> xy = p.items();
      double far = 0;
      for (const SceneNode& c : xy) try {
          far = std::max(far, std::abs(c.number()));
        } catch (const std::exception&) {
        }
      if (far > kMaxPlausibleLength) long_links.emplace_back(far, fmt::format("point {} is {:g} m from the origin", name, far));
    }
  if (!long_links.empty()) {
    std::stable_sort(long_links.begin(), long_links.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<std::string> parts;
    for (const auto& l : long_links) parts.push_back(l.second);
    out.push_back(fmt::format("{}: lengths are read in metres (is the scene in millimetres?)", fmt::join(parts, ", ")));
  }
  if (!deep_sections.empty())
    out.push_back(fmt::format("{}: beam theory (slender links, depth below {:g} % of the length) does not hold there; "
                              "section sizes are read in metres (a diameter in millimetres?)",
                              fmt::join(deep_sections, ", "), 100 * kMaxDepthFraction));
  for (const SceneNode& mat : materials) {
    if (auto E = number_at(mat, "E"); E && (*E < 1e8 || *E > 1e13))
      out.push_back(fmt::format("{}: E = {:g} Pa is outside [1e8, 1e13] Pa: E is read in pascals (steel: 2.1e11)",
                                mat.where(), *E));
    if (auto rho = number_at(mat, "density"); rho && (*rho < 100 || *rho > 25000))
      out.push_back(fmt::format("{}: density {:g} kg/m^3 is outside [100, 25000]: it is read in kg/m^3 (steel: 7850)",
                                mat.where(), *rho));
  }
  if (scene.integrator && scene.integrator->is_map() && scene.integrator->has("type")) {
    try {
      if (scene.integrator->at("type").text() == "wilson_theta")
        out.push_back("wilson_theta overshoots a stiff mode on the first steps by O((omega dt)^2): its first-step "
                      "deflection and stress can be many times those of the other schemes (docs/integrators.md); "
                      "compare with hht or generalized_alpha");
    } catch (const std::exception&) {
    }
  }
  return out;
}

std::vector<std::string> resolution_warnings(const Scene& scene, Model& model, const std::function<void()>& interrupt) {
  StepResolution r = step_resolution(scene, model, interrupt);
  if (r.text.empty()) return {};
  return {r.text};
}

StepResolution step_resolution(const Scene& scene, Model& model, const std::function<void()>& interrupt) {
  ElasticModel& sys = *model.system;
  const long samples = std::min<long>(scene.steps, 8);
  ModesOptions first;
  first.count = 1;
  // The moment form's blocks are not symmetric: frozen_modes solves them densely up to its dense
  // limit only, and a warning must not make a valid run fail. Above it this check is not made.
  if (!sys.symmetric())
    for (const DiagonalBlock& d : diagonal_blocks(sys.pattern()))
      if (d.size > first.dense_limit) return {};
  std::vector<BlockModes> blocks;  // per block: its largest first frequency over the samples
  std::vector<double> at;          // and where
  for (long k = 0; k <= samples; ++k) {
    // Computed instants only (step n of the run), and one where the linkage cannot be evaluated is
    // left out: the run reports it at its step, with its own message.
    const long n = static_cast<long>(std::llround(static_cast<double>(scene.steps) * static_cast<double>(k) /
                                                  static_cast<double>(samples)));
    const double t = scene.t_end * static_cast<double>(n) / static_cast<double>(scene.steps);
    try {
      sys.set_time(t);
    } catch (const KinematicsError&) {
      continue;
    }
    if (interrupt) interrupt();
    std::vector<BlockModes> now = frozen_modes(sys, first, ModesRun{interrupt, false});
    if (blocks.empty()) blocks = now, at.assign(now.size(), t);
    for (std::size_t b = 0; b < now.size() && b < blocks.size(); ++b)
      if (now[b].omega[0] > blocks[b].omega[0]) blocks[b].omega[0] = now[b].omega[0], at[b] = t;
  }
  // One line for all links the step does not resolve, the worst first; the advice covers them all.
  struct Unresolved {
    std::string names;
    double omega, at, per_period;
  };
  std::vector<Unresolved> found;
  const double dt = scene.dt();
  double omega_needed = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const double omega = blocks[b].omega[0];
    if (!(omega > 0) || !std::isfinite(omega)) continue;  // buckled or out of range: not this warning's business
    const double per_period = 2 * std::numbers::pi / (omega * dt);
    if (per_period >= kMinStepsPerPeriod) continue;
    // The links of the block: one, unless finite-element links share hinges.
    found.push_back({sys.elements_name(blocks[b].block.offset, blocks[b].block.size), omega, at[b], per_period});
    omega_needed = std::max(omega_needed, omega);
  }
  if (found.empty()) return {};
  std::sort(found.begin(), found.end(), [](const Unresolved& a, const Unresolved& b) { return a.per_period < b.per_period; });
  std::vector<std::string> parts;
  for (const Unresolved& u : found)
    parts.push_back(fmt::format("the {}: {:.6g} rad/s ({:.3g} Hz, at t = {:.6g} s), {:.3g} steps", u.names, u.omega,
                                u.omega / (2 * std::numbers::pi), u.at, u.per_period));
  const double needed = std::ceil(kMinStepsPerPeriod * scene.t_end * omega_needed / (2 * std::numbers::pi));
  StepResolution out;
  out.parts = fmt::format("{}", fmt::join(parts, "; "));
  out.needed_steps = needed;
  out.text = fmt::format("dt = {:.6g} s takes fewer than {:g} steps per period of a link's lowest natural frequency, "
                         "so the link's vibration is not resolved and its peaks can be missed ({}){}",
                         dt, kMinStepsPerPeriod, out.parts,
                         needed <= 2e9 ? fmt::format("; use time.steps >= {:.0f}", needed) : std::string());
  return out;
}

std::vector<std::string> forced_warnings(const Scene& scene, Model& model) {
  if (!std::isfinite(model.integrator->stability_limit())) return {};
  const StabilityReport& st = stability_of(scene, model);
  const double stable_dt = st.integrator_omega_dt / st.omega_max;
  if (scene.dt() > stable_dt) return {forced_step_warning(scene, stable_dt)};
  return {};
}

std::vector<std::string> drawing_warnings(const Scene& scene, const Model& model) {
  const auto* lk = dynamic_cast<const Linkage*>(model.mechanism.get());
  if (!lk) return {};
  const std::vector<PointShift> moved = moved_points(lk->kinematics());
  if (moved.empty()) return {};
  const double longest = lk->kinematics().longest_member();
  std::vector<std::string> parts;
  for (const PointShift& p : moved)
    parts.push_back(fmt::format("{} {:.4g} m ({:.3g} % of it; drawn at [{:.6g}, {:.6g}], assembled at [{:.6g}, {:.6g}])",
                                p.name, p.distance, 100 * p.distance / longest, p.drawn.x(), p.drawn.y(),
                                p.assembled.x(), p.assembled.y()));
  std::string where = "mechanism.points";
  try {
    where = scene.mechanism.at("points").at(moved.front().name).where();
  } catch (const std::exception&) {
  }
  return {fmt::format("{}: the linkage assembles at its drawing's crank angle ({:.6g} deg) with point{} moved more than "
                      "5 % of its longest member ({:.6g} m) from the drawing: {}; the link lengths do not fit the "
                      "drawn points, and the linkage may run on another assembly branch than drawn (`flexlink "
                      "assemble` prints the assembled points, ready to paste)",
                      where, lk->kinematics().drawn_drive_angle() * 180 / std::numbers::pi, moved.size() == 1 ? "" : "s",
                      longest, fmt::join(parts, "; "))};
}

const std::vector<std::string>& model_warnings(const Scene& scene, Model& model, const std::function<void()>& interrupt) {
  if (model.warnings) return *model.warnings;
  std::vector<std::string> out = drawing_warnings(scene, model);
  for (std::string& w : forced_warnings(scene, model)) out.push_back(std::move(w));
  model.step_resolution = step_resolution(scene, model, interrupt);
  if (!model.step_resolution->text.empty()) out.push_back(model.step_resolution->text);
  for (std::string& w : rounding_warnings(scene, model, interrupt)) out.push_back(std::move(w));
  model.warnings = std::move(out);
  return *model.warnings;
}

std::string forced_step_warning(const Scene& scene, double stable_dt) {
  return fmt::format("forced past the stable step: dt = {:.6g} s is {:.3g} times the stable step {:.6g} s of the "
                     "scene's integrator; the results may be unstable",
                     scene.t_end / static_cast<double>(scene.steps),
                     scene.t_end / static_cast<double>(scene.steps) / stable_dt, stable_dt);
}

std::vector<std::string> result_warnings(const std::vector<LinkDeflection>& links) {
  std::vector<std::string> out;
  for (const LinkDeflection& l : links)
    if (l.length > 0 && l.max_deflection > kMaxDeflectionFraction * l.length)
      out.push_back(fmt::format("the {}'s deflection {:.3g} m (t = {:.6g} s) is {:.3g} % of its length {:g} m, beyond "
                                "the {:g} % where the model's small-deflection beam theory holds",
                                l.name, l.max_deflection, l.t, 100 * l.max_deflection / l.length, l.length,
                                100 * kMaxDeflectionFraction));
  for (const LinkDeflection& l : links)
    if (l.max_stress > kMaxPlausibleStress)
      out.push_back(fmt::format("the {}'s stress {:.3g} MPa (t = {:.6g} s) passes the strength of any structural "
                                "material (the strongest steels: about 2000 MPa): check the units of E, the sections "
                                "and the masses",
                                l.name, l.max_stress * 1e-6, l.stress_t));
  return out;
}

}  // namespace flexlink
