#include "fatigue/SnCurve.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace flexlink {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

SnCurve SnCurve::basquin(double sigma_f, double b, double endurance) {
  if (!(sigma_f > 0) || !std::isfinite(sigma_f)) throw std::invalid_argument("Basquin: sigma_f must be positive");
  if (!(b > -1 && b < 0)) throw std::invalid_argument("Basquin: the exponent b must lie in (-1, 0)");
  if (!(endurance > 0) || !std::isfinite(endurance)) throw std::invalid_argument("the endurance limit must be positive");
  SnCurve c;
  c.sigma_f_ = sigma_f;
  c.b_ = b;
  c.endurance_ = endurance;
  return c;
}

SnCurve SnCurve::table(std::vector<std::pair<double, double>> rows, double endurance) {
  if (rows.size() < 2) throw std::invalid_argument("an S-N table needs at least two rows");
  if (!(endurance > 0) || !std::isfinite(endurance)) throw std::invalid_argument("the endurance limit must be positive");
  SnCurve c;
  c.endurance_ = endurance;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto [n, s] = rows[i];
    if (!(n >= 1) || !std::isfinite(n)) throw std::invalid_argument("S-N table: cycles must be at least 1");
    if (!(s > 0) || !std::isfinite(s)) throw std::invalid_argument("S-N table: stress must be positive");
    if (i > 0 && !(n > rows[i - 1].first)) throw std::invalid_argument("S-N table: cycles must increase row by row");
    if (i > 0 && !(s < rows[i - 1].second)) throw std::invalid_argument("S-N table: stress must decrease row by row");
    c.log_rows_.emplace_back(std::log(n), std::log(s));
  }
  return c;
}

double SnCurve::cycles(double amplitude) const {
  if (!(amplitude > endurance_)) return kInf;
  if (!std::isfinite(amplitude)) return 0;
  if (log_rows_.empty()) return 0.5 * std::pow(amplitude / sigma_f_, 1 / b_);
  // The segment whose stress interval holds log S (the first or last one beyond the table).
  const double ls = std::log(amplitude);
  std::size_t i = 0;
  while (i + 2 < log_rows_.size() && ls < log_rows_[i + 1].second) ++i;
  const auto [n0, s0] = log_rows_[i];
  const auto [n1, s1] = log_rows_[i + 1];
  return std::exp(n0 + (ls - s0) * (n1 - n0) / (s1 - s0));
}

double miner_damage(std::span<const RainflowCycle> cycles, MeanStressRule rule, const Strengths& strengths,
                    const SnCurve& curve) {
  double d = 0;
  for (const RainflowCycle& c : cycles) {
    const double n = curve.cycles(equivalent_amplitude(rule, c.amplitude(), c.mean(), strengths));
    if (n == 0) return kInf;
    if (std::isfinite(n)) d += c.count / n;
  }
  return d;
}

}  // namespace flexlink
