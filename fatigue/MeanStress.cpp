#include "fatigue/MeanStress.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace flexlink {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

const char* to_string(MeanStressRule rule) {
  switch (rule) {
    case MeanStressRule::goodman: return "goodman";
    case MeanStressRule::gerber: return "gerber";
    case MeanStressRule::soderberg: return "soderberg";
    case MeanStressRule::swt: return "swt";
  }
  return "?";
}

MeanStressRule mean_stress_rule(const std::string& name) {
  for (MeanStressRule r : {MeanStressRule::goodman, MeanStressRule::gerber, MeanStressRule::soderberg, MeanStressRule::swt})
    if (name == to_string(r)) return r;
  throw std::invalid_argument("unknown mean-stress rule '" + name + "'");
}

double equivalent_amplitude(MeanStressRule rule, double a, double m, const Strengths& s) {
  if (rule == MeanStressRule::swt) {
    const double max = m + a;
    return max > 0 ? std::sqrt(max * a) : 0.0;
  }
  if (m <= 0) return a;  // a compressive mean: the amplitude alone
  double knock_down = 0;  // the factor (1 - ...) of the allowed amplitude at this mean
  switch (rule) {
    case MeanStressRule::goodman: knock_down = 1 - m / s.ultimate; break;
    case MeanStressRule::gerber: knock_down = 1 - (m / s.ultimate) * (m / s.ultimate); break;
    case MeanStressRule::soderberg: knock_down = 1 - m / s.yield; break;
    case MeanStressRule::swt: break;
  }
  return knock_down > 0 ? a / knock_down : kInf;
}

double safety_factor(MeanStressRule rule, double a, double m, const Strengths& s) {
  if (rule == MeanStressRule::swt) {
    const double ar = equivalent_amplitude(rule, a, m, s);
    return ar > 0 ? s.endurance / ar : kInf;
  }
  if (m <= 0) return a > 0 ? s.endurance / a : kInf;
  switch (rule) {
    case MeanStressRule::goodman: return 1 / (a / s.endurance + m / s.ultimate);
    case MeanStressRule::soderberg: return 1 / (a / s.endurance + m / s.yield);
    case MeanStressRule::gerber: {
      const double r = 2 * m * s.endurance / s.ultimate;
      return 2 * s.endurance / (a + std::sqrt(a * a + r * r));
    }
    case MeanStressRule::swt: break;
  }
  return kInf;
}

}  // namespace flexlink
