#include "output/Report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>

#include "core/Error.hpp"
#include "output/ReportAssets.hpp"
#include "output/ReportOptions.hpp"
#include "output/ReportSvg.hpp"

namespace flexlink {

using namespace svg;  // plots and page helpers (output/ReportSvg.hpp)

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

  const ElasticModel& mech;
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
  mutable Eigen::VectorXd local;
  mutable StationOutput values;
  ReportOptions options;
  AtomicFile file;

  Impl(const Scene& scene, const ElasticModel& m, const std::filesystem::path& dir)
      : mech(m), t_end(scene.t_end), scene_name(scene.name), options(parse_options(scene, m)),
        file(dir, "report.html") {
    for (int k = 0; k < m.element_count(); ++k) {
      const LinkElement& e = m.element(k);
      links.push_back({.name = e.name(), .length = e.length(), .n = e.station_count(),
                       .stress_per_moment = (e.output_fields() & kStress) ? 1.0 : 0.0,
                       .shown = sample(e.station_count(), kMaxStations), .points = options.points[k]});
    }
    for (double t : options.instants) shapes.push_back({.target = t, .t = 0, .taken = false, .v = {}});
    exaggeration = options.exaggeration;
    worst.resize(links.size());
  }

  // Station deflections of link k (zeros when the element gives none).
  const Eigen::VectorXd& deflection(int k, const Vector& u) const {
    const LinkElement& e = mech.element(k);
    mech.local_values(k, u, local);
    if (e.output_fields() & kDeflection)
      e.output(local, kDeflection, values);
    else
      values.deflection = Eigen::VectorXd::Zero(e.station_count());
    return values.deflection;
  }

  Frame make_frame(const RigidState& rigid, const Vector& u) const {
    Frame f{.t = rigid.t, .angle = rigid.drive_angle, .torque = rigid.drive_torque, .links = {}};
    for (int k = 0; k < mech.element_count(); ++k) {
      const LinkMotion& mo = rigid.motion[k];
      LinkFrame lf{.ox = mo.origin.x(), .oy = mo.origin.y(), .theta = mo.theta, .v = {}, .points = {}};
      const Eigen::VectorXd& v = deflection(k, u);
      for (int i : links[k].shown) lf.v.push_back(v[i]);
      for (int p : links[k].points) lf.points.push_back(v[p]);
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
    for (int k = 0; k < mech.element_count(); ++k) {
      const LinkElement& e = mech.element(k);
      const int n = e.station_count();
      // Stress where the element gives it, else the bending moment; nothing for a rigid link.
      const unsigned field = (e.output_fields() & kStress) ? kStress : (e.output_fields() & kMoment);
      if (n == 0 || !field) continue;
      mech.local_values(k, u, local);
      e.output(local, field, values);
      const Eigen::VectorXd& profile = field == kStress ? values.stress : values.moment;
      const double peak = profile.cwiseAbs().maxCoeff();
      Worst& w = worst[k];
      if (peak > w.value) {
        w.value = peak;
        w.t = rigid.t;
        w.full = n <= 2000;
        w.profile.clear();
        if (w.full)
          for (int i = 0; i < n; ++i) w.profile.push_back(profile[i]);
        else
          for (int i : links[k].shown) w.profile.push_back(profile[i]);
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
    fmt::format_to(out, fmt::runtime(report_page_head()),
                   escape(scene_name));
    for (const auto& [k, v] : summary) fmt::format_to(out, "<tr><td>{}</td><td>{}</td></tr>\n", escape(k), escape(v));
    fmt::format_to(out, "</table>\n<p class=\"note\">Time plots and the animation show {} of {} recorded steps "
                        "(every {}{}).</p>\n",
                   frames.size(), observed, stride, stride == 1 ? "" : ", plus the last");

    // Deflection of chosen points against time.
    fmt::format_to(out, "<section id=\"deflection-time\"><h2>Deflection of chosen points against time</h2>"
                        "<div class=\"plots\">\n");
    for (std::size_t k = 0; k < links.size(); ++k) {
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
    b.append(std::string_view(report_script()));
    file.buffer().append(b.data(), b.data() + b.size());
    file.commit();
  }
};

Report::Report(const Scene& scene, const ElasticModel& mechanism, const std::filesystem::path& dir)
    : impl_(std::make_unique<Impl>(scene, mechanism, dir)) {}
Report::~Report() = default;

void Report::check_options(const Scene& scene, const ElasticModel& mechanism) { parse_options(scene, mechanism); }

void Report::observe(const RigidState& rigid, const Vector& u) { impl_->observe(rigid, u); }

void Report::commit(const std::vector<std::pair<std::string, std::string>>& summary_lines) {
  impl_->write(summary_lines);
}

}  // namespace flexlink
