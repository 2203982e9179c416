#include "output/AnalysisReport.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <numeric>

#include "output/Recorder.hpp"
#include "output/ReportAssets.hpp"
#include "output/ReportSvg.hpp"

namespace flexlink {

using namespace svg;

namespace {

constexpr double kPi = std::numbers::pi;

// The page up to the end of the summary table (run's head and style sheet, output/ReportAssets).
void open_page(fmt::memory_buffer& b, const std::string& scene_name, const std::string& analysis,
               const ReportLines& summary) {
  auto out = std::back_inserter(b);
  fmt::format_to(out, fmt::runtime(report_page_head()), escape(scene_name + " (" + analysis + ")"));
  for (const auto& [k, v] : summary) fmt::format_to(out, "<tr><td>{}</td><td>{}</td></tr>\n", escape(k), escape(v));
  fmt::format_to(out, "</table>\n");
}

std::size_t close_page(fmt::memory_buffer& b, const std::filesystem::path& dir) {
  fmt::format_to(std::back_inserter(b), "</body></html>\n");
  AtomicFile file(dir, "report.html");
  file.buffer().append(b.data(), b.data() + b.size());
  file.commit();
  return file.bytes();
}

// The samples of a cycle in order of crank angle (the cycle is periodic, so a plot over
// 0..360 degrees is the same revolution started at 0).
std::vector<std::size_t> by_angle(const std::vector<double>& deg) {
  std::vector<std::size_t> idx(deg.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return deg[a] < deg[b]; });
  return idx;
}

std::string fixed(double x, int digits) { return std::isfinite(x) ? fmt::format("{:.{}g}", x, digits) : "n/a"; }

}  // namespace

