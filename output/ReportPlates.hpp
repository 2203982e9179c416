#pragma once
// The rigid bodies of a `type: linkage` (its plates: bodies of three or more points) for the
// animation of report.html: each plate is the polygon of its points in the order the scene lists
// them, drawn in its body frame and moved by the body's pose at every frame.
#include <Eigen/Core>

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "mechanisms/Mechanism.hpp"

namespace flexlink {

struct ReportPlates {
  std::vector<std::string> names;
  std::vector<std::vector<Eigen::Vector2d>> outline;     // per plate: its points in its frame (m)
  std::vector<std::vector<std::array<double, 3>>> pose;  // per frame, per plate: x, y (m), phi (rad)
};

// The plates of `m` (none unless it is a Linkage with rigid bodies) at the frames' (t, drive angle)
// pairs. Call after the run (the poses continue the linkage's position from its last solution).
ReportPlates report_plates(const Mechanism& m, const std::vector<std::pair<double, double>>& frames);

// Widens the box to every plate's points at every frame.
void plate_extents(const ReportPlates& plates, double& xmin, double& xmax, double& ymin, double& ymax);
// One <polygon class="plate"> per plate (its points set by the animation script), stroke width sw.
std::string plates_svg(const ReportPlates& plates, double sw);
// The outlines for the script: [x0,y0,x1,y1,...] per plate, comma-separated.
std::string plates_outline_json(const ReportPlates& plates);

// The ground, fixed in the animation: each guide (a line and a hatched band under it, from the
// guide's two ends) and each pivot (a triangle on a hatched base), stroke width sw.
std::string ground_svg(const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& guides,
                       const std::vector<Eigen::Vector2d>& pivots, double sw);

}  // namespace flexlink
