#include "mechanisms/DriveLaw.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <unsupported/Eigen/Splines>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/Error.hpp"

namespace flexlink {

namespace {

constexpr double kPi = std::numbers::pi;
double radians(double deg) { return deg * kPi / 180.0; }
double degrees(double rad) { return rad * 180.0 / kPi; }

class ConstantAccelerationLaw final : public DriveLaw {
 public:
  ConstantAccelerationLaw(double theta0, double omega0, double alpha)
      : theta0_(theta0), omega0_(omega0), alpha_(alpha) {}
  std::string describe() const override {
    return fmt::format("constant_acceleration (theta0 = {:g} deg, omega0 = {:g} rad/s, alpha = {:g} rad/s^2)",
                       degrees(theta0_), omega0_, alpha_);
  }
  DriveValue at(double t) const override {
    return {t, theta0_ + omega0_ * t + 0.5 * alpha_ * t * t, omega0_ + alpha_ * t, alpha_};
  }

 private:
  double theta0_, omega0_, alpha_;
};

class ConstantSpeedLaw final : public DriveLaw {
 public:
  ConstantSpeedLaw(double theta0, double omega) : theta0_(theta0), omega_(omega) {}
  std::string describe() const override {
    return fmt::format("constant_speed (theta0 = {:g} deg, omega = {:g} rad/s)", degrees(theta0_), omega_);
  }
  DriveValue at(double t) const override { return {t, theta0_ + omega_ * t, omega_, 0.0}; }

 private:
  double theta0_, omega_;
};

// theta'' = (Os/Ts)(1 - cos(2 pi t/Ts)) on [0, Ts]: starts and ends with zero acceleration and
// zero jerk, so theta, theta', theta'' and theta''' are continuous at Ts.
class SpinUpLaw final : public DriveLaw {
 public:
  SpinUpLaw(double theta0, double speed, double ramp_time) : theta0_(theta0), speed_(speed), ramp_(ramp_time) {}
  std::string describe() const override {
    return fmt::format("spin_up (theta0 = {:g} deg, speed = {:g} rad/s reached at ramp_time = {:g} s)",
                       degrees(theta0_), speed_, ramp_);
  }
  DriveValue at(double t) const override {
    if (t >= ramp_) return {t, theta0_ + speed_ * (0.5 * ramp_ + (t - ramp_)), speed_, 0.0};
    const double k = speed_ / ramp_, w = 2 * kPi / ramp_;
    return {t, theta0_ + k * (0.5 * t * t + (std::cos(w * t) - 1.0) / (w * w)), k * (t - std::sin(w * t) / w),
            k * (1.0 - std::cos(w * t))};
  }
  std::vector<double> breakpoints() const override { return {ramp_}; }

 private:
  double theta0_, speed_, ramp_;
};

// Tabulated theta(t): a cubic B-spline interpolating the points (Eigen's SplineFitting, knots by
// averaging of the parameters, Piegl & Tiller, The NURBS Book, 1997, eq. 9.8), which is C2 at its
// interior knots; or, refused by check_continuity(), the piecewise-linear interpolant.
class TableLaw final : public DriveLaw {
 public:
  using Spline = Eigen::Spline<double, 1, 3>;
  TableLaw(std::vector<double> times, std::vector<double> theta, bool linear)
      : t_(std::move(times)), theta_(std::move(theta)), linear_(linear) {
    span_ = t_.back() - t_.front();
    if (!linear_) {
      const Eigen::Index n = static_cast<Eigen::Index>(t_.size());
      Eigen::Matrix<double, 1, Eigen::Dynamic> pts(1, n);
      Eigen::Matrix<double, 1, Eigen::Dynamic> u(1, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        pts(0, i) = theta_[i];
        u(0, i) = (t_[i] - t_.front()) / span_;
      }
      spline_ = Eigen::SplineFitting<Spline>::Interpolate(pts, 3, u);
    }
  }
  std::string describe() const override {
    return fmt::format("table ({} points on [{:g}, {:g}] s, {})", t_.size(), t_.front(), t_.back(),
                       linear_ ? "linear" : "cubic_spline");
  }
  DriveValue at(double t) const override {
    if (t < t_.front() || t > t_.back() + 1e-12 * std::max(1.0, std::abs(t_.back())))
      throw KinematicsError(fmt::format("the drive table covers [{:g}, {:g}] s but the motion needs t = {:.9g} s",
                                        t_.front(), t_.back(), t));
    if (linear_) {
      std::size_t k = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin();
      k = std::clamp<std::size_t>(k, 1, t_.size() - 1);
      const double slope = (theta_[k] - theta_[k - 1]) / (t_[k] - t_[k - 1]);
      return {t, theta_[k - 1] + slope * (t - t_[k - 1]), slope, 0.0};
    }
    const double u = std::clamp((t - t_.front()) / span_, 0.0, 1.0);
    const auto d = spline_.derivatives(u, 2);
    return {t, d(0, 0), d(0, 1) / span_, d(0, 2) / (span_ * span_)};
  }
  std::vector<double> breakpoints() const override {
    std::vector<double> out;
    if (linear_) {
      out.assign(t_.begin() + 1, t_.end() - 1);
    } else {
      const auto& knots = spline_.knots();
      for (Eigen::Index i = 4; i + 4 < knots.size(); ++i) out.push_back(t_.front() + knots(i) * span_);
    }
    return out;
  }

