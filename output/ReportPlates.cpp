#include "output/ReportPlates.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "mechanisms/Linkage.hpp"
#include "output/ReportSvg.hpp"

namespace flexlink {

ReportPlates report_plates(const Mechanism& m, const std::vector<std::pair<double, double>>& frames) {
  ReportPlates out;
  const auto* lk = dynamic_cast<const Linkage*>(&m);
  if (!lk) return out;
  const LinkageKinematics& kin = lk->kinematics();
  std::vector<int> bodies;
  for (int i = 0; i < kin.body_count(); ++i) {
    const LinkageBody& b = kin.spec().bodies[i];
    if (b.kind != LinkageBodyKind::body) continue;
    bodies.push_back(i);
    out.names.push_back(b.name);
    std::vector<Eigen::Vector2d> local;
    for (const std::string& p : b.points) local.push_back(kin.local_point(i, p));
    out.outline.push_back(std::move(local));
  }
  if (bodies.empty()) return out;
  for (const auto& [t, theta] : frames) {
    const LinkagePose pose = kin.pose(DriveValue{t, theta, 0.0, 0.0}, t);
    std::vector<std::array<double, 3>> at;
    for (int i : bodies) at.push_back({pose.q[3 * i], pose.q[3 * i + 1], pose.q[3 * i + 2]});
    out.pose.push_back(std::move(at));
  }
  return out;
}

void plate_extents(const ReportPlates& plates, double& xmin, double& xmax, double& ymin, double& ymax) {
  for (const auto& frame : plates.pose)
    for (std::size_t p = 0; p < frame.size(); ++p)
      for (const Eigen::Vector2d& v : plates.outline[p]) {
        const double c = std::cos(frame[p][2]), s = std::sin(frame[p][2]);
        const double x = frame[p][0] + c * v.x() - s * v.y(), y = frame[p][1] + s * v.x() + c * v.y();
        xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
      }
}

std::string plates_svg(const ReportPlates& plates, double sw) {
  std::string out;
  for (const std::string& name : plates.names)
    out += fmt::format("<polygon class=\"plate\" fill=\"#c9d7e8\" fill-opacity=\"0.75\" stroke=\"#345\" "
                       "stroke-width=\"{:.4g}\" stroke-linejoin=\"round\"><title>{}</title></polygon>\n",
                       0.8 * sw, svg::escape(name));
  return out;
}

std::string plates_outline_json(const ReportPlates& plates) {
  std::string out;
  for (std::size_t p = 0; p < plates.outline.size(); ++p) {
    out += p ? ",[" : "[";
    for (std::size_t v = 0; v < plates.outline[p].size(); ++v)
      out += fmt::format("{}{:.9g},{:.9g}", v ? "," : "", plates.outline[p][v].x(), plates.outline[p][v].y());
    out += "]";
  }
  return out;
}

std::string ground_svg(const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& guides,
                       const std::vector<Eigen::Vector2d>& pivots, double sw) {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  for (const auto& [a, c] : guides) {
    const Eigen::Vector2d u = (c - a).normalized(), nrm(-u.y(), u.x());
    const Eigen::Vector2d a2 = a - 3.5 * sw * nrm, c2 = c - 3.5 * sw * nrm;
    fmt::format_to(out,
                   "<line class=\"guide\" x1=\"{:.6g}\" y1=\"{:.6g}\" x2=\"{:.6g}\" y2=\"{:.6g}\" stroke=\"#666\" "
                   "stroke-width=\"{:.4g}\"/>\n",
                   a2.x(), a2.y(), c2.x(), c2.y(), 0.8 * sw);
    const double length = (c - a).norm();
    for (double s = 0; s <= length; s += 4 * sw) {
      const Eigen::Vector2d p = a2 + s * u, q = p - 2.5 * sw * (nrm + u);
      fmt::format_to(out, "<line class=\"hatch\" x1=\"{:.6g}\" y1=\"{:.6g}\" x2=\"{:.6g}\" y2=\"{:.6g}\" "
                          "stroke=\"#999\" stroke-width=\"{:.4g}\"/>\n", p.x(), p.y(), q.x(), q.y(), 0.5 * sw);
    }
  }
  for (const Eigen::Vector2d& p : pivots) {
    const double h = 6 * sw;
    fmt::format_to(out,
                   "<path class=\"ground\" d=\"M{0:.6g} {1:.6g} L{2:.6g} {3:.6g} L{4:.6g} {3:.6g} Z M{5:.6g} {3:.6g} "
                   "L{6:.6g} {3:.6g}\" fill=\"#eee\" stroke=\"#444\" stroke-width=\"{7:.4g}\"/>\n",
                   p.x(), p.y(), p.x() - 0.6 * h, p.y() - h, p.x() + 0.6 * h, p.x() - 0.9 * h, p.x() + 0.9 * h, 0.8 * sw);
    for (int i = 0; i < 5; ++i) {
      const double x = p.x() - 0.9 * h + 0.45 * h * i;
      fmt::format_to(out, "<line class=\"hatch\" x1=\"{:.6g}\" y1=\"{:.6g}\" x2=\"{:.6g}\" y2=\"{:.6g}\" "
                          "stroke=\"#999\" stroke-width=\"{:.4g}\"/>\n", x, p.y() - h, x - 0.35 * h, p.y() - 1.35 * h, 0.5 * sw);
    }
  }
  return fmt::to_string(b);
}

}  // namespace flexlink
