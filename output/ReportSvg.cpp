#include "output/ReportSvg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace flexlink::svg {

const char* const kPalette[10] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                    "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Largest of 1, 2, 5 times a power of ten not above x (x > 0).
double nice_floor(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= x) return m * p;
  return p;
}

// Tick step close to range/5 from 1, 2, 5 times a power of ten.
double nice_step(double range) {
  const double raw = range / 5;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

// The grid lines and tick labels of a plot area (left, top, pw x ph) showing [x0, x1] x [y0, y1].
template <class Out>
void grid_and_ticks(Out out, double x0, double x1, double y0, double y1, double left, double top, double pw, double ph) {
  auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto Y = [&](double y) { return top + (y1 - y) / (y1 - y0) * ph; };
  const double xs = nice_step(x1 - x0), ys = nice_step(y1 - y0);
  for (double t = std::ceil(x0 / xs) * xs; t <= x1 + 1e-9 * xs; t += xs) {
    const double v = std::abs(t) < 1e-9 * xs ? 0.0 : t;
    fmt::format_to(out, "<line x1=\"{0:.2f}\" y1=\"{1}\" x2=\"{0:.2f}\" y2=\"{2}\" class=\"grid\"/>"
                        "<text x=\"{0:.2f}\" y=\"{3}\" class=\"tick\" text-anchor=\"middle\">{4:.4g}</text>\n",
                   X(v), top, top + ph, top + ph + 16, v);
  }
  for (double t = std::ceil(y0 / ys) * ys; t <= y1 + 1e-9 * ys; t += ys) {
    const double v = std::abs(t) < 1e-9 * ys ? 0.0 : t;
    fmt::format_to(out, "<line x1=\"{1}\" y1=\"{0:.2f}\" x2=\"{2}\" y2=\"{0:.2f}\" class=\"grid\"/>"
                        "<text x=\"{3}\" y=\"{0:.2f}\" class=\"tick\" text-anchor=\"end\" dy=\"4\">{4:.4g}</text>\n",
                   Y(v), left, left + pw, left - 6, v);
  }
}


// One line plot as inline SVG, with axes, ticks, labels and a legend.
std::string svg_plot(const std::string& cls, const std::string& title, const std::string& xlabel,
                     const std::string& ylabel, const std::vector<Series>& series) {
  constexpr double W = 640, H = 300, left = 72, right = 150, top = 30, bottom = 46;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;  // never drawn (see below)
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = -1, y1 = 1;
  if (x1 - x0 <= 0) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 <= std::max(std::abs(y0), std::abs(y1)) * 1e-12) {
    const double pad = std::max(std::abs(y0) * 0.1, 1e-30);
    y0 -= pad, y1 += pad;
    if (y0 == y1) y0 = -1, y1 = 1;
  }
  const double yr = y1 - y0;
  y0 -= 0.05 * yr, y1 += 0.05 * yr;
  const double pw = W - left - right, ph = H - top - bottom;
  auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto Y = [&](double y) { return top + (y1 - y) / (y1 - y0) * ph; };
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "<svg class=\"plot {}\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {} {}\" "
                 "width=\"{}\" height=\"{}\" role=\"img\">\n<title>{}</title>\n",
                 cls, W, H, W, H, escape(title));
  fmt::format_to(out, "<text x=\"{}\" y=\"18\" class=\"title\">{}</text>\n", left, escape(title));
  fmt::format_to(out, "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" class=\"frame\"/>\n", left, top, pw, ph);
  grid_and_ticks(out, x0, x1, y0, y1, left, top, pw, ph);
  if (y0 < 0 && y1 > 0)
    fmt::format_to(out, "<line x1=\"{}\" y1=\"{:.2f}\" x2=\"{}\" y2=\"{:.2f}\" class=\"zero\"/>\n", left, Y(0),
                   left + pw, Y(0));
  fmt::format_to(out, "<text x=\"{}\" y=\"{}\" class=\"label\" text-anchor=\"middle\">{}</text>\n",
                 left + pw / 2, H - 8, escape(xlabel));
  fmt::format_to(out,
                 "<text transform=\"translate(16 {}) rotate(-90)\" class=\"label\" "
                 "text-anchor=\"middle\">{}</text>\n",
                 top + ph / 2, escape(ylabel));
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const char* color = kPalette[k % std::size(kPalette)];
    fmt::format_to(out, "<polyline class=\"series\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" points=\"",
                   color);
    // A non-finite sample (the run stops before one reaches the report; this is the last guard)
    // is left out rather than written as "nan" into the SVG.
    for (std::size_t i = 0, drawn = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      fmt::format_to(out, "{}{:.2f},{:.2f}", drawn++ ? " " : "", X(s.x[i]), Y(s.y[i]));
    }
    fmt::format_to(out, "\"/>\n");
    if (s.x.size() <= 40)
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          fmt::format_to(out, "<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"2.2\" fill=\"{}\"/>", X(s.x[i]), Y(s.y[i]),
                       color);
    const double ly = top + 10 + 18.0 * static_cast<double>(k);
    fmt::format_to(out,
                   "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"2\"/>"
                   "<text x=\"{4}\" y=\"{1}\" dy=\"4\" class=\"legend\">{5}</text>\n",
                   left + pw + 10, ly, left + pw + 30, color, left + pw + 36, escape(s.name));
  }
  fmt::format_to(out, "</svg>\n");
  return fmt::to_string(b);
}