 private:
  std::vector<double> t_, theta_;
  bool linear_;
  double span_ = 0;
  Spline spline_;
};

}  // namespace

std::string check_continuity(const DriveLaw& law) {
  for (const double tb : law.breakpoints()) {
    if (tb <= 0) continue;
    // Differences across tb over 2d and 4d: a continuous quantity changes in proportion to the
    // width (2 D(d) - D(2d) -> 0 like d^2), a jump J does not (2 J - J = J). The extrapolated
    // jump is compared with the size of the quantity, so steep but smooth laws pass.
    const double d = 1e-9 * std::max(1.0, std::abs(tb));
    const DriveValue a1 = law.at(tb - d), b1 = law.at(tb + d), a2 = law.at(tb - 2 * d), b2 = law.at(tb + 2 * d);
    const struct {
      const char* name;
      double left, right, left2, right2;
    } q[3] = {{"theta", a1.theta, b1.theta, a2.theta, b2.theta},
              {"theta'", a1.omega, b1.omega, a2.omega, b2.omega},
              {"theta''", a1.alpha, b1.alpha, a2.alpha, b2.alpha}};
    for (const auto& x : q) {
      const double jump = 2 * (x.right - x.left) - (x.right2 - x.left2);
      if (std::abs(jump) > 1e-6 * (1.0 + std::abs(x.left) + std::abs(x.right)))
        return fmt::format(
            "{} jumps at t = {:.9g} s (from {:.9g} to {:.9g}); the rigid inertia loads need theta, theta' and "
            "theta'' continuous in time",
            x.name, tb, x.left, x.right);
    }
  }
  return "";
}

std::unique_ptr<DriveLaw> constant_acceleration_law(double theta0, double omega0, double alpha) {
  return std::make_unique<ConstantAccelerationLaw>(theta0, omega0, alpha);
}
std::unique_ptr<DriveLaw> constant_speed_law(double theta0, double omega) {
  return std::make_unique<ConstantSpeedLaw>(theta0, omega);
}
std::unique_ptr<DriveLaw> spin_up_law(double theta0, double speed, double ramp_time) {
  return std::make_unique<SpinUpLaw>(theta0, speed, ramp_time);
}
std::unique_ptr<DriveLaw> table_law(std::vector<double> times, std::vector<double> theta, bool linear) {
  return std::make_unique<TableLaw>(std::move(times), std::move(theta), linear);
}

std::unique_ptr<DriveLaw> make_drive_law(const SceneNode& d) {
  const std::string law =
      d.choice("law", "constant_acceleration", {"constant_acceleration", "constant_speed", "spin_up", "table"});
  std::unique_ptr<DriveLaw> out;
  if (law == "constant_acceleration") {
    d.allow({"law", "theta0_deg", "omega0", "alpha"});
    out = std::make_unique<ConstantAccelerationLaw>(d.number("theta0_deg", 0) * kPi / 180.0,
                                                    d.number("omega0", 0), d.number("alpha", 0));
  } else if (law == "constant_speed") {
    d.allow({"law", "theta0_deg", "omega"});
    out = std::make_unique<ConstantSpeedLaw>(radians(d.number("theta0_deg", 0)), d.at("omega").number());
  } else if (law == "spin_up") {
    d.allow({"law", "theta0_deg", "speed", "ramp_time"});
    out = std::make_unique<SpinUpLaw>(radians(d.number("theta0_deg", 0)), d.at("speed").number(),
                                      d.at("ramp_time").positive());
  } else {
    d.allow({"law", "times", "theta_deg", "interpolation"});
    const bool linear = d.choice("interpolation", "cubic_spline", {"cubic_spline", "linear"}) == "linear";
    std::vector<double> times, theta;
    for (const SceneNode& x : d.at("times").items()) times.push_back(x.number());
    const SceneNode theta_node = d.at("theta_deg");
    for (const SceneNode& x : theta_node.items()) theta.push_back(radians(x.number()));
    if (times.size() != theta.size())
      theta_node.fail(fmt::format("has {} values but times has {}", theta.size(), times.size()));
    if (times.size() < 4) d.at("times").fail("a cubic spline through the table needs at least 4 points");
    for (std::size_t i = 1; i < times.size(); ++i)
      if (!(times[i] > times[i - 1])) d.at("times").items()[i].fail("times must increase strictly");
    if (times.front() > 0) d.at("times").items()[0].fail("the table must start at t <= 0");
    out = std::make_unique<TableLaw>(std::move(times), std::move(theta), linear);
  }
  if (const std::string problem = check_continuity(*out); !problem.empty())
    d.fail("drive law '" + law + "': " + problem);
  return out;
}

}  // namespace flexlink
