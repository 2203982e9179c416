#pragma once
// The prescribed motion of a mechanism's input link: theta(t), theta'(t), theta''(t). Every
// mechanism reads its `drive:` map through make_drive_law(), so all of them know the same laws:
//   constant_acceleration  theta = theta0 + omega0 t + alpha t^2 / 2   (the seed's; the default)
//   constant_speed         theta = theta0 + omega t
//   spin_up                theta' = (Os/Ts) [t - (Ts/2pi) sin(2pi t/Ts)] for t <= Ts, then Os
//   table                  theta(t) through tabulated (t_i, theta_i), a C2 cubic B-spline
// The elastic loads are built from theta'' (rigid inertia) and its history, so theta, theta' and
// theta'' must be continuous in time; a law that breaks this at one of its breakpoints is refused
// when the scene is read (check_continuity()).
#include <memory>
#include <string>
#include <vector>

#include "core/SceneReader.hpp"

namespace flexlink {

struct DriveValue {
  double t = 0;      // s, the time the value belongs to
  double theta = 0;  // rad
  double omega = 0;  // rad/s
  double alpha = 0;  // rad/s^2
};

class DriveLaw {
 public:
  virtual ~DriveLaw() = default;

  // One line, e.g. "constant_speed (theta0 = 0 deg, omega = 150 rad/s)".
  virtual std::string describe() const = 0;
  // The input link's angle, speed and acceleration at time t >= 0 (s). Throws KinematicsError
  // naming t when the law is not defined there (a table that ends before t).
  virtual DriveValue at(double t) const = 0;  // result.t = t
  // Times (s) where the law changes formula: the end of a ramp, the interior knots of a spline.
  // Empty for laws given by one formula.
  virtual std::vector<double> breakpoints() const { return {}; }
};

// The laws from plain values (angles in rad, times in s); make_drive_law() reads them from YAML.
std::unique_ptr<DriveLaw> constant_acceleration_law(double theta0, double omega0, double alpha);
std::unique_ptr<DriveLaw> constant_speed_law(double theta0, double omega);
std::unique_ptr<DriveLaw> spin_up_law(double theta0, double speed, double ramp_time);
// times strictly increasing, times[0] <= 0, at least 4 points; `linear` joins them by straight lines.
std::unique_ptr<DriveLaw> table_law(std::vector<double> times, std::vector<double> theta, bool linear = false);

// Compares theta, theta' and theta'' just before and just after every breakpoint; returns "" when
// all three are continuous, else one sentence naming the quantity, the time and the jump.
std::string check_continuity(const DriveLaw& law);

// Reads a `drive:` map. `law:` is optional and defaults to constant_acceleration, whose keys
// theta0_deg, omega0, alpha keep the seed's meaning. A discontinuous law is an InputError.
std::unique_ptr<DriveLaw> make_drive_law(const SceneNode& drive);

}  // namespace flexlink