std::size_t write_steady_report(const std::filesystem::path& dir, const SteadyReport& r) {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  open_page(b, r.scene_name, "steady state", r.summary);
  const char* meaning = r.verdict == "stable" ? "every transient dies out; the steady cycle is what the machine does"
                        : r.verdict == "undamped-neutral"
                            ? "no damping: a transient neither grows nor decays, the run never settles on this cycle"
                        : r.verdict == "parametrically unstable"
                            ? "the periodic stiffness pumps energy into a mode: any disturbance grows like rho^k per revolution"
                            : "a multiplier is 1 to working precision: no periodic steady state exists";
  fmt::format_to(out, "<p class=\"verdict\"><b>Verdict: {}</b> (rho(Phi) = {}): {}.</p>\n", escape(r.verdict),
                 fixed(r.rho, 8), meaning);

  struct Field {
    const char* id;
    const char* heading;
    const char* unit;
    double scale;
    std::vector<double> CycleCurves::*values;
    std::vector<int> CycleCurves::*points;
  };
  const Field fields[] = {
      {"steady-deflection", "Deflection over the steady cycle", "mm", 1e3, &CycleCurves::deflection,
       &CycleCurves::deflection_point},
      {"steady-moment", "Bending moment over the steady cycle", "N m", 1.0, &CycleCurves::moment, &CycleCurves::moment_point},
      {"steady-stress", "Bending stress over the steady cycle", "MPa", 1e-6, &CycleCurves::stress, &CycleCurves::stress_point},
  };
  for (const Field& f : fields) {
    bool any = false;
    for (const CycleCurves& l : r.links) any |= !(l.*f.values).empty();
    if (!any) continue;
    fmt::format_to(out, "<section id=\"{}\"><h2>{}</h2>\n<p class=\"note\">Largest absolute value over the link's "
                        "stations against crank angle; the circle marks the peak of the cycle.</p><div class=\"plots\">\n",
                   f.id, f.heading);
    for (const CycleCurves& l : r.links) {
      const std::vector<double>& v = l.*f.values;
      if (v.empty()) continue;
      // Deflection in mm, µm or nm by its largest value, as run's report (svg::length_unit).
      const bool length = f.values == &CycleCurves::deflection;
      double largest = 0;
      for (double x : v) largest = std::max(largest, std::isfinite(x) ? std::abs(x) : 0.0);
      const LengthUnit lu = length_unit(largest);
      const std::string unit = length ? lu.name : f.unit;
      const double scale = length ? lu.scale : f.scale;
      Chart c;
      c.cls = f.id;
      c.xlabel = "crank angle (deg)";
      c.ylabel = fmt::format("max |{}| ({})", length ? "v" : f.unit == std::string("MPa") ? "σ" : "M", unit);
      Series s{.name = "max over stations", .x = {}, .y = {}};
      std::size_t peak = 0;
      for (std::size_t i = 0; i < v.size(); ++i)
        if (v[i] > v[peak]) peak = i;
      for (std::size_t i : by_angle(l.crank_deg)) s.x.push_back(l.crank_deg[i]), s.y.push_back(v[i] * scale);
      c.lines.push_back(std::move(s));
      const int point = (l.*f.points).size() > peak ? (l.*f.points)[peak] : 0;
      c.markers.push_back({.x = l.crank_deg[peak], .y = v[peak] * scale,
                           .label = fmt::format("{} {} at {:.1f}°, point {}", fixed(v[peak] * scale, 4), unit,
                                                l.crank_deg[peak], point)});
      c.title = fmt::format("{}: peak {} {} at {:.1f}° (point {})", l.name, fixed(v[peak] * scale, 4), unit,
                            l.crank_deg[peak], point);
      c.x_lo = 0, c.x_hi = 360;
      b.append(svg_chart(c));
    }
    fmt::format_to(out, "</div></section>\n");
  }

  // Floquet multipliers in the complex plane.
  fmt::format_to(out, "<section id=\"floquet\"><h2>Floquet multipliers</h2>\n<p class=\"note\">Eigenvalues of the "
                      "one-revolution map Φ per block; a transient decays like |λ|<sup>k</sup> after k revolutions, so "
                      "every multiplier inside the unit circle means the cycle is reached.{}</p>\n",
                 std::any_of(r.blocks.begin(), r.blocks.end(), [](const MultiplierSet& m) { return m.ritz; })
                     ? " A block solved matrix-free shows the Ritz values of its Krylov space (the multipliers the load "
                       "excites, the least damped among them)."
                     : "");
  {
    Chart c;
    c.cls = "floquet";
    c.title = fmt::format("multipliers, ρ(Φ) = {}", fixed(r.rho, 8));
    c.xlabel = "Re λ";
    c.ylabel = "Im λ";
    double R = 1.1;
    for (const MultiplierSet& m : r.blocks) {
      Series s{.name = m.name + (m.ritz ? " (Ritz)" : ""), .x = {}, .y = {}};
      for (const auto& z : m.multipliers) {
        s.x.push_back(z.real()), s.y.push_back(z.imag());
        if (std::isfinite(std::abs(z))) R = std::max(R, 1.1 * std::abs(z));
      }
      c.dots.push_back(std::move(s));
    }
    Series circle{.name = "", .x = {}, .y = {}};
    for (int i = 0; i <= 180; ++i) circle.x.push_back(std::cos(2 * kPi * i / 180)), circle.y.push_back(std::sin(2 * kPi * i / 180));
    c.guides.push_back(std::move(circle));
    c.guide_name = "unit circle |λ| = 1";
    c.x_lo = c.y_lo = -R, c.x_hi = c.y_hi = R;
    c.height = 420, c.width = 420 - 76 + 242;  // plot area square: equal scales on both axes
    b.append(svg_chart(c));
    fmt::format_to(out, "<table class=\"blocks\"><tr><th>block</th><th>ρ</th><th>verdict</th><th>multipliers</th></tr>\n");
    for (const MultiplierSet& m : r.blocks)
      fmt::format_to(out, "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}{}</td></tr>\n", escape(m.name), fixed(m.rho, 8),
                     escape(m.verdict), m.multipliers.size(), m.ritz ? " Ritz values" : "");
    fmt::format_to(out, "</table></section>\n");
  }
  return close_page(b, dir);
}