LengthUnit length_unit(double max_abs) {
  if (!(max_abs > 0) || !std::isfinite(max_abs) || max_abs >= 1e-3) return {1e3, "mm"};
  if (max_abs >= 1e-6) return {1e6, "µm"};
  return {1e9, "nm"};
}

// Evenly spaced indices 0..n-1, at most `max` of them, always including the first and last.
std::vector<int> sample(int n, int max) {
  std::vector<int> idx;
  if (n <= max) {
    for (int i = 0; i < n; ++i) idx.push_back(i);
    return idx;
  }
  for (int k = 0; k < max; ++k)
    idx.push_back(static_cast<int>(std::lround(static_cast<double>(k) * (n - 1) / (max - 1))));
  return idx;
}


namespace {

// The per-plot clip path id: unique within a page as long as titles differ (a counter would be
// global mutable state).
std::string clip_id(const Chart& c) {
  std::size_t h = std::hash<std::string>{}(c.cls + "|" + c.title);
  return fmt::format("clip{:x}", h);
}

}  // namespace

std::string svg_chart(const Chart& c) {
  const double W = c.width, H = c.height, left = 72, right = 170, top = 30, bottom = 46;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto take = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (const auto* group : {&c.lines, &c.dots})
    for (const Series& s : *group)
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) take(s.x[i], s.y[i]);
  for (const Band& b : c.bands)
    for (std::size_t i = 0; i < b.x.size(); ++i) take(b.x[i], b.lo[i]), take(b.x[i], b.hi[i]);
  for (const Marker& m : c.markers) take(m.x, m.y);
  for (const auto& [v, name] : c.hlines)
    if (std::isfinite(x0)) take(x0, v);
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = -1, y1 = 1;
  if (x1 - x0 <= 0) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 <= std::max(std::abs(y0), std::abs(y1)) * 1e-12) {
    const double pad = std::max(std::abs(y0) * 0.1, 1e-30);
    y0 -= pad, y1 += pad;
  }
  const double yr = y1 - y0;
  y0 -= 0.05 * yr, y1 += 0.05 * yr;
  if (c.x_lo < c.x_hi) x0 = c.x_lo, x1 = c.x_hi;
  if (c.y_lo < c.y_hi) y0 = c.y_lo, y1 = c.y_hi;
  const double pw = W - left - right, ph = H - top - bottom;
  auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto Y = [&](double y) { return top + (y1 - y) / (y1 - y0) * ph; };
  const std::string clip = clip_id(c);
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "<svg class=\"plot {}\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {} {}\" "
                 "width=\"{}\" height=\"{}\" role=\"img\">\n<title>{}</title>\n",
                 c.cls, W, H, W, H, escape(c.title));
  fmt::format_to(out, "<defs><clipPath id=\"{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n",
                 clip, left, top, pw, ph);
  fmt::format_to(out, "<text x=\"{}\" y=\"18\" class=\"title\">{}</text>\n", left, escape(c.title));
  fmt::format_to(out, "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" class=\"frame\"/>\n", left, top, pw, ph);
  grid_and_ticks(out, x0, x1, y0, y1, left, top, pw, ph);
  fmt::format_to(out, "<text x=\"{}\" y=\"{}\" class=\"label\" text-anchor=\"middle\">{}</text>\n", left + pw / 2,
                 H - 8, escape(c.xlabel));
  fmt::format_to(out,
                 "<text transform=\"translate(16 {}) rotate(-90)\" class=\"label\" text-anchor=\"middle\">{}</text>\n",
                 top + ph / 2, escape(c.ylabel));
  int legend = 0;
  auto legend_entry = [&](const std::string& kind, const char* color, const std::string& name) {
    const double ly = top + 10 + 18.0 * legend++;
    if (kind == "area")
      fmt::format_to(out, "<rect x=\"{}\" y=\"{}\" width=\"20\" height=\"10\" fill=\"{}\" fill-opacity=\"0.3\"/>",
                     left + pw + 10, ly - 5, color);
    else if (kind == "dot")
      fmt::format_to(out, "<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{}\"/>", left + pw + 20, ly, color);
    else
      fmt::format_to(out, "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"2\"{4}/>",
                     left + pw + 10, ly, left + pw + 30, color, kind == "dash" ? " stroke-dasharray=\"4 3\"" : "");
    fmt::format_to(out, "<text x=\"{}\" y=\"{}\" dy=\"4\" class=\"legend\">{}</text>\n", left + pw + 36, ly, escape(name));
  };
  fmt::format_to(out, "<g clip-path=\"url(#{})\">\n", clip);
  for (const auto& [a, z] : c.zones)
    if (std::isfinite(a) && std::isfinite(z))
      fmt::format_to(out, "<rect class=\"zone\" x=\"{:.2f}\" y=\"{}\" width=\"{:.2f}\" height=\"{}\" fill=\"#d62728\" "
                          "fill-opacity=\"0.15\"/>\n",
                     X(std::min(a, z)), top, std::max(std::abs(X(z) - X(a)), 1.5), ph);
  for (std::size_t k = 0; k < c.bands.size(); ++k) {
    const Band& band = c.bands[k];
    const char* color = kPalette[k % std::size(kPalette)];
    std::string pts;
    for (std::size_t i = 0; i < band.x.size(); ++i)
      if (std::isfinite(band.x[i]) && std::isfinite(band.hi[i]))
        pts += fmt::format("{}{:.2f},{:.2f}", pts.empty() ? "" : " ", X(band.x[i]), Y(band.hi[i]));
    for (std::size_t i = band.x.size(); i-- > 0;)
      if (std::isfinite(band.x[i]) && std::isfinite(band.lo[i]))
        pts += fmt::format("{}{:.2f},{:.2f}", pts.empty() ? "" : " ", X(band.x[i]), Y(band.lo[i]));
    fmt::format_to(out, "<polygon class=\"band\" fill=\"{0}\" fill-opacity=\"0.3\" stroke=\"{0}\" stroke-width=\"0.8\" "
                        "points=\"{1}\"/>\n",
                   color, pts);
  }
  auto polyline = [&](const Series& s, const char* color, const char* cls, const char* extra) {
    fmt::format_to(out, "<polyline class=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"{} points=\"", cls, color,
                   extra);
    for (std::size_t i = 0, drawn = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      fmt::format_to(out, "{}{:.2f},{:.2f}", drawn++ ? " " : "", X(s.x[i]), Y(s.y[i]));
    }
    fmt::format_to(out, "\"/>\n");
  };
  for (const Series& s : c.guides) polyline(s, "#999", "guide", " stroke-dasharray=\"4 3\"");
  for (const auto& [v, name] : c.hlines)
    fmt::format_to(out, "<line class=\"hline\" x1=\"{}\" y1=\"{:.2f}\" x2=\"{}\" y2=\"{:.2f}\" stroke=\"#333\" "
                        "stroke-width=\"1.2\"/>\n",
                   left, Y(v), left + pw, Y(v));
  for (std::size_t k = 0; k < c.lines.size(); ++k) polyline(c.lines[k], kPalette[k % std::size(kPalette)], "series", "");
  for (std::size_t k = 0; k < c.dots.size(); ++k) {
    const Series& s = c.dots[k];
    const char* color = kPalette[(c.lines.size() + k) % std::size(kPalette)];
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        fmt::format_to(out, "<circle class=\"dot\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3\" fill=\"{}\"/>", X(s.x[i]), Y(s.y[i]),
                       color);
    fmt::format_to(out, "\n");
  }
  for (const Marker& m : c.markers)
    if (std::isfinite(m.x) && std::isfinite(m.y))
      fmt::format_to(out, "<circle class=\"marker\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"4.5\" fill=\"none\" stroke=\"#000\" "
                          "stroke-width=\"1.5\"/>\n",
                     X(m.x), Y(m.y));
  fmt::format_to(out, "</g>\n");
  // Labels outside the clip (they may run over the frame), kept inside the picture.
  for (const Marker& m : c.markers)
    if (std::isfinite(m.x) && std::isfinite(m.y) && !m.label.empty()) {
      const bool right_half = X(m.x) > left + pw / 2;
      fmt::format_to(out, "<text class=\"marker-label\" font-size=\"10\" x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"{}\">{}</text>\n",
                     X(m.x) + (right_half ? -7 : 7), std::clamp(Y(m.y) - 7, top + 10, top + ph - 4),
                     right_half ? "end" : "start", escape(m.label));
    }
  for (const Series& s : c.guides) {  // the guide's name at the last point inside the frame
    double lx = NAN, ly = NAN;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && s.x[i] >= x0 && s.x[i] <= x1 && s.y[i] >= y0 && s.y[i] <= y1)
        lx = X(s.x[i]), ly = Y(s.y[i]);
    if (std::isfinite(lx) && !s.name.empty())
      fmt::format_to(out, "<text class=\"guide-label\" font-size=\"10\" x=\"{:.2f}\" y=\"{:.2f}\" fill=\"#777\">{}</text>\n",
                     std::min(lx + 2, left + pw - 12), std::max(ly - 2, top + 10), escape(s.name));
  }
  for (std::size_t k = 0; k < c.lines.size(); ++k) legend_entry("line", kPalette[k % std::size(kPalette)], c.lines[k].name);
  for (std::size_t k = 0; k < c.dots.size(); ++k)
    legend_entry("dot", kPalette[(c.lines.size() + k) % std::size(kPalette)], c.dots[k].name);
  for (std::size_t k = 0; k < c.bands.size(); ++k) legend_entry("area", kPalette[k % std::size(kPalette)], c.bands[k].name);
  if (!c.guides.empty() && !c.guide_name.empty()) legend_entry("dash", "#999", c.guide_name);
  for (const auto& [v, name] : c.hlines)
    if (!name.empty()) legend_entry("line", "#333", name);
  if (!c.zones.empty() && !c.zone_name.empty()) legend_entry("area", "#d62728", c.zone_name);
  fmt::format_to(out, "</svg>\n");
  return fmt::to_string(b);
}

}  // namespace flexlink::svg
