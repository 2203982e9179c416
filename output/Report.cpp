#include "output/Report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>

#include "core/Error.hpp"
#include "mechanisms/Linkage.hpp"
#include "mechanisms/QuickReturn.hpp"
#include "output/MinMaxEnvelope.hpp"
#include "output/ReportAssets.hpp"
#include "output/ReportLoads.hpp"
#include "output/ReportOptions.hpp"
#include "output/ReportPlates.hpp"
#include "output/ReportSvg.hpp"

namespace flexlink {

using namespace svg;  // plots and page helpers (output/ReportSvg.hpp)

namespace {

// An angle in degrees in [0, 360), as it reads once printed with 6 significant digits (so
// 359.9999999 shows as 0, not 360).
double wrapped_degrees(double rad) {
  double d = std::fmod(rad * 180 / std::numbers::pi, 360.0);
  if (d < 0) d += 360.0;
  if (std::stod(fmt::format("{:.6g}", d)) >= 360.0) d = 0.0;
  return d == 0 ? 0.0 : d;  // no -0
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
    std::vector<double> loads;  // springs' ends, loads' points and values (output/ReportLoads)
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
  // Time plots: every recorded step enters a min/max envelope (output/MinMaxEnvelope), per link
  // and chosen point, and the drive torque.
  std::vector<std::vector<MinMaxEnvelope>> point_series;
  MinMaxEnvelope torque_series{kMaxFrames};
  // With process loads or springs: the torque's parts (inertia and gravity, loads, springs).
  std::vector<MinMaxEnvelope> torque_parts;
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
    for (const LinkInfo& l : links) point_series.emplace_back(l.points.size(), MinMaxEnvelope(kMaxFrames));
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
    Frame f{.t = rigid.t, .angle = rigid.drive_angle, .torque = rigid.drive_torque, .links = {},
            .loads = load_frame(mech.mechanism().loads(), rigid)};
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
    for (std::size_t k = 0; k < links.size(); ++k)
      for (std::size_t p = 0; p < links[k].points.size(); ++p) point_series[k][p].add(rigid.t, last.links[k].points[p]);
    torque_series.add(rigid.t, rigid.drive_torque);
    if (mech.mechanism().loads()) {
      torque_parts.resize(3, MinMaxEnvelope{kMaxFrames});
      const AppliedLoads& a = rigid.applied;
      const double parts[3] = {a.torque_inertia, a.torque_loads, a.torque_springs};
      for (int k = 0; k < 3; ++k) torque_parts[k].add(rigid.t, parts[k]);
    }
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

  // What the animation draws besides the links: ground pivots, the straight guides and the blocks
  // that slide on them (sliders, the quick-return's block in its slotted rocker), for every
  // mechanism type, from its topology (Mechanism::topology) or, for the general linkage, its spec.
  struct Block {
    int link = 0, end = 0;  // the block sits on this end of this link
    int along = -1;         // its orientation follows this link's chord; -1: fixed at `angle`
    double angle = 0;       // rad, global (along = -1) or relative to the chord of `along`
  };
  struct Decorations {
    std::vector<Eigen::Vector2d> pivots;
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> guides;
    std::vector<Block> blocks;
  };
  Eigen::Vector2d end_at(const Frame& f, int link, int end) const {
    const LinkFrame& lf = f.links[link];
    const Eigen::Vector2d o(lf.ox, lf.oy);
    return end == 0 ? o : Eigen::Vector2d(o + links[link].length * Eigen::Vector2d(std::cos(lf.theta), std::sin(lf.theta)));
  }
  // The guide through `through` along `angle`, long enough for the block's whole path, plus a margin.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> guide(const Eigen::Vector2d& through, double angle, const Block& b,
                                                    double margin) const {
    const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
    double lo = 0, hi = 0;
    for (const Frame& f : frames) {
      const double s = u.dot(end_at(f, b.link, b.end) - through);
      lo = std::min(lo, s), hi = std::max(hi, s);
    }
    return {through + (lo - margin) * u, through + (hi + margin) * u};
  }
  Decorations decorations(double margin) const {
    Decorations d;
    if (frames.empty()) return d;
    const Mechanism& m = mech.mechanism();
    if (const auto* lk = dynamic_cast<const Linkage*>(&m)) {
      const LinkageSpec& spec = lk->kinematics().spec();
      auto point = [&](const std::string& name) {
        for (const LinkagePoint& p : spec.points)
          if (p.name == name) return p.at;
        return Eigen::Vector2d(0, 0);
      };
      auto element_of = [&](const std::string& body) {  // the link element of a body, or -1
        if (body == "ground") return -1;
        const int index = lk->kinematics().body_index(body);
        for (int k = 0; k < mech.element_count(); ++k)
          if (lk->link_body(k) == index) return k;
        return -1;
      };
      for (const LinkageJoint& j : spec.joints) {
        if (j.kind == LinkageJointKind::revolute && (j.first == "ground" || j.second == "ground")) {
          d.pivots.push_back(point(j.point));
          continue;
        }
        if (j.kind != LinkageJointKind::prismatic) continue;
        // The block's position: the end of a link element pinned to it at the block's point.
        Block b;
        bool found = false;
        for (const LinkageJoint& r : spec.joints) {
          if (r.kind != LinkageJointKind::revolute || (r.first != j.second && r.second != j.second)) continue;
          const std::string other = r.first == j.second ? r.second : r.first;
          const int k = element_of(other);
          if (k < 0) continue;
          const LinkageBody& body = spec.bodies[lk->kinematics().body_index(other)];
          b.link = k, b.end = body.points.size() > 1 && body.points[1] == r.point ? 1 : 0;
          found = true;
          break;
        }
        if (!found) continue;
        if (j.first == "ground") {
          const Eigen::Vector2d from = point(j.guide_from), to = point(j.guide_to);
          b.angle = std::atan2(to.y() - from.y(), to.x() - from.x());
          d.guides.push_back(guide(from, b.angle, b, margin));
        } else {
          b.along = element_of(j.first);  // a block on a moving link: along its chord
        }
        d.blocks.push_back(b);
      }
      return d;
    }
    const MechanismTopology topo = m.topology();
    for (const LinkEnd& e : topo.ground) d.pivots.push_back(end_at(frames.front(), e.link, e.end));
    for (const auto& slide : topo.slides) {
      Block b{.link = slide.at.link, .end = slide.at.end, .along = -1, .angle = slide.guide_angle};
      d.guides.push_back(guide(end_at(frames.front(), b.link, b.end), b.angle, b, margin));
      d.blocks.push_back(b);
    }
    if (dynamic_cast<const QuickReturn*>(&m)) d.blocks.push_back({.link = 0, .end = 1, .along = 1, .angle = 0});
    return d;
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
    const long bucket = torque_series.per_bucket();
    fmt::format_to(out, "</table>\n<p class=\"note\">The animation shows {} of {} recorded steps (every {}{}). {}</p>\n",
                   frames.size(), observed, stride, stride == 1 ? "" : ", plus the last",
                   bucket == 1 ? std::string("Time plots draw every recorded step.")
                               : fmt::format("Time plots draw the smallest and the largest value of each run of {} "
                                             "recorded steps, so no peak is lost.", bucket));

    // Deflection of chosen points against time.
    fmt::format_to(out, "<section id=\"deflection-time\"><h2>Deflection of chosen points against time</h2>"
                        "<div class=\"plots\">\n");
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (links[k].n == 0) continue;  // rigid: nothing bends
      std::vector<Series> s;
      double peak = 0;
      for (std::size_t p = 0; p < links[k].points.size(); ++p) {
        Series se{.name = fmt::format("point {}", links[k].points[p] + 1), .x = {}, .y = {}};
        point_series[k][p].points(se.x, se.y);
        for (double v : se.y) peak = std::max(peak, std::abs(v));
        s.push_back(std::move(se));
      }
      const LengthUnit unit = length_unit(peak);
      for (Series& se : s)
        for (double& v : se.y) v *= unit.scale;
      b.append(svg_plot("deflection-time", links[k].name + ": deflection against time", "time (s)",
                        fmt::format("deflection ({})", unit.name), s));
    }
    fmt::format_to(out, "</div></section>\n");

