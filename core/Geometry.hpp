#pragma once
// Planar geometry helpers, the one place they are defined: the z component of a 2-D cross product,
// the unit vector at an angle, the vector turned +90 deg, and the rotation matrix.
#include <Eigen/Core>

#include <cmath>

namespace flexlink {

// a x b (z component): positive when b is counter-clockwise from a.
inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
// (cos angle, sin angle).
inline Eigen::Vector2d unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
// a turned +90 deg (counter-clockwise): the chord frame's y axis from its x axis.
inline Eigen::Vector2d perp(const Eigen::Vector2d& a) { return {-a.y(), a.x()}; }
// Rotation by `angle` (counter-clockwise): columns unit(angle), perp(unit(angle)).
inline Eigen::Matrix2d rotation(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

}  // namespace flexlink