std::size_t write_modes_report(const std::filesystem::path& dir, const ModesReport& r) {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  open_page(b, r.scene_name, "frozen frequencies", r.summary);
  fmt::format_to(out, "<section id=\"modes\"><h2>Natural frequencies against crank angle</h2>\n<p class=\"note\">The "
                      "elastic system frozen in its configuration at each crank angle (K(t) x = λ M(t) x, ω = √λ).</p>"
                      "<div class=\"plots\">\n");
  const std::vector<std::size_t> order = by_angle(r.crank_deg);
  for (const ModesReport::Link& l : r.links) {
    Chart c;
    c.cls = "modes";
    c.title = l.name + ": natural frequencies";
    c.xlabel = "crank angle (deg)";
    c.ylabel = "ω (rad/s)";
    for (std::size_t m = 0; m < l.omega.size(); ++m) {
      Series s{.name = fmt::format("mode {}", m + 1), .x = {}, .y = {}};
      for (std::size_t i : order) s.x.push_back(r.crank_deg[i]), s.y.push_back(i < l.omega[m].size() ? l.omega[m][i] : NAN);
      c.lines.push_back(std::move(s));
    }
    c.x_lo = 0, c.x_hi = 360;
    b.append(svg_chart(c));
  }
  fmt::format_to(out, "</div></section>\n");
  return close_page(b, dir);
}

