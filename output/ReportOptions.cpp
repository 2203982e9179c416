#include "output/ReportOptions.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace flexlink {

ReportOptions parse_options(const Scene& scene, const ElasticModel& m) {
  ReportOptions o;
  std::optional<SceneNode> opts;
  if (auto out = scene.root.find("output")) opts = out->find("report");
  if (opts) opts->allow({"points", "instants", "exaggeration"});
  std::optional<SceneNode> points;
  if (opts) points = opts->find("points");
  if (points) {
    std::vector<std::string> names;
    for (int j = 0; j < m.element_count(); ++j) names.push_back(m.element(j).name());
    for (const auto& key : points->keys())
      if (std::find(names.begin(), names.end(), key) == names.end()) {
        const std::string near = closest_match(key, names);
        points->at(key).fail("no link of that name" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
      }
  }
  for (int k = 0; k < m.element_count(); ++k) {
    const int n = m.element(k).station_count();
    std::vector<int> chosen;
    if (auto c = points ? points->find(m.element(k).name()) : std::nullopt) {
      for (const SceneNode& item : c->items()) chosen.push_back(static_cast<int>(item.integer(1, n)) - 1);
      if (chosen.empty() || chosen.size() > 8) c->fail("give 1 to 8 points per link");
    } else {
      // Default: first, middle and last station (the seed's figures compare such points); none
      // for a link without stations (a rigid link).
      for (int p : {0, (n - 1) / 2, n - 1})
        if (n > 0 && std::find(chosen.begin(), chosen.end(), p) == chosen.end()) chosen.push_back(p);
    }
    o.points.push_back(std::move(chosen));
  }
  const double t_end = scene.t_end;
  o.instants = {0.25 * t_end, 0.5 * t_end, 0.75 * t_end, t_end};
  if (auto in = opts ? opts->find("instants") : std::nullopt) {
    o.instants.clear();
    for (const SceneNode& item : in->items()) {
      const double t = item.non_negative();
      if (t > t_end) item.fail(fmt::format("is after the end of the motion ({} s)", t_end));
      o.instants.push_back(t);
    }
    if (o.instants.empty() || o.instants.size() > 8) in->fail("give 1 to 8 instants");
    std::sort(o.instants.begin(), o.instants.end());
  }
  if (opts) o.exaggeration = opts->positive("exaggeration", 0);
  return o;
}

}  // namespace flexlink
