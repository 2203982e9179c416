#pragma once
// Mean-stress corrections of a stress cycle (amplitude sigma_a > = 0, mean sigma_m; Pa), in the
// standard textbook forms (docs/fatigue.md derives them):
//   Goodman, Gerber, Soderberg: R. G. Budynas, J. K. Nisbett, Shigley's Mechanical Engineering
//     Design, 10th ed., McGraw-Hill 2015, section 6-12 (eqs. 6-40 to 6-47, Table 6-7);
//   SWT: K. N. Smith, P. Watson, T. H. Topper, "A stress-strain function for the fatigue of
//     metals", Journal of Materials 5 (1970) 767-778: sigma_ar = sqrt(sigma_max sigma_a).
//
// Two numbers per cycle:
//  - the equivalent fully-reversed amplitude sigma_ar: the amplitude at zero mean that the S-N
//    curve (fatigue/SnCurve) reads the life of, the mean held fixed:
//      Goodman   sigma_ar = sigma_a / (1 - sigma_m / S_u)
//      Gerber    sigma_ar = sigma_a / (1 - (sigma_m / S_u)^2)
//      Soderberg sigma_ar = sigma_a / (1 - sigma_m / S_y)
//      SWT       sigma_ar = sqrt(sigma_max sigma_a), sigma_max = sigma_m + sigma_a (0 when sigma_max <= 0);
//  - the safety factor n against the endurance limit S_e along the load line (sigma_a and sigma_m
//    scaled together by n until the cycle lies on the criterion's line):
//      Goodman   1/n = sigma_a / S_e + sigma_m / S_u
//      Gerber    n = (1/2) (S_u/sigma_m)^2 (sigma_a/S_e) [-1 + sqrt(1 + (2 sigma_m S_e / (S_u sigma_a))^2)]
//                  = 2 S_e / (sigma_a + sqrt(sigma_a^2 + (2 sigma_m S_e / S_u)^2))   (the same, finite at sigma_a = 0)
//      Soderberg 1/n = sigma_a / S_e + sigma_m / S_y
//      SWT       n = S_e / sigma_ar (sigma_ar is proportional to the load).
// A compressive mean (sigma_m < 0) does not lower the allowed amplitude in Goodman, Gerber and
// Soderberg (Shigley section 6-12, compressive midrange stress): sigma_ar = sigma_a, n = S_e / sigma_a.
// A mean at or beyond the strength in the denominator gives sigma_ar = +inf (the cycle fails
// statically). A cycle with nothing to fail (sigma_ar = 0) has n = +inf.
#include <string>

namespace flexlink {

enum class MeanStressRule { goodman, gerber, soderberg, swt };

// "goodman", "gerber", "soderberg", "swt".
const char* to_string(MeanStressRule rule);
// The rule of a name above; std::invalid_argument otherwise.
MeanStressRule mean_stress_rule(const std::string& name);

// The strengths the rules need (Pa): S_u (Goodman, Gerber), S_y (Soderberg), S_e (every safety factor).
struct Strengths {
  double ultimate = 0, yield = 0, endurance = 0;
};

double equivalent_amplitude(MeanStressRule rule, double amplitude, double mean, const Strengths& s);
double safety_factor(MeanStressRule rule, double amplitude, double mean, const Strengths& s);

}  // namespace flexlink
