#include "output/FatigueReport.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>

#include "output/Recorder.hpp"
#include "output/ReportAssets.hpp"
#include "output/ReportSvg.hpp"

namespace flexlink {

using namespace svg;

namespace {

// The criterion's failure line in the (sigma_m, sigma_a) plane, MPa: from (0, S_e) down to the
// strength on the mean axis, and flat at S_e for a compressive mean (docs/fatigue.md).
Series failure_line(const std::string& rule, const FatigueReportLink& l, double m_lo) {
  Series s{.name = rule + " line", .x = {}, .y = {}};
  const double se = l.endurance * 1e-6, su = l.ultimate * 1e-6, sy = l.yield * 1e-6;
  if (m_lo < 0) s.x.push_back(m_lo), s.y.push_back(se);
  if (rule == "swt") {  // sqrt((m + a) a) = S_e: a = (-m + sqrt(m^2 + 4 S_e^2)) / 2
    const double hi = std::max(4 * se, 1.0);
    for (int k = 0; k <= 60; ++k) {
      const double m = std::max(m_lo, 0.0) + (hi - std::max(m_lo, 0.0)) * k / 60;
      s.x.push_back(m), s.y.push_back((-m + std::sqrt(m * m + 4 * se * se)) / 2);
    }
    return s;
  }
  const double end = rule == "soderberg" ? sy : su;
  const int n = rule == "gerber" ? 60 : 1;
  for (int k = 0; k <= n; ++k) {
    const double m = end * k / n;
    s.x.push_back(m);
    s.y.push_back(rule == "gerber" ? se * (1 - (m / su) * (m / su)) : se * (1 - m / end));
  }
  return s;
}

}  // namespace

std::size_t write_fatigue_report(const std::filesystem::path& dir, const FatigueReport& r) {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out, fmt::runtime(report_page_head()), escape(r.scene_name + " (fatigue)"));
  for (const auto& [k, v] : r.summary) fmt::format_to(out, "<tr><td>{}</td><td>{}</td></tr>\n", escape(k), escape(v));
  fmt::format_to(out, "</table>\n");
  for (const FatigueReportLink& l : r.links) {
    fmt::format_to(out, "<section id=\"fatigue-{0}\"><h2>{0}</h2>\n<p class=\"note\">{1}</p><div class=\"plots\">\n",
                   escape(l.name), escape(l.headline));
    // The critical point's cycle, in order of crank angle.
    std::vector<std::size_t> idx(l.crank_deg.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t c) { return l.crank_deg[a] < l.crank_deg[c]; });
    Series cycle{.name = "σ at the critical point", .x = {}, .y = {}};
    for (std::size_t i : idx) cycle.x.push_back(l.crank_deg[i]), cycle.y.push_back(l.stress[i] * 1e-6);
    Chart c1;
    c1.cls = "fatigue-cycle";
    c1.title = "Stress of the critical point over the steady cycle";
    c1.xlabel = "crank angle (deg)";
    c1.ylabel = "σ (MPa)";
    c1.lines.push_back(std::move(cycle));
    c1.x_lo = 0, c1.x_hi = 360;
    fmt::format_to(out, "{}\n", svg_chart(c1));
    // Rainflow histogram: cycles per revolution in 20 bins of range, drawn as the histogram's outline.
    const double top = l.ranges.empty() ? 1 : *std::max_element(l.ranges.begin(), l.ranges.end()) * 1e-6;
    const int bins = 20;
    std::vector<double> count(bins, 0.0);
    for (std::size_t i = 0; i < l.ranges.size(); ++i)
      count[std::min(bins - 1, static_cast<int>(l.ranges[i] * 1e-6 / top * bins))] += l.counts[i];
    Series hist{.name = "cycles per revolution", .x = {0}, .y = {0}};
    for (int k = 0; k < bins; ++k) {
      const double lo = top * k / bins, hi = top * (k + 1) / bins;
      hist.x.insert(hist.x.end(), {lo, hi}), hist.y.insert(hist.y.end(), {count[k], count[k]});
    }
    hist.x.push_back(top), hist.y.push_back(0);
    Chart c2;
    c2.cls = "fatigue-rainflow";
    c2.title = "Rainflow histogram of the critical point";
    c2.xlabel = "range (MPa)";
    c2.ylabel = "cycles per revolution";
    c2.lines.push_back(std::move(hist));
    c2.y_lo = 0, c2.y_hi = std::max(1.0, *std::max_element(count.begin(), count.end())) * 1.1;
    fmt::format_to(out, "{}\n", svg_chart(c2));
    // Mean-stress diagram.
    Chart c3;
    c3.cls = "fatigue-goodman";
    c3.title = "Mean-stress diagram: every point's largest cycle";
    c3.xlabel = "mean σm (MPa)";
    c3.ylabel = "amplitude σa (MPa)";
    Series pts{.name = "points (both fibres)", .x = {}, .y = {}};
    double m_lo = 0;
    for (std::size_t i = 0; i < l.mean.size(); ++i) {
      pts.x.push_back(l.mean[i] * 1e-6), pts.y.push_back(l.amplitude[i] * 1e-6);
      m_lo = std::min(m_lo, l.mean[i] * 1e-6);
    }
    c3.dots.push_back(std::move(pts));
    c3.lines.push_back(failure_line(r.rule, l, m_lo < 0 ? 1.2 * m_lo : 0));
    const double cm = l.critical_mean * 1e-6, ca = l.critical_amplitude * 1e-6;
    if (ca > 0 || cm != 0) {
      const double reach = std::max({l.endurance * 1e-6 / std::max(ca, 1e-30), 1.0});
      c3.lines.push_back({.name = "load line of the critical point", .x = {0, cm * std::min(reach, 1e6)},
                          .y = {0, ca * std::min(reach, 1e6)}});
    }
    c3.markers.push_back({.x = cm, .y = ca, .label = "critical"});
    c3.y_lo = 0;
    c3.y_hi = 1.15 * std::max(l.endurance * 1e-6, ca);
    fmt::format_to(out, "{}\n", svg_chart(c3));
    fmt::format_to(out, "</div></section>\n");
  }
  fmt::format_to(out, "</body></html>\n");
  AtomicFile file(dir, "report.html");
  file.buffer().append(b.data(), b.data() + b.size());
  file.commit();
  return file.bytes();
}

}  // namespace flexlink
