#pragma once
// A rod from a moving pin P to a slider B that runs on a straight guide parallel to the global x
// axis at height y = offset; the slider is a point mass, the guide frictionless. Closed-form rigid
// kinematics on either assembly branch and the rod's and slider's rigid reactions. The slider-crank
// is this dyad on a crank pin; the quick-return uses it for its ram.
#include <Eigen/Core>

#include <cmath>

#include "mechanisms/Mechanism.hpp"

namespace flexlink {

// Position, velocity and acceleration of a point in the global frame.
struct PointMotion {
  Eigen::Vector2d p = Eigen::Vector2d::Zero(), v = Eigen::Vector2d::Zero(), a = Eigen::Vector2d::Zero();
};

struct SliderDyadKinematics {
  double phi = 0, omega = 0, alpha = 0;  // rod chord angle P -> B, its rate and acceleration
  PointMotion slider;                    // B; slider.p.y() = offset
};

struct SliderDyadReactions {
  Eigen::Vector2d pin;     // force on the rod at P by whatever carries P (N, global)
  Eigen::Vector2d slider;  // force on the slider by the rod at B
  double guide = 0;        // force on the slider by the guide, along global y
};

class SliderDyad {
 public:
  // side = +1: B to the right of P (cos phi > 0), -1: to the left.
  SliderDyad(double rod_length, double offset, int side);

  double rod_length() const { return l_; }
  double offset() const { return e_; }
  int side() const { return side_; }

  // Throws KinematicsError naming the mechanism's input angle (rad) and t when the rod cannot
  // reach the guide or stands perpendicular to it (the slider force is then unbounded).
  SliderDyadKinematics kinematics(const PointMotion& pin, double input_angle, double t) const;
  // The dyad's toggle measure cos(phi): 0 where the rod stands perpendicular to the guide, of the
  // branch's sign (side) elsewhere (Mechanism::toggle_measure).
  static double toggle_measure(const SliderDyadKinematics& k) { return std::cos(k.phi); }

  // Rigid reactions from the rod's inertia resultant about P (inertia_resultant of its element,
  // with the rod's LinkMotion, weight included) and the slider's mass under gravity g: rod about P,
  // rod forces, slider forces.
  // `slider_load`: an applied force on the slider (global, N; a process load, a spring).
  SliderDyadReactions reactions(const SliderDyadKinematics& k, const InertiaResultant& rod, double slider_mass,
                                const Eigen::Vector2d& gravity = Eigen::Vector2d::Zero(),
                                const Eigen::Vector2d& slider_load = Eigen::Vector2d::Zero()) const;

 private:
  double l_, e_;
  int side_;
};

}  // namespace flexlink
