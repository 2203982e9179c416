#pragma once
// report.html of the constant-speed analyses (docs/analyses.md), self-contained like run's
// (output/Report: inline SVG and CSS, nothing fetched), from plain numbers the analyses hand over:
//  - steady: each elastic link's largest |deflection|, |moment| and |stress| over its stations
//    against crank angle over the steady cycle, the peak marked; the Floquet multipliers of every
//    block in the complex plane with the unit circle; the verdict;
//  - modes:  each link's frozen natural frequencies against crank angle;
//  - sweep:  the peak stress (deflection without a fibre distance) against speed, rho(Phi) against
//    speed (the stability chart: rho = 1 line, unstable speeds shaded) and per link a Campbell
//    diagram: each frequency's min..max band over the revolution against speed and the crank
//    harmonics k omega, k = 1..K, their crossings marked and listed.
// Each writer puts report.html into `dir` as an AtomicFile (the analyses give it their
// OutputDirectory's staging directory) and returns its size in bytes.
#include <complex>
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace flexlink {

using ReportLines = std::vector<std::pair<std::string, std::string>>;

// One elastic link over the steady cycle: per recorded step (in time order, t from 0 to T) the
// crank angle in [0, 360) and the largest absolute value over the link's stations of each field
// (empty: not computed), and the station (1-based) where it is.
struct CycleCurves {
  std::string name;
  std::vector<double> crank_deg;
  std::vector<double> deflection, moment, stress;          // m, N m, Pa
  std::vector<int> deflection_point, moment_point, stress_point;
};

struct MultiplierSet {
  std::string name;  // the link (or links) of the diagonal block
  double rho = 0;
  std::string verdict;
  bool ritz = false;  // Ritz values of a matrix-free solve, not all multipliers
  std::vector<std::complex<double>> multipliers;
};

struct SteadyReport {
  std::string scene_name;
  ReportLines summary;
  std::string verdict;
  double rho = 0;
  std::vector<CycleCurves> links;
  std::vector<MultiplierSet> blocks;
};

struct ModesReport {
  std::string scene_name;
  ReportLines summary;
  std::vector<double> crank_deg;  // per frozen instant
  struct Link {  // a link's own frequencies, or a coupled system's (links sharing hinges)
    std::string name;
    std::vector<std::vector<double>> omega;  // [mode][instant], rad/s
  };
  std::vector<Link> links;
};

// A harmonic k omega of the crank speed meeting a natural frequency: k omega = (omega_min +
// omega_max) / 2 of that mode, interpolated linearly between the two swept speeds around it.
struct CampbellCrossing {
  std::string link;  // the mode set's name: a link, or coupled links joined by '+'
  int mode = 0;  // 1-based
  int k = 0;     // harmonic
  double omega = 0;      // crank speed (rad/s)
  double frequency = 0;  // k omega (rad/s)
  double band_min = 0, band_max = 0;  // the mode's min..max over the revolution there (rad/s)
};

struct SweepReport {
  std::string scene_name;
  ReportLines summary;
  std::vector<double> omega;  // swept speeds (rad/s)
  std::vector<double> rho;    // rho(Phi) per speed (NaN: not available)
  std::vector<std::pair<double, double>> unstable_zones;  // speed ranges (rad/s) not stable
  struct Link {
    std::string name;
    bool has_stress = false;
    std::vector<double> peak;  // max |stress| (Pa) or max |deflection| (m) per speed
  };
  std::vector<Link> links;
  // One Campbell diagram per mode set (a link's own frequencies, or a coupled system's).
  struct Campbell {
    std::string name;
    std::vector<std::vector<double>> omega_min, omega_max;  // [mode][speed], rad/s
  };
  std::vector<Campbell> campbell;
  int harmonics = 0;
  std::vector<CampbellCrossing> crossings;
  bool rpm = false;  // speed axes in rpm (the speeds were given in rpm), else rad/s
};

std::size_t write_steady_report(const std::filesystem::path& dir, const SteadyReport& report);
std::size_t write_modes_report(const std::filesystem::path& dir, const ModesReport& report);
std::size_t write_sweep_report(const std::filesystem::path& dir, const SweepReport& report);

}  // namespace flexlink
