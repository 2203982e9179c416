#pragma once
// The report's options: output.report (docs/cli.md) read and checked against the model's links.
#include <vector>

#include "core/Scene.hpp"
#include "model/ElasticModel.hpp"

namespace flexlink {

struct ReportOptions {
  std::vector<std::vector<int>> points;  // per link, 0-based mass points plotted against time
  std::vector<double> instants;          // sorted times of the deflected shapes
  double exaggeration = 0;               // 0: automatic
};

// Reads output.report (docs/cli.md) against the model's links (their output stations).
ReportOptions parse_options(const Scene& scene, const ElasticModel& m);

}  // namespace flexlink