    // Deflected shapes at chosen instants.
    fmt::format_to(out, "<section id=\"shapes\"><h2>Deflected shape along each link</h2><div class=\"plots\">\n");
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (links[k].n == 0) continue;  // rigid: nothing bends
      std::vector<Series> s;
      const std::vector<double> x = stations(static_cast<int>(k), false);
      double peak = 0;
      for (const auto& sh : shapes)
        if (sh.taken)
          for (double v : sh.v[k]) peak = std::max(peak, std::abs(v));
      const LengthUnit unit = length_unit(peak);
      for (const auto& sh : shapes) {
        if (!sh.taken) continue;
        Series se{.name = fmt::format("t = {:.4g} s", sh.t), .x = {0.0}, .y = {0.0}};
        for (std::size_t i = 0; i < x.size(); ++i) se.x.push_back(x[i]), se.y.push_back(sh.v[k][i] * unit.scale);
        se.x.push_back(links[k].length), se.y.push_back(0.0);
        s.push_back(std::move(se));
      }
      b.append(svg_plot("shape", links[k].name + ": deflected shape", "position along the chord (m)",
                        fmt::format("deflection ({})", unit.name), s));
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
      std::vector<Series> se{{.name = "T", .x = {}, .y = {}}};
      torque_series.points(se[0].x, se[0].y);
      for (std::size_t k = 0; k < torque_parts.size(); ++k) {  // loads.csv's parts
        se.push_back({.name = k == 0 ? "inertia" : k == 1 ? "loads" : "springs", .x = {}, .y = {}});
        torque_parts[k].points(se.back().x, se.back().y);
      }
      fmt::format_to(out, "<section id=\"torque\"><h2>Drive torque (rigid-body)</h2><div class=\"plots\">\n");
      b.append(svg_plot("torque", "drive torque against time", "time (s)", "torque (N m)", se));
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
    // The rigid bodies of a linkage (plates): the polygons of their points, at every frame's pose.
    std::vector<std::pair<double, double>> at;
    for (const Frame& f : frames) at.emplace_back(f.t, f.angle);
    const ReportPlates plates = report_plates(mech.mechanism(), at);
    plate_extents(plates, xmin, xmax, ymin, ymax);
    std::vector<std::vector<double>> at_loads;  // springs, dampers and process loads
    for (const Frame& f : frames) at_loads.push_back(f.loads);
    LoadDrawing loads = load_drawing(mech.mechanism().loads(), std::move(at_loads));
    load_extents(loads, xmin, xmax, ymin, ymax);
    if (!std::isfinite(xmin)) xmin = ymin = 0, xmax = ymax = 1;
    double span = std::max({xmax - xmin, ymax - ymin, 1e-9});
    const Decorations deco = decorations(0.08 * span);
    for (const auto& p : deco.pivots)
      xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x()), ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
    for (const auto& [a, c] : deco.guides)
      for (const Eigen::Vector2d& p : {a, c})
        xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x()), ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
    span = std::max({xmax - xmin, ymax - ymin, 1e-9});
    scale_forces(loads, span, xmin, xmax, ymin, ymax);
    const double pad = 0.12 * span;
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
    b.append(ground_svg(deco.guides, deco.pivots, sw));
    b.append(plates_svg(plates, sw));
    for (std::size_t k = 0; k < links.size(); ++k)
      fmt::format_to(out,
                     "<line class=\"chord\" stroke=\"#bbb\" stroke-width=\"{0:.4g}\" stroke-dasharray=\"{1:.4g} "
                     "{1:.4g}\"/><polyline class=\"flex\" fill=\"none\" stroke=\"{2}\" stroke-width=\"{3:.4g}\"/>\n",
                     sw, 3 * sw, kPalette[k % std::size(kPalette)], 1.6 * sw);
    for (std::size_t k = 0; k < deco.blocks.size(); ++k)
      fmt::format_to(out, "<rect class=\"block\" x=\"{:.4g}\" y=\"{:.4g}\" width=\"{:.4g}\" height=\"{:.4g}\" "
                          "fill=\"#d8d8d8\" stroke=\"#333\" stroke-width=\"{:.4g}\"/>\n",
                     -4.5 * sw, -3.5 * sw, 9 * sw, 7 * sw, 0.8 * sw);
    for (std::size_t k = 0; k < 2 * links.size(); ++k)
      fmt::format_to(out, "<circle class=\"hinge\" r=\"{:.4g}\" fill=\"#fff\" stroke=\"#333\" stroke-width=\"{:.4g}\"/>\n",
                     2.5 * sw, 0.8 * sw);
    b.append(loads_svg(loads, sw));
    fmt::format_to(out, "</g></svg>\n");
    b.append(loads_legend(loads, 900.0 / vw));
    // Data: numbers only (names escaped for a script context).
    fmt::format_to(out, "<script>\nconst FLEXLINK = {{\"factor\": {:.6g}, \"seconds\": 8, \"links\": [", factor);
    for (std::size_t k = 0; k < links.size(); ++k) {
      fmt::format_to(out, "{}{{\"name\": \"{}\", \"length\": {:.9g}, \"x\": [", k ? ", " : "", escape(links[k].name),
                     links[k].length);
      const std::vector<double> x = stations(static_cast<int>(k), false);
      for (std::size_t i = 0; i < x.size(); ++i) fmt::format_to(out, "{}{:.6g}", i ? "," : "", x[i]);
      fmt::format_to(out, "]}}");
    }
    fmt::format_to(out, "],\n\"blocks\": [");
    for (std::size_t k = 0; k < deco.blocks.size(); ++k)
      fmt::format_to(out, "{}[{},{},{},{:.9g}]", k ? "," : "", deco.blocks[k].link, deco.blocks[k].end,
                     deco.blocks[k].along, deco.blocks[k].angle);
    fmt::format_to(out, "],\n\"plates\": [{}]{},\n\"frames\": [\n", plates_outline_json(plates), loads_json(loads, sw));
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Frame& f = frames[i];
      fmt::format_to(out, "{}[{:.6g},{:.6g}", i ? ",\n" : "", f.t, wrapped_degrees(f.angle));
      for (const auto& lf : f.links) {
        fmt::format_to(out, ",[{:.7g},{:.7g},{:.7g},[", lf.ox, lf.oy, lf.theta);
        for (std::size_t j = 0; j < lf.v.size(); ++j) fmt::format_to(out, "{}{:.5g}", j ? "," : "", lf.v[j]);
        fmt::format_to(out, "]]");
      }
      if (!plates.pose.empty())  // after the links: each plate's x, y, phi
        for (const auto& q : plates.pose[i]) fmt::format_to(out, ",[{:.7g},{:.7g},{:.7g}]", q[0], q[1], q[2]);
      b.append(loads_frame_json(f.loads));  // last: the springs' and loads' numbers, if any
      fmt::format_to(out, "]");
    }
    fmt::format_to(out, "]}};\n");
    b.append(report_script(loads.set ? loads_script() : ""));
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
