#include "analyses/MotionWatch.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/Error.hpp"

namespace flexlink {

namespace {
// The mechanisms' own toggle thresholds (FourBar.cpp kToggleSine, SliderDyad.cpp kToggleCosine).
constexpr double kToggle = 1e-6;
}  // namespace

MotionWatch::MotionWatch(const Mechanism& mechanism) : mechanism_(mechanism) {
  // The measure at the start (the mechanism has been checked to assemble there): NaN = none.
  active_ = !std::isnan(mechanism.toggle_measure(mechanism.drive().at(0.0)));
}

double MotionWatch::measure(const RigidState& s) const {
  if (!active_) return std::numeric_limits<double>::quiet_NaN();
  return mechanism_.toggle_measure({s.t, s.drive_angle, s.drive_speed, s.drive_acceleration});
}

double MotionWatch::measure_at(double t) const {
  // Throws the mechanism's KinematicsError at a toggle or where it cannot assemble.
  return mechanism_.toggle_measure(mechanism_.drive().at(t));
}

void MotionWatch::report(double t, double a, double b) const {
  const double angle = mechanism_.drive().at(t).theta * 180.0 / std::numbers::pi;
  throw KinematicsError(fmt::format(
      "the {} passes a toggle position at crank angle {:.6g} deg (t = {:.9g} s), between the computed "
      "instants t = {:.9g} s and {:.9g} s: the hinge forces are unbounded there",
      mechanism_.type(), angle, t, a, b));
}

void MotionWatch::bisect(double a, double b) const {
  double ga = measure_at(a);
  for (int i = 0; i < 200 && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++i) {
    const double m = 0.5 * (a + b);
    const double gm = measure_at(m);
    if (std::abs(gm) < kToggle) report(m, a, b);
    if ((gm < 0) == (ga < 0)) a = m, ga = gm;
    else b = m;
  }
  report(0.5 * (a + b), a, b);
}

void MotionWatch::golden(double a, double b) const {
  const double lo = a, hi = b;
  const double r = (std::sqrt(5.0) - 1) / 2;
  double c = b - r * (b - a), d = a + r * (b - a);
  double gc = std::abs(measure_at(c)), gd = std::abs(measure_at(d));
  for (int i = 0; i < 120 && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++i) {
    if (std::min(gc, gd) < kToggle) report(gc < gd ? c : d, lo, hi);
    if (gc < gd) b = d, d = c, gd = gc, c = b - r * (b - a), gc = std::abs(measure_at(c));
    else a = c, c = d, gc = gd, d = a + r * (b - a), gd = std::abs(measure_at(d));
  }
  if (std::min(gc, gd) < kToggle) report(gc < gd ? c : d, lo, hi);
}

void MotionWatch::observe(const RigidState& state) {
  if (!active_) return;
  const double t = state.t, g = measure(state);
  if (seen_ >= 1 && g != 0 && g1_ != 0 && (g < 0) != (g1_ < 0)) {
    try {
      bisect(t1_, t);
    } catch (const KinematicsError& e) {
      throw KinematicsError(fmt::format("{} (found between the computed instants t = {:.9g} s and {:.9g} s)",
                                        e.what(), t1_, t));
    }
  }
  if (seen_ >= 2 && std::abs(g1_) <= std::abs(g2_) && std::abs(g1_) <= std::abs(g)) {
    try {
      golden(t2_, t);
    } catch (const KinematicsError& e) {
      const std::string what = e.what();
      if (what.find("between the computed instants") != std::string::npos) throw;
      throw KinematicsError(fmt::format("{} (found between the computed instants t = {:.9g} s and {:.9g} s)", what,
                                        t2_, t));
    }
  }
  t2_ = t1_, g2_ = g1_, t1_ = t, g1_ = g;
  ++seen_;
}

}  // namespace flexlink
