#pragma once
// Toggle and lock-up between the computed instants. The mechanisms refuse a toggle position only
// at the instants they are evaluated at (|sin(theta3 - theta2)| or |cos phi| below 1e-6), so a
// linkage that passes a change point between two steps would run on with unbounded hinge forces
// (a four-bar at a change point between samples: 3.3e5 N at one step count, under 1 N at another).
//
// MotionWatch follows the mechanism's signed toggle measure g (Mechanism::toggle_measure, the only
// thing it asks of the mechanism) at every computed instant:
//   four_bar      g = sin(theta3 - theta2)  (coupler and rocker aligned at g = 0)
//   slider_crank  g = cos(theta_rod)         (rod perpendicular to the horizontal guide)
//   quick_return  g = cos(theta_link)        (ram link perpendicular to the ram's guide)
//   linkage       g = det(Js) / prod |Js e_j| (the constraint Jacobian, Hadamard-normalised)
// and looks between instants: a sign change of g is bracketed by bisection, a local minimum of |g|
// over three instants is searched by golden section; the mechanism is evaluated there, which
// throws its KinematicsError (with the crank angle and time) when the linkage cannot assemble or
// is at a toggle; the message then names the computed instants that bracket it.
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

class MotionWatch {
 public:
  explicit MotionWatch(const Mechanism& mechanism);
  // The rigid state of the next computed instant, in increasing time. Throws KinematicsError.
  void observe(const RigidState& state);

  // The toggle measure of a state; NaN for a mechanism without one.
  double measure(const RigidState& state) const;
  // False for a mechanism without a toggle measure (then observe() does nothing).
  bool active() const { return active_; }

 private:
  double measure_at(double t) const;      // evaluates the mechanism at t
  void bisect(double a, double b) const;  // g(a), g(b) of opposite signs
  void golden(double a, double b) const;  // minimum of |g| in [a, b]
  [[noreturn]] void report(double t, double a, double b) const;

  const Mechanism& mechanism_;
  bool active_ = false;  // the mechanism gives a toggle measure
  int seen_ = 0;
  double t1_ = 0, g1_ = 0, t2_ = 0, g2_ = 0;  // the previous instant and the one before it
};

}  // namespace flexlink
