#pragma once
// report.html of `flexlink fatigue --report` (docs/fatigue.md): per assessed link the critical
// point's stress over the steady cycle, its rainflow histogram, and the mean-stress diagram with
// every point's largest cycle, the criterion's line and the critical point's load line.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "output/AnalysisReport.hpp"

namespace flexlink {

struct FatigueReportLink {
  std::string name, headline;             // the link and its one-line result
  std::vector<double> crank_deg, stress;  // the critical point's cycle (deg in [0, 360), Pa)
  std::vector<double> ranges, counts;     // its rainflow cycles: range (Pa), count
  std::vector<double> mean, amplitude;    // every point's largest cycle: (max + min)/2, (max - min)/2 (Pa)
  double critical_mean = 0, critical_amplitude = 0;  // Pa
  double endurance = 0, ultimate = 0, yield = 0;     // Pa (0: not given)
};

struct FatigueReport {
  std::string scene_name;
  ReportLines summary;
  std::string rule;  // goodman | gerber | soderberg | swt
  std::vector<FatigueReportLink> links;
};

// Writes dir/report.html (an AtomicFile) and returns its size in bytes.
std::size_t write_fatigue_report(const std::filesystem::path& dir, const FatigueReport& report);

}  // namespace flexlink
