// The steady state on hostile schemes and steps: an explicit scheme far above its stable step over
// one revolution grows past the range of doubles (or to 1e200, whose norms overflow when squared):
// the analysis ends, in bounded time, with a NumericalError naming the scheme's limit, or with its
// (unstable) verdict; the balancing of the one-revolution map used to loop for ever on such
// values. Each case runs in a child process with an alarm, so that a hang is a failure, not a
// stalled test suite. The closing-residual limit (analyses/CycleChecks).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <numbers>

#include "DenseTestSystem.hpp"
#include "analyses/CycleChecks.hpp"
#include "analyses/SteadyState.hpp"
#include "core/Error.hpp"
#include "integrators/RungeKutta4.hpp"

namespace flexlink {
namespace {

using testing::DenseTestSystem;
constexpr double kTwoPi = 2 * std::numbers::pi;

// x'' + w^2 (1 + 0.1 cos t) x = cos t over T = 2 pi.
DenseTestSystem stiff(double w) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(1, 1), C = Eigen::MatrixXd::Zero(1, 1);
  return DenseTestSystem(
      M, C, [=](double t) { return Eigen::MatrixXd::Constant(1, 1, w * w * (1 + 0.1 * std::cos(t))); },
      [](double t) { return Vector::Constant(1, std::cos(t)); });
}

Propagator rk4() {
  return {[] { return std::make_unique<RungeKutta4>(); }, [] { return make_linear_solver("dense", true); }};
}

// The exit status of `body` run in a child process killed after `seconds` (SIGALRM): 0 when body
// returns true, 1 when false, 2 on another exception, 128 + signal when killed.
int in_child(const std::function<bool()>& body, unsigned seconds) {
  const pid_t pid = fork();
  if (pid == 0) {
    alarm(seconds);
    int code = 2;
    try {
      code = body() ? 0 : 1;
    } catch (...) {
    }
    std::_Exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

ShootingOptions sixteen_steps() {
  ShootingOptions o;
  o.period = kTwoPi;
  o.steps = 16;
  return o;
}

TEST(AnalysesCycleChecks, MapPastTheRangeOfDoublesIsAnErrorNamingTheLimit) {
  // w dt = 1e6 * 2 pi / 16: rk4 multiplies by about (w dt)^4 / 24 = 1e21 a step, 1e337 over 16.
  const int code = in_child(
      [] {
        DenseTestSystem sys = stiff(1e6);
        try {
          shoot(sys, rk4(), sixteen_steps());
        } catch (const NumericalError& e) {
          const std::string what = e.what();
          return what.find("not finite") != std::string::npos &&
                 what.find("rk4 over 16 steps per revolution") != std::string::npos &&
                 what.find("stable only for omega_max dt <= 2.828") != std::string::npos;
        }
        return false;
      },
      30);
  EXPECT_EQ(code, 0) << "1: no NumericalError naming the limit, 2: another exception, 142: hung (SIGALRM)";
}

TEST(AnalysesCycleChecks, MapWhoseNormsOverflowEndsWithItsVerdict) {
  // w dt = 1e4 * 2 pi / 16: about 1e13 a step, 1e200 over the revolution: finite entries whose
  // squared norms overflow (the balancing's loop).
  const int code = in_child(
      [] {
        DenseTestSystem sys = stiff(1e4);
        try {
          const SteadyState st = shoot(sys, rk4(), sixteen_steps());
          return st.verdict == Verdict::unstable && st.rho > 1e100;
        } catch (const NumericalError&) {
          return true;  // an error naming why is an answer too; a hang is not
        }
      },
      30);
  EXPECT_EQ(code, 0) << "1: a verdict other than unstable, 2: another exception, 142: hung (SIGALRM)";
}

TEST(AnalysesCycleChecks, ClosingResidualLimit) {
  EXPECT_NO_THROW(require_closed_cycle("steady", 150, 720, 6.9e-11));
  EXPECT_NO_THROW(require_closed_cycle("steady", 150, 720, kMaxClosingResidual));
  try {
    require_closed_cycle("steady", 150, 1, 2.0);
    ADD_FAILURE() << "a residual of 2 passed";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("ends 2 (relative) away from its start, above the limit 1e-06"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(require_closed_cycle("steady", 150, 1, std::nan("")), NumericalError);
}

// Speeds given in rpm are written as given: 110 rpm is 11.519173063162574 rad/s, whose
// omega * 30 / pi is 109.99999999999999; a speed given in rad/s keeps the conversion's digits.
TEST(AnalysesCycleChecks, RpmAsGiven) {
  constexpr double kPerRpm = std::numbers::pi / 30;
  EXPECT_EQ(110 * kPerRpm * 30 / std::numbers::pi, 109.99999999999999);  // what was written
  for (const double rpm : {110.0, 600.0, 1234.5, 3000.0, 0.1, 7.3})
    EXPECT_EQ(rpm_of(rpm * kPerRpm), rpm) << rpm;
  for (const double omega : {100.0, 150.0, 20.0, 1e-3}) {
    const double r = rpm_of(omega);
    // A shorter number that converts back exactly, or the conversion itself when none does.
    EXPECT_TRUE(r * kPerRpm == omega || r == omega * 30 / std::numbers::pi) << omega;
    EXPECT_NEAR(r, omega * 30 / std::numbers::pi, 1e-13 * r) << omega;
  }
}

}  // namespace
}  // namespace flexlink
