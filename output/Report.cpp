#include "output/Report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>

#include "core/Error.hpp"

namespace flexlink {

namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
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

struct Series {
  std::string name;
  std::vector<double> x, y;
};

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

struct ReportOptions {
  std::vector<std::vector<int>> points;  // per link, 0-based mass points plotted against time
  std::vector<double> instants;          // sorted times of the deflected shapes
  double exaggeration = 0;               // 0: automatic
};

// Reads output.report (docs/cli.md) against the mechanism's links.
ReportOptions parse_options(const Scene& scene, const Mechanism& m) {
  ReportOptions o;
  std::optional<SceneNode> opts;
  if (auto out = scene.root.find("output")) opts = out->find("report");
  if (opts) opts->allow({"points", "instants", "exaggeration"});
  std::optional<SceneNode> points;
  if (opts) points = opts->find("points");
  if (points) {
    std::vector<std::string> names;
    for (int j = 0; j < m.link_count(); ++j) names.push_back(m.element(j).name());
    for (const auto& key : points->keys())
      if (std::find(names.begin(), names.end(), key) == names.end()) {
        const std::string near = closest_match(key, names);
        points->at(key).fail("no link of that name" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
      }
  }
  for (int k = 0; k < m.link_count(); ++k) {
    const int n = m.element(k).dofs();
    std::vector<int> chosen;
    if (auto c = points ? points->find(m.element(k).name()) : std::nullopt) {
      if (n == 0) c->fail("the " + m.element(k).name() + " is rigid: it has no points to plot");
      for (const SceneNode& item : c->items()) chosen.push_back(static_cast<int>(item.integer(1, n)) - 1);
      if (chosen.empty() || chosen.size() > 8) c->fail("give 1 to 8 points per link");
    } else if (n > 0) {  // a rigid link (no DOFs) has no points: nothing is plotted for it
      // Default: first, middle and last mass point (the seed's figures compare such points).
      for (int p : {0, (n - 1) / 2, n - 1})
        if (std::find(chosen.begin(), chosen.end(), p) == chosen.end()) chosen.push_back(p);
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

}  // namespace

struct Report::Impl {
  struct LinkInfo {
    std::string name;
    double length = 0;
    int n = 0;
    double stress_per_moment = 0;  // 0: plot the moment instead
    std::vector<int> shown;        // stations drawn in shapes and the animation
    std::vector<int> points;       // chosen points (0-based) plotted against time
  };
  struct LinkFrame {
    double ox, oy, theta;
    std::vector<double> v;       // at shown stations
    std::vector<double> points;  // at chosen points
  };
  struct Frame {
    double t = 0, angle = 0, torque = 0;
    std::vector<LinkFrame> links;
  };
  struct Shape {
    double target = 0, t = 0;
    bool taken = false;
    std::vector<std::vector<double>> v;  // per link, at shown stations
  };
  struct Worst {
    double value = -1, t = 0;
    std::vector<double> profile;  // stress (Pa) or moment (N m) at every station (or shown ones)
    bool full = true;
  };

  const Mechanism& mech;
  double t_end;
  double exaggeration = 0;  // 0: choose automatically
  std::string scene_name;
  std::vector<LinkInfo> links;
  std::vector<Frame> frames;
  Frame last;
  bool have_last = false;
  long observed = 0, stride = 1;
  std::vector<Shape> shapes;
  std::vector<Worst> worst;
  Vector moment;
  ReportOptions options;
  AtomicFile file;

  Impl(const Scene& scene, const Mechanism& m, const std::filesystem::path& dir)
      : mech(m), t_end(scene.t_end), scene_name(scene.name), options(parse_options(scene, m)),
        file(dir, "report.html") {
    for (int k = 0; k < m.link_count(); ++k) {
      const LinkElement& e = m.element(k);
      links.push_back({.name = e.name(), .length = e.length(), .n = e.dofs(), .stress_per_moment = e.stress_per_moment(),
                       .shown = sample(e.dofs(), kMaxStations), .points = options.points[k]});
    }
    for (double t : options.instants) shapes.push_back({.target = t, .t = 0, .taken = false, .v = {}});
    exaggeration = options.exaggeration;
    worst.resize(links.size());
    moment.resize(m.dofs());
  }

  Frame make_frame(const RigidState& rigid, const Vector& u) const {
    Frame f{.t = rigid.t, .angle = rigid.drive_angle, .torque = rigid.drive_torque, .links = {}};
    for (int k = 0; k < mech.link_count(); ++k) {
      const LinkMotion& mo = rigid.motion[k];
      LinkFrame lf{.ox = mo.origin.x(), .oy = mo.origin.y(), .theta = mo.theta, .v = {}, .points = {}};
      const int off = mech.offset(k);
      for (int i : links[k].shown) lf.v.push_back(u[off + i]);
      for (int p : links[k].points) lf.points.push_back(u[off + p]);
      f.links.push_back(std::move(lf));
    }
    return f;
  }

  void observe(const RigidState& rigid, const Vector& u) {
    last = make_frame(rigid, u);
    have_last = true;
    if (observed % stride == 0) {
      frames.push_back(last);
      if (frames.size() > kMaxFrames) {
        std::vector<Frame> kept;
        for (std::size_t i = 0; i < frames.size(); i += 2) kept.push_back(std::move(frames[i]));
        frames = std::move(kept);
        stride *= 2;
      }
    }
    ++observed;
    for (auto& s : shapes)
      if (!s.taken && rigid.t >= s.target - 1e-9 * t_end) {
        s.taken = true;
        s.t = rigid.t;
        for (std::size_t k = 0; k < links.size(); ++k) s.v.push_back(last.links[k].v);
      }
    for (int k = 0; k < mech.link_count(); ++k) {
      const LinkElement& e = mech.element(k);
      const int off = mech.offset(k), n = e.dofs();
      if (n == 0) continue;  // rigid: no moment profile (maxCoeff of an empty segment is undefined)
      e.moment(u.segment(off, n), moment.segment(off, n));
      const double scale = links[k].stress_per_moment > 0 ? links[k].stress_per_moment : 1.0;
      const double peak = moment.segment(off, n).cwiseAbs().maxCoeff() * scale;
      Worst& w = worst[k];
      if (peak > w.value) {
        w.value = peak;
        w.t = rigid.t;
        w.full = n <= 2000;
        w.profile.clear();
        if (w.full)
          for (int i = 0; i < n; ++i) w.profile.push_back(moment[off + i] * scale);
        else
          for (int i : links[k].shown) w.profile.push_back(moment[off + i] * scale);
      }
    }
  }

  std::vector<double> stations(int k, bool all) const {
    const Eigen::VectorXd& x = mech.element(k).stations();
    std::vector<double> out;
    if (all)
      for (Eigen::Index i = 0; i < x.size(); ++i) out.push_back(x[i]);
    else
      for (int i : links[k].shown) out.push_back(x[i]);
    return out;
  }

  void write(const std::vector<std::pair<std::string, std::string>>& summary) {
    if (have_last && (frames.empty() || frames.back().t != last.t)) frames.push_back(last);
    double vmax = 0, min_length = std::numeric_limits<double>::infinity();
    for (const auto& f : frames)
      for (const auto& lf : f.links)
        for (double v : lf.v) vmax = std::max(vmax, std::abs(v));
    for (const auto& l : links) min_length = std::min(min_length, l.length);
    double factor = exaggeration;
    const bool automatic = factor == 0;
    if (automatic) factor = vmax > 0 ? std::max(1.0, nice_floor(0.1 * min_length / vmax)) : 1.0;

    fmt::memory_buffer b;
    auto out = std::back_inserter(b);
    fmt::format_to(out, R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>flexlink report: {0}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em auto; max-width: 1340px; color: #222; }}
h1 {{ font-size: 1.5em; }} h2 {{ font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }}
table.summary td {{ padding: 2px 12px 2px 0; }} table.summary td:first-child {{ color: #555; }}
.plots {{ display: flex; flex-wrap: wrap; gap: 8px; }}
svg.plot {{ background: #fff; }}
svg .frame {{ fill: none; stroke: #444; }} svg .grid {{ stroke: #e4e4e4; }} svg .zero {{ stroke: #999; }}
svg .tick, svg .legend {{ font-size: 11px; }} svg .label {{ font-size: 12px; }} svg .title {{ font-size: 13px; font-weight: bold; }}
#anim {{ border: 1px solid #ccc; background: #fcfcfc; }}
.note {{ color: #555; font-size: 0.9em; }}
.animation-only section:not(#animation), .animation-only table.summary, .animation-only p.note {{ display: none; }}
</style></head>
<body>
<h1>flexlink report: {0}</h1>
<table class="summary">
)",
                   escape(scene_name));
    for (const auto& [k, v] : summary) fmt::format_to(out, "<tr><td>{}</td><td>{}</td></tr>\n", escape(k), escape(v));
    fmt::format_to(out, "</table>\n<p class=\"note\">Time plots and the animation show {} of {} recorded steps "
                        "(every {}{}).</p>\n",
                   frames.size(), observed, stride, stride == 1 ? "" : ", plus the last");

    // Deflection of chosen points against time.
    fmt::format_to(out, "<section id=\"deflection-time\"><h2>Deflection of chosen points against time</h2>"
                        "<div class=\"plots\">\n");
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (links[k].n == 0) continue;  // rigid: nothing bends
      std::vector<Series> s;
      for (std::size_t p = 0; p < links[k].points.size(); ++p) {
        Series se{.name = fmt::format("point {}", links[k].points[p] + 1), .x = {}, .y = {}};
        for (const auto& f : frames) se.x.push_back(f.t), se.y.push_back(f.links[k].points[p] * 1e3);
        s.push_back(std::move(se));
      }
      b.append(svg_plot("deflection-time", links[k].name + ": deflection against time", "time (s)",
                        "deflection (mm)", s));
    }
    fmt::format_to(out, "</div></section>\n");

    // Deflected shapes at chosen instants.
    fmt::format_to(out, "<section id=\"shapes\"><h2>Deflected shape along each link</h2><div class=\"plots\">\n");
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (links[k].n == 0) continue;  // rigid: nothing bends
      std::vector<Series> s;
      const std::vector<double> x = stations(static_cast<int>(k), false);
      for (const auto& sh : shapes) {
        if (!sh.taken) continue;
        Series se{.name = fmt::format("t = {:.4g} s", sh.t), .x = {0.0}, .y = {0.0}};
        for (std::size_t i = 0; i < x.size(); ++i) se.x.push_back(x[i]), se.y.push_back(sh.v[k][i] * 1e3);
        se.x.push_back(links[k].length), se.y.push_back(0.0);
        s.push_back(std::move(se));
      }
      b.append(svg_plot("shape", links[k].name + ": deflected shape", "position along the chord (m)",
                        "deflection (mm)", s));
    }
    fmt::format_to(out, "</div></section>\n");

    // Stress (or moment) along each link at its worst instant.
    fmt::format_to(out, "<section id=\"stress\"><h2>Bending stress along each link at its worst instant</h2>"
                        "<div class=\"plots\">\n");
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (links[k].n == 0) continue;  // rigid: nothing bends
      const Worst& w = worst[k];
      const bool stress = links[k].stress_per_moment > 0;
      const std::vector<double> x = stations(static_cast<int>(k), w.full);
      Series se{.name = fmt::format("t = {:.4g} s", w.t), .x = x, .y = {}};
      for (double p : w.profile) se.y.push_back(stress ? p * 1e-6 : p);
      if (se.y.size() != se.x.size()) se.x.resize(se.y.size());
      const std::string title =
          stress ? fmt::format("{}: stress, max |σ| = {:.4g} MPa", links[k].name, w.value * 1e-6)
                 : fmt::format("{}: moment (no fibre distance), max |M| = {:.4g} N m", links[k].name, w.value);
      b.append(svg_plot("stress", title, "position along the chord (m)",
                        stress ? "outer-fibre stress (MPa)" : "bending moment (N m)", {se}));
    }
    fmt::format_to(out, "</div></section>\n");

    // Drive torque.
    {
      Series se{.name = "T", .x = {}, .y = {}};
      for (const auto& f : frames) se.x.push_back(f.t), se.y.push_back(f.torque);
      fmt::format_to(out, "<section id=\"torque\"><h2>Drive torque (rigid-body)</h2><div class=\"plots\">\n");
      b.append(svg_plot("torque", "drive torque against time", "time (s)", "torque (N m)", {se}));
      fmt::format_to(out, "</div></section>\n");
    }

    // Animation: extents over all frames, then the data and a small player.
    double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
    for (const auto& f : frames)
      for (std::size_t k = 0; k < links.size(); ++k) {
        const auto& lf = f.links[k];
        const double ex = lf.ox + links[k].length * std::cos(lf.theta), ey = lf.oy + links[k].length * std::sin(lf.theta);
        xmin = std::min({xmin, lf.ox, ex}), xmax = std::max({xmax, lf.ox, ex});
        ymin = std::min({ymin, lf.oy, ey}), ymax = std::max({ymax, lf.oy, ey});
      }
    if (!std::isfinite(xmin)) xmin = ymin = 0, xmax = ymax = 1;
    const double pad = 0.12 * std::max({xmax - xmin, ymax - ymin, 1e-9});
    xmin -= pad, xmax += pad, ymin -= pad, ymax += pad;
    fmt::format_to(out,
                   "<section id=\"animation\"><h2>Animation</h2>\n<p>Deflection exaggerated {} times ({}); "
                   "grey: rigid chords, colour: deflected links.</p>\n",
                   fmt::format("{:.6g}", factor),
                   automatic ? "chosen so the largest deflection shows as a tenth of the shortest link"
                             : "output.report.exaggeration");
    fmt::format_to(out,
                   "<div><button id=\"play\" type=\"button\">pause</button> <input id=\"scrub\" type=\"range\" "
                   "min=\"0\" max=\"{}\" value=\"0\" style=\"width:420px\"> <span id=\"clock\"></span></div>\n",
                   frames.empty() ? 0 : frames.size() - 1);
    const double vw = xmax - xmin, vh = ymax - ymin;
    const double sw = 0.004 * std::max(vw, vh);
    fmt::format_to(out,
                   "<svg id=\"anim\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
                   "viewBox=\"{:.6g} {:.6g} {:.6g} {:.6g}\"><g transform=\"scale(1,-1)\" id=\"anim-links\" "
                   "stroke-linecap=\"round\">\n",
                   900.0, 900.0 * vh / vw, xmin, -ymax, vw, vh);
    for (std::size_t k = 0; k < links.size(); ++k)
      fmt::format_to(out,
                     "<line class=\"chord\" stroke=\"#bbb\" stroke-width=\"{0:.4g}\" stroke-dasharray=\"{1:.4g} "
                     "{1:.4g}\"/><polyline class=\"flex\" fill=\"none\" stroke=\"{2}\" stroke-width=\"{3:.4g}\"/>\n",
                     sw, 3 * sw, kPalette[k % std::size(kPalette)], 1.6 * sw);
    for (std::size_t k = 0; k < 2 * links.size(); ++k)
      fmt::format_to(out, "<circle class=\"hinge\" r=\"{:.4g}\" fill=\"#fff\" stroke=\"#333\" stroke-width=\"{:.4g}\"/>\n",
                     2.5 * sw, 0.8 * sw);
    fmt::format_to(out, "</g></svg>\n");
    // Data: numbers only (names escaped for a script context).
    fmt::format_to(out, "<script>\nconst FLEXLINK = {{\"factor\": {:.6g}, \"seconds\": 8, \"links\": [", factor);
    for (std::size_t k = 0; k < links.size(); ++k) {
      fmt::format_to(out, "{}{{\"name\": \"{}\", \"length\": {:.9g}, \"x\": [", k ? ", " : "", escape(links[k].name),
                     links[k].length);
      const std::vector<double> x = stations(static_cast<int>(k), false);
      for (std::size_t i = 0; i < x.size(); ++i) fmt::format_to(out, "{}{:.6g}", i ? "," : "", x[i]);
      fmt::format_to(out, "]}}");
    }
    fmt::format_to(out, "],\n\"frames\": [\n");
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Frame& f = frames[i];
      fmt::format_to(out, "{}[{:.6g},{:.6g}", i ? ",\n" : "", f.t, f.angle * 180 / std::numbers::pi);
      for (const auto& lf : f.links) {
        fmt::format_to(out, ",[{:.7g},{:.7g},{:.7g},[", lf.ox, lf.oy, lf.theta);
        for (std::size_t j = 0; j < lf.v.size(); ++j) fmt::format_to(out, "{}{:.5g}", j ? "," : "", lf.v[j]);
        fmt::format_to(out, "]]");
      }
      fmt::format_to(out, "]");
    }
    fmt::format_to(out, "]}};\n");
    b.append(std::string_view(R"JS(
(function () {
  const D = FLEXLINK, n = D.frames.length;
  const chords = document.querySelectorAll('#anim-links line.chord');
  const flexes = document.querySelectorAll('#anim-links polyline.flex');
  const hinges = document.querySelectorAll('#anim-links circle.hinge');
  const clock = document.getElementById('clock'), scrub = document.getElementById('scrub');
  const play = document.getElementById('play');
  function draw(i) {
    const f = D.frames[i];
    D.links.forEach(function (l, k) {
      const [ox, oy, th, v] = f[2 + k];
      const c = Math.cos(th), s = Math.sin(th);
      const ch = chords[k];
      ch.setAttribute('x1', ox); ch.setAttribute('y1', oy);
      ch.setAttribute('x2', ox + l.length * c); ch.setAttribute('y2', oy + l.length * s);
      const pts = [ox + ',' + oy];
      for (let j = 0; j < l.x.length; ++j) {
        const d = D.factor * v[j];
        pts.push((ox + l.x[j] * c - d * s) + ',' + (oy + l.x[j] * s + d * c));
      }
      pts.push((ox + l.length * c) + ',' + (oy + l.length * s));
      flexes[k].setAttribute('points', pts.join(' '));
      hinges[2 * k].setAttribute('cx', ox); hinges[2 * k].setAttribute('cy', oy);
      hinges[2 * k + 1].setAttribute('cx', ox + l.length * c); hinges[2 * k + 1].setAttribute('cy', oy + l.length * s);
    });
    clock.textContent = 't = ' + f[0].toFixed(3) + ' s, crank angle ' + f[1].toFixed(1) + ' deg';
    scrub.value = i;
  }
  if (n === 0) { document.body.dataset.animation = 'empty'; return; }
  let playing = true, pos = 0, last = null;
  play.addEventListener('click', function () { playing = !playing; play.textContent = playing ? 'pause' : 'play'; });
  scrub.addEventListener('input', function () { playing = false; play.textContent = 'play'; pos = +scrub.value; draw(pos); });
  function tick(ts) {
    if (playing) {
      if (last !== null) { pos += (ts - last) / 1000 * n / D.seconds; if (pos >= n) pos = 0; }
      last = ts;
      draw(Math.floor(pos));
    } else {
      last = null;
    }
    requestAnimationFrame(tick);
  }
  // report.html#t=1.5 opens paused at the frame nearest t = 1.5 s; #animation-only hides the plots.
  if (location.hash.indexOf('animation-only') >= 0) document.body.classList.add('animation-only');
  const m = /t=([0-9.eE+-]+)/.exec(location.hash);
  if (m) {
    let best = 0;
    for (let i = 0; i < n; ++i) if (Math.abs(D.frames[i][0] - m[1]) < Math.abs(D.frames[best][0] - m[1])) best = i;
    pos = best; playing = false; play.textContent = 'play';
  }
  draw(Math.floor(pos));
  document.body.dataset.animation = 'ready';
  document.body.dataset.frames = String(n);
  requestAnimationFrame(tick);
})();
</script>
</section>
</body></html>
)JS"));
    file.buffer().append(b.data(), b.data() + b.size());
    file.commit();
  }
};

Report::Report(const Scene& scene, const Mechanism& mechanism, const std::filesystem::path& dir)
    : impl_(std::make_unique<Impl>(scene, mechanism, dir)) {}
Report::~Report() = default;

void Report::check_options(const Scene& scene, const Mechanism& mechanism) { parse_options(scene, mechanism); }

void Report::observe(const RigidState& rigid, const Vector& u) { impl_->observe(rigid, u); }

void Report::commit(const std::vector<std::pair<std::string, std::string>>& summary_lines) {
  impl_->write(summary_lines);
}

}  // namespace flexlink
