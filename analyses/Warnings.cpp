#include "analyses/Warnings.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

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
  double longest = 0;
  std::string longest_name;
  if (auto links = m.find("links"); links && links->is_map())
    for (const std::string& name : links->keys()) {
      const SceneNode l = links->at(name);
      if (!l.is_map()) continue;
      if (auto L = number_at(l, "length"); L && *L > longest) longest = *L, longest_name = name;
      if (auto mat = l.find("material"); mat && mat->is_map()) materials.push_back(*mat);
    }
  if (longest > kMaxPlausibleLength)
    out.push_back(fmt::format("the {} is {:g} m long: lengths are read in metres (is the scene in millimetres?)",
                              longest_name, longest));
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
  return out;
}

}  // namespace flexlink