std::size_t write_sweep_report(const std::filesystem::path& dir, const SweepReport& r) {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  open_page(b, r.scene_name, "speed sweep", r.summary);
  const double lo = r.omega.empty() ? 0 : r.omega.front(), hi = r.omega.empty() ? 1 : r.omega.back();
  // The speed axes: rpm when the speeds were given in rpm, else rad/s (frequencies stay in rad/s).
  const double per = r.rpm ? 30 / kPi : 1.0;
  const char* speed_label = r.rpm ? "crank speed (rpm)" : "crank speed (rad/s)";
  std::vector<double> speed;
  for (double w : r.omega) speed.push_back(w * per);
  std::vector<std::pair<double, double>> zones;
  for (const auto& [a, z] : r.unstable_zones) zones.emplace_back(a * per, z * per);

  // Peak stress against speed.
  {
    const bool stress = std::any_of(r.links.begin(), r.links.end(), [](const SweepReport::Link& l) { return l.has_stress; });
    fmt::format_to(out, "<section id=\"sweep-peak\"><h2>Peak {} of the steady cycle against speed</h2><div class=\"plots\">\n",
                   stress ? "stress" : "deflection");
    Chart c;
    c.cls = "sweep-peak";
    c.title = stress ? "max |σ| over the cycle" : "max |v| over the cycle";
    c.xlabel = speed_label;
    double largest = 0;  // deflection in mm, µm or nm by its largest value, as run's report
    for (const SweepReport::Link& l : r.links)
      for (double p : l.peak) largest = std::max(largest, std::isfinite(p) && l.has_stress == stress ? std::abs(p) : 0.0);
    const LengthUnit lu = length_unit(largest);
    c.ylabel = stress ? std::string("max |σ| (MPa)") : std::string("max |v| (") + lu.name + ")";
    for (const SweepReport::Link& l : r.links) {
      if (l.has_stress != stress) continue;
      Series s{.name = l.name, .x = speed, .y = {}};
      for (double p : l.peak) s.y.push_back(p * (stress ? 1e-6 : lu.scale));
      c.lines.push_back(std::move(s));
    }
    c.zones = zones;
    c.zone_name = "not stable";
    b.append(svg_chart(c));
    fmt::format_to(out, "</div></section>\n");
  }

  // Stability chart.
  {
    fmt::format_to(out, "<section id=\"stability\"><h2>Stability chart</h2>\n<p class=\"note\">Spectral radius of the "
                        "one-revolution map against speed: above 1 a disturbance grows like ρ<sup>k</sup> per revolution "
                        "(parametric instability); shaded: speeds whose verdict is not stable.</p><div class=\"plots\">\n");
    Chart c;
    c.cls = "stability";
    c.title = "ρ(Φ) against speed";
    c.xlabel = speed_label;
    c.ylabel = "ρ(Φ)";
    c.lines.push_back({.name = "ρ(Φ)", .x = speed, .y = r.rho});
    c.hlines.push_back({1.0, "ρ = 1"});
    c.zones = zones;
    c.zone_name = "not stable";
    b.append(svg_chart(c));
    fmt::format_to(out, "</div></section>\n");
  }

  // Campbell diagrams.
  fmt::format_to(out, "<section id=\"campbell\"><h2>Campbell diagram</h2>\n<p class=\"note\">Each natural frequency's "
                      "band (min..max over the revolution) against speed and the crank harmonics k ω, k = 1..{} (a link "
                      "whose first band lies above them gets more, up to its band); a circle marks where a harmonic "
                      "k ≤ {} meets a band's middle, labelled k·mode.</p><div class=\"plots\">\n",
                 r.harmonics, r.harmonics);
  for (const SweepReport::Campbell& l : r.campbell) {
    Chart c;
    c.cls = "campbell";
    c.title = l.name + ": Campbell diagram";
    c.xlabel = speed_label;
    c.ylabel = "frequency (rad/s)";
    c.height = 420;
    // Up to the highest harmonic K omega at the top speed, or the first mode's band when that is
    // higher: a band above K omega cannot be crossed and is left out of the picture.
    double top = r.harmonics * hi;
    const double harmonic_top = top;
    for (std::size_t m = 0; m < l.omega_min.size(); ++m) {
      c.bands.push_back({.name = fmt::format("mode {}", m + 1), .x = speed, .lo = l.omega_min[m], .hi = l.omega_max[m]});
      if (m == 0)
        for (double w : l.omega_max[m])
          if (std::isfinite(w)) top = std::max(top, w);
    }
    top = std::max(1.0, 1.1 * top);
    double bottom = 0;
    for (const auto& band : l.omega_min)
      for (double w : band)
        if (std::isfinite(w)) bottom = std::min(bottom, w * 1.1);
    // The harmonics reach the plotted bands: a stiff link's first band far above K omega would
    // otherwise leave them a fan at the bottom. Beyond K (where crossings are counted) every
    // `every`-th harmonic up to the top of the plot at the lowest speed, at most about 60 lines.
    const bool band_above = top > std::max(1.0, 1.1 * harmonic_top);  // the first band is above K omega at the top speed
    const int reach = band_above && lo > 0 ? static_cast<int>(std::min(1e6, std::ceil(top / lo))) : r.harmonics;
    const int k_max = std::max(r.harmonics, reach);
    const int every = std::max(1, (k_max - r.harmonics + 59) / 60);
    for (int k = 1; k <= k_max; k += k < r.harmonics ? 1 : every)
      c.guides.push_back({.name = fmt::format("{}ω", k), .x = {lo * per, hi * per}, .y = {k * lo, k * hi}});
    c.guide_name = every == 1 ? fmt::format("k ω, k = 1..{}", k_max)
                              : fmt::format("k ω, k = 1..{}, {}, {}, .., {}", r.harmonics, r.harmonics + every,
                                            r.harmonics + 2 * every, r.harmonics + (k_max - r.harmonics) / every * every);
    for (const CampbellCrossing& x : r.crossings)
      if (x.link == l.name)
        c.markers.push_back({.x = x.omega * per, .y = x.frequency, .label = fmt::format("{}·{}", x.k, x.mode)});
    c.x_lo = lo * per, c.x_hi = (hi > lo ? hi : lo + 1) * per;
    c.y_lo = bottom, c.y_hi = top > bottom ? top : bottom + 1;
    b.append(svg_chart(c));
  }
  fmt::format_to(out, "</div>\n<table class=\"crossings\"><tr><th>link</th><th>mode</th><th>k</th><th>speed (rad/s)</th>"
                      "<th>speed (rpm)</th><th>k ω (rad/s)</th><th>band min..max (rad/s)</th></tr>\n");
  for (const CampbellCrossing& x : r.crossings)
    fmt::format_to(out, "<tr class=\"crossing\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                        "<td>{}..{}</td></tr>\n",
                   escape(x.link), x.mode, x.k, fixed(x.omega, 6), fixed(x.omega * 30 / kPi, 6), fixed(x.frequency, 6),
                   fixed(x.band_min, 6), fixed(x.band_max, 6));
  fmt::format_to(out, "</table>\n<p class=\"note\">{} crossing{} in the swept range.</p></section>\n", r.crossings.size(),
                 r.crossings.size() == 1 ? "" : "s");
  return close_page(b, dir);
}

}  // namespace flexlink
