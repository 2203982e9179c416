#pragma once
// `flexlink fatigue` (docs/fatigue.md): the fatigue life and safety factors of every elastic link
// from its steady cycle at the scene's constant crank speed (analyses/SteadyRun's steady_cycle).
// Per station and fibre, the signed stress over one revolution,
//     sigma_top    = N/A - M c/I   (the fibre at y = +c of the chord frame),
//     sigma_bottom = N/A + M c/I   (the fibre at y = -c; M > 0 sags, stretching it),
// is counted by rainflow (fatigue/Rainflow, a periodic history: whole cycles only), each cycle
// corrected for its mean (fatigue/MeanStress: the scene's fatigue.mean_stress, Goodman by default)
// and read off the material's S-N curve (fatigue/SnCurve); Miner's sum is the damage per
// revolution, its inverse the life. The safety factor is the smallest over the station's cycles of
// the load-line factor against the endurance limit.
#include <filesystem>
#include <string>
#include <vector>

#include "analyses/SteadyRun.hpp"
#include "core/Scene.hpp"

namespace flexlink {

// The signed stress at station i of a link's output (its kStress and kAxialStress fields): the top
// fibre (y = +c) or the bottom one (y = -c). M > 0 sags (EI v'' = M), stretching the bottom fibre.
inline double fibre_stress(const StationOutput& s, Eigen::Index i, bool top) {
  return top ? s.axial_stress[i] - s.stress[i] : s.axial_stress[i] + s.stress[i];
}

// One station's fibre over the cycle.
struct FatiguePoint {
  int link = 0;        // index into FatigueSummary::links
  int point = 0;       // 1-based station
  double x = 0;        // station along the chord (m)
  bool top = true;     // the fibre at y = +c (top) or y = -c (bottom)
  // Of the stress history over the revolution (Pa): mean = (max + min) / 2, the midrange of its
  // largest cycle; range = max - min.
  double mean = 0, range = 0, max = 0, min = 0;
  int cycles = 0;                 // rainflow cycles per revolution
  double damage = 0;              // Miner's sum per revolution
  double safety_factor = 0;       // +inf: no alternating stress
  double life = 0;                // revolutions, 1 / damage (+inf: every cycle below the endurance limit)
};

struct LinkFatigue {
  std::string name;
  bool assessed = false;  // an elastic link with stresses (rigid links are not)
  bool has_life = false;  // false: the link's steady cycle is not what the machine does (verdict)
  std::string verdict;    // the link's Floquet verdict
  double rho = 0;
  double endurance_limit = 0, ultimate_strength = 0, yield_strength = 0;  // Pa (0: not given)
  double min_safety_factor = 0;
  int critical_point = 0;  // station of the smallest safety factor (1-based)
  bool critical_top = true;
  double critical_x = 0;
  double damage_per_revolution = 0;  // the largest over the link's points
  int life_point = 0;                // where that damage is
  bool life_top = true;
  double life_revolutions = 0, life_hours = 0;  // +inf: infinite life
  double max_abs_stress = 0;        // over stations, fibres and the revolution (Pa)
  double yield_safety_factor = 0;   // S_y / max |sigma| (0: no yield_strength)
  double critical_mean = 0, critical_range = 0;  // of the critical point's history (Pa)
};

struct FatigueSummary {
  CycleSummary cycle;
  std::string mean_stress;  // goodman | gerber | soderberg | swt
  std::vector<LinkFatigue> links;
  std::vector<FatiguePoint> points;  // link by link, station by station, top then bottom
  // The critical point's stress over the revolution per assessed link (crank angle from theta0).
  std::vector<std::vector<double>> critical_history;
  double wall_seconds = 0;
};

// In memory: reads every elastic link's fatigue properties (InputError naming the first missing
// key, at the material's file:line:col; before any computation), runs steady_cycle and assesses
// every link. A resonant speed (no periodic cycle) is a NumericalError; a link whose block is not
// stable gets has_life = false (its verdict says why) and no points.
FatigueSummary fatigue_cycle(const Scene& scene, const CycleOptions& options);

// `flexlink fatigue`: fatigue.csv and summary.json (last) into out_dir through
// output/OutputDirectory, as `steady` writes its set (a failure leaves the earlier set).
FatigueSummary fatigue_scene(const Scene& scene, const std::filesystem::path& out_dir, const CycleOptions& options);

// One speed of a fatigue sweep: the summary, or the reason there is none (a resonant speed).
struct FatigueAtSpeed {
  double omega = 0;
  std::string error;  // non-empty: no steady cycle at this speed (resonance)
  FatigueSummary result;
};

// `flexlink fatigue SCENE --speed FROM:TO:STEP`: fatigue_cycle at every speed (the scene file loaded
// with `overrides` and mechanism.drive.omega set, one model per speed) on sweep_jobs(speeds, jobs)
// threads, the results those of a serial run. Writes fatigue_sweep.csv (omega, rpm, verdict, then
// per assessed link <link>.life (finite | infinite | none), <link>.min_safety_factor,
// <link>.critical_point, <link>.life_revolutions, <link>.life_hours; empty where there is no
// number) and summary.json (per link the smallest safety factor and the shortest life over the
// speeds, with their speeds) into out_dir through output/OutputDirectory. A resonant speed is a row
// with verdict resonant and no numbers; a missing fatigue key is an InputError and nothing is written.
std::vector<FatigueAtSpeed> fatigue_sweep_scene(const std::string& scene_file, const std::vector<std::string>& overrides,
                                                const std::filesystem::path& out_dir, const std::vector<double>& speeds,
                                                int jobs, const CycleOptions& options);

// The reason a link has no life (its verdict), or "" when it has one.
std::string no_life_reason(const LinkFatigue& link);

}  // namespace flexlink
