#pragma once
// Stress-life (S-N) curves, the endurance limit with its Marin factors, and Miner's sum
// (docs/fatigue.md derives and cites them):
//   Basquin (O. H. Basquin, "The exponential law of endurance tests", Proc. ASTM 10 (1910) 625-630;
//     in the strain-life notation of Shigley's Mechanical Engineering Design, 10th ed., eq. 6-2 and
//     section 6-7): sigma_ar = sigma_f' (2N)^b, so N = (1/2) (sigma_ar / sigma_f')^(1/b), with sigma_f'
//     the fatigue strength coefficient (Pa) and b < 0 the fatigue strength exponent;
//   an S-N table of (N_i, S_i) rows, N increasing and S decreasing: log N linear in log S between
//     rows (log-log interpolation), the first and last segments extended beyond the table;
//   the endurance limit (Shigley eq. 6-18, the Marin equation): S_e = k_a k_b k_c k_d k_e k_f S_e',
//     S_e' the rotating-beam specimen's value (surface, size, load, temperature, reliability and
//     miscellaneous factors, each given, none computed here);
//   Miner's rule (M. A. Miner, "Cumulative damage in fatigue", J. Appl. Mech. 12 (1945) A159-A164):
//     D = sum_i n_i / N_i over the counted cycles; failure at D = 1.
// An amplitude at or below S_e has infinite life (N = +inf, no damage): the endurance limit is the
// knee of the curve for every form.
#include <span>
#include <utility>
#include <vector>

#include "fatigue/MeanStress.hpp"
#include "fatigue/Rainflow.hpp"

namespace flexlink {

// The Marin factors of Shigley eq. 6-18, 1 each unless given.
struct MarinFactors {
  double surface = 1, size = 1, load = 1, temperature = 1, reliability = 1, miscellaneous = 1;  // k_a .. k_f
  double product() const { return surface * size * load * temperature * reliability * miscellaneous; }
};
// S_e = k_a k_b k_c k_d k_e k_f S_e' (Pa).
inline double endurance_limit(double raw, const MarinFactors& k) { return k.product() * raw; }

class SnCurve {
 public:
  // sigma_f' > 0 (Pa), -1 < b < 0, S_e > 0 (Pa); std::invalid_argument otherwise.
  static SnCurve basquin(double sigma_f, double b, double endurance);
  // Rows (cycles, Pa): at least two, cycles >= 1 strictly increasing, stress > 0 strictly decreasing.
  static SnCurve table(std::vector<std::pair<double, double>> rows, double endurance);

  // Cycles to failure N at the fully-reversed amplitude sigma_ar (Pa): +inf at or below S_e.
  double cycles(double amplitude) const;
  double endurance() const { return endurance_; }

 private:
  SnCurve() = default;
  double endurance_ = 0;
  double sigma_f_ = 0, b_ = 0;                      // Basquin, when rows_ is empty
  std::vector<std::pair<double, double>> log_rows_;  // (log N, log S) of a table
};

// Miner's sum of the counted cycles: sum of count / N(sigma_ar(amplitude, mean)) (a cycle whose
// mean breaks the rule's strength gives +inf).
double miner_damage(std::span<const RainflowCycle> cycles, MeanStressRule rule, const Strengths& strengths,
                    const SnCurve& curve);

}  // namespace flexlink
