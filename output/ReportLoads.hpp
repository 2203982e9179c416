#pragma once
// The process loads, springs and dampers of a mechanism (loads/LoadSet.hpp) in the animation of
// report.html: each spring-damper as a zig-zag between its two ends (a straight line for a damper
// without stiffness; a ground end stays where the scene puts it), each process force as an arrow
// from its point, its length proportional to the force at the frame (one scale for the whole
// report, stated in a legend), each torque as an arc about the middle of its link (the origin of a
// rigid body) whose sweep is proportional to the torque, counter-clockwise positive, with its value.
//
// Nothing is computed a second time: a frame's numbers are the run's rigid state at that step, the
// points placed by LoadSet::position on the bodies' motion (RigidState::body) and the values of
// the loads as the run evaluated them (RigidState::applied). A scene without loads or springs
// draws nothing of this (its report is unchanged).
#include <string>
#include <vector>

#include "loads/LoadSet.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

// One frame's numbers, in this order: per spring its two ends (ax, ay, bx, by; m), then per process
// load its point and its force (x, y, Fx, Fy; m, N, global) or its point and its torque (x, y, T;
// m, N m). Empty without loads.
std::vector<double> load_frame(const LoadSet* set, const RigidState& rigid);

struct LoadDrawing {
  const LoadSet* set = nullptr;  // nullptr: nothing to draw
  std::vector<std::vector<double>> frames;  // load_frame() of every animation frame
  double max_force = 0, max_torque = 0;     // N, N m: the largest over the frames
  double force_scale = 0;                   // m of drawing per N
  double legend_force = 0;                  // N: the legend's arrow (a 1-2-5 number)
};

// The drawing of the frames' numbers (set nullptr or empty: nothing).
LoadDrawing load_drawing(const LoadSet* set, std::vector<std::vector<double>> frames);
// Widens the box to every spring end and load point at every frame.
void load_extents(const LoadDrawing& d, double& xmin, double& xmax, double& ymin, double& ymax);
// Chooses the force scale (the largest force as a fifth of `span`, m) and widens the box to the
// arrows' tips.
void scale_forces(LoadDrawing& d, double span, double& xmin, double& xmax, double& ymin, double& ymax);
// The SVG elements (set by the script at every frame), stroke width sw: <polyline class="spring">
// per spring, a fixed <circle class="anchor"> at each ground end, <path class="force"> per force,
// <path class="torque"> and <text class="torque"> per torque.
std::string loads_svg(const LoadDrawing& d, double sw);
// The legend under the animation; px_per_m: the animation's pixels per metre.
std::string loads_legend(const LoadDrawing& d, double px_per_m);
// The data for the script: `,\n"springs": [...], "loads": [...], ...` (after "plates").
std::string loads_json(const LoadDrawing& d, double sw);
// A frame's numbers for the script: `,[...]` (after the frame's links and plates; empty: nothing).
std::string loads_frame_json(const std::vector<double>& frame);
// The script's part that draws a frame `f` of the data `D` (inside draw()).
const char* loads_script();

}  // namespace flexlink
