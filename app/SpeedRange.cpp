#include "app/SpeedRange.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/Error.hpp"

namespace flexlink {

namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

std::vector<double> parse_speed_range(const std::string& text) {
  std::string body = text;
  double unit = 1;
  if (body.size() > 3 && body.compare(body.size() - 3, 3, "rpm") == 0) {
    body.resize(body.size() - 3);
    unit = kPi / 30;
  }
  double v[3];
  std::size_t at = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t colon = i < 2 ? body.find(':', at) : body.size();
    if (colon == std::string::npos) throw InputError("--speed", fmt::format("'{}' is not FROM:TO:STEP", text));
    const std::string part = body.substr(at, colon - at);
    std::size_t used = 0;
    try {
      v[i] = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || !std::isfinite(v[i]))
      throw InputError("--speed", fmt::format("'{}' in '{}' is not a number", part, text));
    at = colon + 1;
  }
  if (!(v[0] > 0) || !(v[1] >= v[0]) || !(v[2] > 0))
    throw InputError("--speed", fmt::format("'{}': need 0 < FROM <= TO and STEP > 0", text));
  const long count = std::lround(std::floor((v[1] - v[0]) / v[2] * (1 + 1e-12))) + 1;
  if (count > 100000) throw InputError("--speed", fmt::format("'{}' gives {} speeds (at most 100000)", text, count));
  std::vector<double> speeds;
  for (long k = 0; k < count; ++k) speeds.push_back(unit * (v[0] + v[2] * static_cast<double>(k)));
  return speeds;
}

}  // namespace flexlink
