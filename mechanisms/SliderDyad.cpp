#include "mechanisms/SliderDyad.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/Error.hpp"

namespace flexlink {

namespace {
// Below this |cos phi| the rod is treated as perpendicular to the guide (toggle): the slider
// force grows as 1/cos phi.
constexpr double kToggleCosine = 1e-6;
}  // namespace

SliderDyad::SliderDyad(double rod_length, double offset, int side) : l_(rod_length), e_(offset), side_(side) {}

SliderDyadKinematics SliderDyad::kinematics(const PointMotion& pin, double input_angle, double t) const {
  auto where = [&] { return fmt::format("crank angle {:.6g} deg (t = {:.6g} s)", input_angle * 180 / std::numbers::pi, t); };
  // l sin(phi) = offset - P.y  (B on the guide); cos(phi) from the branch.
  const double sin_phi = (e_ - pin.p.y()) / l_;
  if (!(std::abs(sin_phi) <= 1.0))
    throw KinematicsError(fmt::format("the rod cannot reach the slider guide at {}: the pin is {:.6g} m from the "
                                      "guide, the rod is {:.6g} m long",
                                      where(), std::abs(e_ - pin.p.y()), l_));
  const double cos_phi = side_ * std::sqrt(std::max(0.0, 1.0 - sin_phi * sin_phi));
  if (std::abs(cos_phi) < kToggleCosine)
    throw KinematicsError(fmt::format("the rod stands perpendicular to the slider guide at {} (cos phi = {:.3g}): the "
                                      "slider force is unbounded",
                                      where(), cos_phi));
  SliderDyadKinematics k;
  k.phi = std::atan2(sin_phi, cos_phi);
  const Eigen::Vector2d e(cos_phi, sin_phi), n(-sin_phi, cos_phi);
  // d/dt: l cos(phi) phi' = -P'.y ;  l cos(phi) phi'' - l sin(phi) phi'^2 = -P''.y
  k.omega = -pin.v.y() / (l_ * cos_phi);
  k.alpha = (-pin.a.y() + l_ * sin_phi * k.omega * k.omega) / (l_ * cos_phi);
  k.slider.p = pin.p + l_ * e;
  k.slider.p.y() = e_;  // exact on the guide
  k.slider.v = pin.v + l_ * k.omega * n;
  k.slider.a = pin.a + l_ * (k.alpha * n - k.omega * k.omega * e);
  return k;
}

SliderDyadReactions SliderDyad::reactions(const SliderDyadKinematics& k, const InertiaResultant& rod,
                                          double slider_mass, const Eigen::Vector2d& gravity,
                                          const Eigen::Vector2d& slider_load) const {
  const Eigen::Vector2d e(std::cos(k.phi), std::sin(k.phi));
  const Eigen::Vector2d a = k.slider.a - gravity;  // the slider's weight m_s g with its d'Alembert load
  // What the rod and the guide must apply to the slider: m_s (a_B - g) - F_applied.
  const Eigen::Vector2d need(slider_mass * a.x() - slider_load.x(), slider_mass * a.y() - slider_load.y());
  SliderDyadReactions r;
  // Slider along the guide: F_B.x + F_applied.x - m_s (a_B.x - g.x) = 0.
  r.slider.x() = need.x();
  // Rod about P: (l e) x (-F_B) + D.moment = 0  ->  e.x F_B.y = e.y F_B.x + D.moment / l.
  r.slider.y() = (e.y() * r.slider.x() + rod.moment_about_start / l_) / e.x();
  // Slider across the guide: F_B.y + N + F_applied.y - m_s (a_B.y - g.y) = 0.
  r.guide = need.y() - r.slider.y();
  // Rod forces: F_P - F_B + D.force = 0.
  r.pin = r.slider - rod.force;
  return r;
}

}  // namespace flexlink
