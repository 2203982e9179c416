#include "output/ReportLoads.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "output/ReportSvg.hpp"

namespace flexlink {

namespace {

// Where a torque is drawn: the middle of its link's chord, the origin of a rigid body.
LoadPoint torque_point(const LoadSet& set, const ProcessLoad& l) {
  const LoadBodies::Body& b = set.bodies().bodies[l.at.body];
  return {l.at.body, Eigen::Vector2d(b.link >= 0 ? 0.5 * b.length : 0.0, 0.0)};
}

void widen(double x, double y, double& xmin, double& xmax, double& ymin, double& ymax) {
  xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
}

}  // namespace

std::vector<double> load_frame(const LoadSet* set, const RigidState& rigid) {
  std::vector<double> out;
  if (!set || set->empty() || rigid.body.size() != set->bodies().bodies.size()) return out;
  for (const SpringDamper& s : set->springs())
    for (const LoadPoint* p : {&s.a, &s.b}) {
      const Eigen::Vector2d x = LoadSet::position(*p, rigid.body);
      out.push_back(x.x()), out.push_back(x.y());
    }
  std::size_t v = 0;  // into rigid.applied.load_values: two per force, one per torque
  for (const ProcessLoad& l : set->loads()) {
    const Eigen::Vector2d x = LoadSet::position(l.torque ? torque_point(*set, l) : l.at, rigid.body);
    out.push_back(x.x()), out.push_back(x.y());
    for (int c = 0; c < (l.torque ? 1 : 2); ++c)
      out.push_back(v < rigid.applied.load_values.size() ? rigid.applied.load_values[v++] : 0.0);
  }
  return out;
}

LoadDrawing load_drawing(const LoadSet* set, std::vector<std::vector<double>> frames) {
  LoadDrawing d;
  if (!set || set->empty()) return d;
  d.set = set;
  d.frames = std::move(frames);
  for (const std::vector<double>& f : d.frames) {
    std::size_t j = 4 * set->springs().size();
    for (const ProcessLoad& l : set->loads()) {
      if (j + (l.torque ? 3 : 4) > f.size()) break;
      if (l.torque)
        d.max_torque = std::max(d.max_torque, std::abs(f[j + 2])), j += 3;
      else
        d.max_force = std::max(d.max_force, std::hypot(f[j + 2], f[j + 3])), j += 4;
    }
  }
  return d;
}

void load_extents(const LoadDrawing& d, double& xmin, double& xmax, double& ymin, double& ymax) {
  if (!d.set) return;
  for (const std::vector<double>& f : d.frames) {
    std::size_t j = 0;
    for (std::size_t s = 0; s < d.set->springs().size() && j + 4 <= f.size(); ++s, j += 4)
      widen(f[j], f[j + 1], xmin, xmax, ymin, ymax), widen(f[j + 2], f[j + 3], xmin, xmax, ymin, ymax);
    for (const ProcessLoad& l : d.set->loads()) {
      if (j + 2 > f.size()) break;
      widen(f[j], f[j + 1], xmin, xmax, ymin, ymax);
      j += l.torque ? 3 : 4;
    }
  }
}

void scale_forces(LoadDrawing& d, double span, double& xmin, double& xmax, double& ymin, double& ymax) {
  if (!d.set || !(d.max_force > 0)) return;
  d.force_scale = 0.2 * span / d.max_force;
  d.legend_force = svg::nice_floor(d.max_force);
  for (const std::vector<double>& f : d.frames) {
    std::size_t j = 4 * d.set->springs().size();
    for (const ProcessLoad& l : d.set->loads()) {
      if (j + (l.torque ? 3 : 4) > f.size()) break;
      if (!l.torque)
        widen(f[j] + d.force_scale * f[j + 2], f[j + 1] + d.force_scale * f[j + 3], xmin, xmax, ymin, ymax);
      j += l.torque ? 3 : 4;
    }
  }
}

std::string loads_svg(const LoadDrawing& d, double sw) {
  std::string out;
  if (!d.set) return out;
  for (const SpringDamper& s : d.set->springs()) {
    out += fmt::format("<polyline class=\"spring\" fill=\"none\" stroke=\"#555\" stroke-width=\"{:.4g}\" "
                       "stroke-linejoin=\"round\"><title>{}</title></polyline>\n",
                       0.9 * sw, svg::escape(s.name));
    for (const LoadPoint* p : {&s.a, &s.b})
      if (p->body < 0)
        out += fmt::format("<circle class=\"anchor\" cx=\"{:.6g}\" cy=\"{:.6g}\" r=\"{:.4g}\" fill=\"#444\"/>\n",
                           p->local.x(), p->local.y(), 1.6 * sw);
  }
  for (const ProcessLoad& l : d.set->loads()) {
    if (!l.torque) {
      out += fmt::format("<path class=\"force\" fill=\"none\" stroke=\"#000\" stroke-width=\"{:.4g}\" "
                         "stroke-linejoin=\"round\"><title>{}</title></path>\n",
                         1.2 * sw, svg::escape(l.name));
      continue;
    }
    out += fmt::format("<path class=\"torque\" fill=\"none\" stroke=\"#000\" stroke-width=\"{:.4g}\" "
                       "stroke-linejoin=\"round\"><title>{}</title></path>\n",
                       1.2 * sw, svg::escape(l.name));
    out += fmt::format("<text class=\"torque\" transform=\"scale(1,-1)\" font-size=\"{:.4g}\" fill=\"#000\">"
                       "<tspan>{}: </tspan><tspan></tspan></text>\n",
                       5 * sw, svg::escape(l.name));
  }
  return out;
}

std::string loads_legend(const LoadDrawing& d, double px_per_m) {
  if (!d.set) return {};
  std::string out = "<p id=\"loads-legend\" style=\"color: #555; font-size: 0.9em\">";
  if (!d.set->springs().empty())
    out += "Dark grey zig-zags: springs and dampers between their two ends (a straight line: a damper alone; a dot: a "
           "ground end). ";
  if (d.force_scale > 0) {
    const double px = d.legend_force * d.force_scale * px_per_m;
    out += fmt::format("Black arrows: process forces, from their points, one scale for the whole animation "
                       "<svg class=\"force-scale\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"10\">"
                       "<path d=\"M1 5 H{1:.1f} M{2:.1f} 1 L{1:.1f} 5 L{2:.1f} 9\" fill=\"none\" stroke=\"#000\" "
                       "stroke-width=\"1.5\"/></svg> = {3:.6g} N (largest {4:.4g} N). ",
                       px + 2, px + 1, px - 5, d.legend_force, d.max_force);
  } else {
    bool forces = false;
    for (const ProcessLoad& l : d.set->loads()) forces = forces || !l.torque;
    if (forces) out += "Black arrows: process forces (zero at every frame shown). ";
  }
  if (d.max_torque > 0)
    out += fmt::format("Black arcs: process torques, each about the middle of their link, counter-clockwise positive, "
                       "its sweep 300 deg at the largest |T| = {:.4g} N m. ",
                       d.max_torque);
  out += "</p>\n";
  return out;
}

std::string loads_json(const LoadDrawing& d, double sw) {
  if (!d.set) return {};
  std::string out = ",\n\"springs\": [";
  const auto& springs = d.set->springs();
  for (std::size_t s = 0; s < springs.size(); ++s) out += fmt::format("{}{}", s ? "," : "", springs[s].stiffness > 0 ? 1 : 0);
  out += "], \"loads\": [";
  const auto& loads = d.set->loads();
  for (std::size_t l = 0; l < loads.size(); ++l) out += fmt::format("{}{}", l ? "," : "", loads[l].torque ? 1 : 0);
  out += fmt::format("], \"force_scale\": {:.9g}, \"torque_max\": {:.9g}, \"spring_width\": {:.6g}, "
                     "\"torque_radius\": {:.6g}, \"head\": {:.6g}",
                     d.force_scale, d.max_torque, 2.5 * sw, 7 * sw, 3 * sw);
  return out;
}

std::string loads_frame_json(const std::vector<double>& frame) {
  if (frame.empty()) return {};
  std::string out = ",[";
  for (std::size_t i = 0; i < frame.size(); ++i) out += fmt::format("{}{:.7g}", i ? "," : "", frame[i]);
  return out + "]";
}

const char* loads_script() {
  return R"JS(    if (D.springs && f.length > 2 + D.links.length + D.plates.length) {  // f's last entry: springs, loads
      const q = f[f.length - 1];
      let j = 0;
      const springs = document.querySelectorAll('#anim-links polyline.spring');
      const forces = document.querySelectorAll('#anim-links path.force');
      const torques = document.querySelectorAll('#anim-links path.torque');
      const labels = document.querySelectorAll('#anim-links text.torque');
      D.springs.forEach(function (zig, i) {
        const ax = q[j], ay = q[j + 1], bx = q[j + 2], by = q[j + 3], dx = bx - ax, dy = by - ay;
        const len = Math.hypot(dx, dy) || 1, nx = -dy / len, ny = dx / len, pts = [ax + ',' + ay];
        j += 4;
        for (let m = 0; zig && m <= 12; ++m) {  // 12 half-coils over the middle 70 %
          const s = 0.15 + 0.7 * m / 12, w = Math.min(D.spring_width, 0.2 * len);
          const o = m === 0 || m === 12 ? 0 : (m % 2 ? 1 : -1) * w;
          pts.push((ax + s * dx + o * nx) + ',' + (ay + s * dy + o * ny));
        }
        pts.push(bx + ',' + by);
        springs[i].setAttribute('points', pts.join(' '));
      });
      let nf = 0, nt = 0;
      D.loads.forEach(function (torque) {
        const x = q[j], y = q[j + 1];
        if (!torque) {
          const fx = q[j + 2] * D.force_scale, fy = q[j + 3] * D.force_scale, len = Math.hypot(fx, fy);
          j += 4;
          let d = 'M' + x + ' ' + y;
          if (len > 0) {
            const h = Math.min(D.head, 0.5 * len), ux = fx / len, uy = fy / len, tx = x + fx, ty = y + fy;
            d += ' L' + tx + ' ' + ty + ' M' + (tx - h * ux - 0.5 * h * uy) + ' ' + (ty - h * uy + 0.5 * h * ux) +
                 ' L' + tx + ' ' + ty + ' L' + (tx - h * ux + 0.5 * h * uy) + ' ' + (ty - h * uy - 0.5 * h * ux);
          }
          forces[nf++].setAttribute('d', d);
          return;
        }
        const T = q[j + 2], r = D.torque_radius;
        j += 3;
        const sweep = D.torque_max > 0 ? 300 * T / D.torque_max * Math.PI / 180 : 0;
        const ex = x + r * Math.cos(sweep), ey = y + r * Math.sin(sweep);
        let d = 'M' + (x + r) + ' ' + y;
        if (sweep !== 0) {  // the arc from angle 0 to the sweep, then its head along the tangent
          const sg = sweep > 0 ? 1 : -1, tx = -Math.sin(sweep) * sg, ty = Math.cos(sweep) * sg, h = D.head;
          d += ' A' + r + ' ' + r + ' 0 ' + (Math.abs(sweep) > Math.PI ? 1 : 0) + ' ' + (sg > 0 ? 1 : 0) + ' ' + ex +
               ' ' + ey + ' M' + (ex - h * tx - 0.5 * h * ty) + ' ' + (ey - h * ty + 0.5 * h * tx) + ' L' + ex + ' ' +
               ey + ' L' + (ex - h * tx + 0.5 * h * ty) + ' ' + (ey - h * ty - 0.5 * h * tx);
        }
        torques[nt].setAttribute('d', d);
        labels[nt].setAttribute('x', x + 1.2 * r); labels[nt].setAttribute('y', -(y + 1.2 * r));
        labels[nt++].lastChild.textContent = T.toPrecision(4) + ' N m';
      });
    }
)JS";
}

}  // namespace flexlink
