#pragma once
// The scene-level analyses of a crank at constant speed (docs/analyses.md, docs/cli.md):
//   steady  - the periodic cycle by shooting (analyses/SteadyState), its CSV files through the
//             Recorder (the columns of `run`), peaks and the Floquet verdict per link in summary.json;
//   modes   - frozen-configuration frequencies over one revolution (analyses/FrozenModes): modes.csv;
//   sweep   - both over a range of speeds, in parallel: sweep.csv.
// All three need `drive: {law: constant_speed}`; any other law is refused with the reason.
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "analyses/FrozenModes.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/SteadyState.hpp"
#include "core/Scene.hpp"
#include "output/AnalysisReport.hpp"
#include "output/Recorder.hpp"
#include "output/ResultDoc.hpp"

namespace flexlink {

struct CycleOptions {
  // 0: the scene's accuracy.steps_per_revolution, or chosen for its accuracy target (analyses/Accuracy)
  long steps_per_revolution = 0;
  int modes = 3;                  // frequencies per link
  int angles = 72;                // frozen instants per revolution for the frequencies
  bool report = false;            // also write report.html (output/AnalysisReport)
  // Called before every time step of the steady and sweep analyses, in both revolutions (the
  // replicated one too); it may throw to abandon the analysis (the Python module's Ctrl-C).
  std::function<void()> between_steps;
  // `modes`: the scene with every flexible link's mass_points (or elements) times `factor` (2, 4),
  // for the frequencies' estimated errors (analyses/ModesAccuracy); empty: not estimated. The CLI
  // reads the scene again with the overrides that refined_overrides() gives.
  std::function<Scene(int factor)> refined;
};

// The crank speed of a constant_speed scene (rad/s, Scene::drive: omega or omega_rpm); InputError
// naming drive.law otherwise.
double constant_speed(const Scene& scene);
// The --set overrides that put the scene's constant-speed drive at omega (rad/s): a sweep's speeds.
std::vector<std::string> at_speed(const Scene& scene, double omega);
// The explicit steps per revolution (options, then the scene's accuracy.steps_per_revolution), or 0:
// chosen for the accuracy target.
long steps_per_revolution(const Scene& scene, const CycleOptions& options);

struct LinkCycle {
  std::string name;
  bool rigid = false;
  double peak_deflection = 0, peak_deflection_deg = 0;  // |v| max (m), at crank angle (deg)
  int peak_deflection_point = 0;                        // 1-based station
  bool has_stress = false;
  double peak_stress = 0, peak_stress_deg = 0;  // Pa
  int peak_stress_point = 0;
  double rho = 0;
  std::string verdict;
  // Estimated relative errors (analyses/Accuracy: a refinement, Richardson); NaN: not estimated.
  double peak_deflection_estimated_error = std::numeric_limits<double>::quiet_NaN();
  double peak_stress_estimated_error = std::numeric_limits<double>::quiet_NaN();
};

// The natural frequencies of one independent diagonal block of the elastic system over a
// revolution (modes, sweep): a link's own while the links are independent (every lumped_fd
// mechanism), the coupled system's when links share DOFs (hermite_fe links joined at their hinges:
// one block, its modes those of the whole coupled structure).
struct ModeSet {
  std::string name;        // the link's name, or the coupled links' names joined by '+'
  std::vector<int> links;  // the links in the block (indices into CycleSummary::links)
  std::vector<double> omega_min, omega_max;  // per mode over the revolution (rad/s)
  // `modes`: their estimated relative errors from the discretisation (analyses/ModesAccuracy; empty
  // or NaN: not estimated).
  std::vector<double> omega_min_estimated_error, omega_max_estimated_error;
  bool coupled() const { return links.size() != 1; }
};
// Per link, the mode set that is its own (a single-link block), or -1 (rigid, or coupled).
std::vector<int> own_mode_sets(std::size_t links, const std::vector<ModeSet>& sets);

struct CycleSummary {
  double omega = 0, period = 0;  // rad/s, s
  double theta0 = 0;             // crank angle at t = 0 (rad): crank angle = theta0 + omega t
  long steps = 0;                // per revolution
  double rho = 0, residual = 0;
  std::string verdict;
  long copies = 0;
  int krylov_iterations = 0;
  std::vector<LinkCycle> links;
  std::vector<ModeSet> modes;  // modes and sweep: the frequencies per diagonal block, in DOF order
  double wall_seconds = 0;
  std::vector<std::string> files;  // the files written (out_dir/name), summary.json last
  // For the reports: the mechanism's description, the DOFs, and every diagonal block's multipliers
  // (steady_cycle only).
  std::string mechanism;
  long dofs = 0;
  std::vector<MultiplierSet> floquet;
  // The accuracy of the steady state (analyses/Accuracy; steady and sweep): the estimated relative
  // error of rho (NaN: not estimated), the target, whether the steps were chosen for it, the
  // refinement's partner, the scheme of the cycle and its monodromy, the frequency below which a
  // mode has 20 steps per period, the lowest and highest first frozen frequency of the blocks at
  // t = 0; and the warnings.
  double rho_estimated_error = std::numeric_limits<double>::quiet_NaN();
  double accuracy_target = 0;
  bool steps_automatic = false;
  long refinement_steps = 0;
  std::string floquet_scheme;
  double resolved_omega = 0, omega_matters = 0, omega_highest = 0;
  std::vector<std::string> warnings;
  // `modes`: why the frequencies have no estimated errors (empty: they have).
  std::string frequencies_not_estimated;
};

// Frequencies of every diagonal block at `angles` crank angles over one revolution (theta0 + 360 k/angles):
// per angle, per block, the first `modes` frequencies (rad/s). Sets `sets` to the blocks with their
// min/max per mode.
struct ModesTable {
  std::vector<double> theta_deg, t;
  std::vector<std::vector<std::vector<double>>> omega;  // [angle][mode set][mode]
};
ModesTable frozen_cycle(Model& model, double omega, const CycleOptions& options, std::vector<ModeSet>& sets);

// The crank angle theta0 + omega t in degrees, in [0, 360): the angle columns of the summaries.
double crank_deg(double theta0, double omega, double t);

// Receives the recorded steps of a steady cycle (steady_cycle): the CSV files of `flexlink steady`
// (output/Recorder) or rows kept in memory (the Python module); both get the same rows.
class CycleRecording {
 public:
  virtual ~CycleRecording() = default;
  // Once the model is built, before any step: selects the columns (InputError naming the scene
  // key when output.links/points do not fit the model).
  virtual void start(const Scene& scene, const ElasticModel& model) = 0;
  // At every recorded step of the closing revolution (step % output.every == 0 and the last one):
  // the rigid state and the model's DOF values at rigid.t. May throw to abandon the analysis.
  virtual void record(const RigidState& rigid, const Vector& u) = 0;
  // At every computed step of the closing revolution, recorded or not (before record() at a
  // recorded one): the model's DOF values at t for the extremes (RecordRows::observe).
  virtual void observe(double t, const Vector& u) = 0;
  // Per link, the extremes over every step observed so far (RecordRows::extremes()).
  virtual const std::vector<LinkExtremes>& extremes() const = 0;
};

// The steady cycle in memory: shooting, the Floquet verdict per link, the recorded steps handed to
// `recording`, the peaks from its extremes (crank angles from theta0). A resonant verdict records
// nothing and leaves the peaks at 0: the caller reports it (resonance_message). wall_seconds covers
// the model's set-up and both revolutions.
CycleSummary steady_cycle(const Scene& scene, const CycleOptions& options, CycleRecording& recording);

// summary.json of `flexlink steady` or `modes` ("analysis") but its "files", and the Python
// module's summary of the same analysis: the same keys and values.
ResultDoc cycle_document(const std::string& scene_file, const CycleSummary& s, const std::string& analysis);

// The reason there is no steady state at a resonant speed (the first part of steady's error).
std::string resonance_message(double omega);

// The frozen frequencies of `flexlink modes` in memory: the table (the rows of modes.csv) and the
// summary with each link's min/max per mode.
CycleSummary modes_cycle(const Scene& scene, const CycleOptions& options, ModesTable& table);

// The --set overrides that put every flexible link of the scene at `factor` times its mass_points
// (lumped_fd) or elements (hermite_fe); InputError when one passes its cap.
std::vector<std::string> refined_overrides(const Scene& scene, int factor);
// The frequencies' estimated errors (analyses/ModesAccuracy): the frozen cycle of options.refined(2)
// and options.refined(4) at the same angles; per mode the error of omega_min and omega_max at the
// scene's discretisation, |w_4N - w_N| + the Richardson estimate of w_4N with the observed order
// (clamped to [1, the discretisation's order: 2 for lumped_fd and lumped-mass hermite_fe, 4 for
// consistent-mass hermite_fe]), relative. Returns why there is none (empty: estimated).
std::string estimate_frequencies(const Scene& scene, const CycleOptions& options, double omega, std::vector<ModeSet>& sets);


// Every writer below works as `run` does (output/OutputDirectory): out_dir is locked for the run,
// every file is written into a staging directory and published at the end with summary.json last,
// listing each file with its bytes (and rows for a table); files of an earlier run that this one
// does not write are removed then; a failure (or an exception from a callback) leaves the previous
// set as it was.
//
// `flexlink steady`: writes the cycle's CSV files (one revolution, t from 0 to T: crank angle
// theta0 + omega t), report.html when options.report, and summary.json into out_dir. A resonant
// verdict is an error (NumericalError) after summary.json (and the report, with the multipliers
// only) is published without any cycle file; an unstable or neutral one is reported in the summary
// and by the caller (the periodic solution exists, but a transient does not settle on it).
CycleSummary steady_scene(const Scene& scene, const std::filesystem::path& out_dir, const CycleOptions& options);

// `flexlink modes`: modes.csv, report.html when options.report, and summary.json.
CycleSummary modes_scene(const Scene& scene, const std::filesystem::path& out_dir, const CycleOptions& options);

// One speed of a sweep, in memory.
CycleSummary cycle_at_speed(const Scene& scene, const CycleOptions& options);

struct SweepOptions {
  std::vector<double> speeds;  // rad/s
  int jobs = 0;                // 0: every core
  CycleOptions cycle;
  int harmonics = 10;          // K: the crank harmonics k omega, k = 1..K, of the Campbell diagram
  bool rpm = false;            // the speeds were given in rpm: the report's speed axes are in rpm
};
// The threads a sweep of `speeds` speeds uses for jobs (0: every core).
int sweep_jobs(int speeds, int jobs);

// The speeds of a sweep in memory: every speed through cycle_at_speed(scene_at(omega)) on
// sweep_jobs() threads (scene_at is called from those threads; each speed builds its own model,
// so the results equal a serial run's). on_done(k, total) after each speed, under a lock (it may
// throw to abandon the sweep); the first failure is rethrown once every thread has stopped.
std::vector<CycleSummary> sweep_cycles(const std::function<Scene(double)>& scene_at, const SweepOptions& options,
                                       const std::function<void(int, int)>& on_done = {});

// The numeric columns of sweep.csv after omega, rpm, rho and verdict, from the first speed's
// summary: per elastic link its peaks, their crank angles and rho, then its own frequencies
// (<link>.omega<i>_min/_max); then each coupled system's frequencies (<a+b+c>.omega<i>_min/_max).
// value() reads a speed's summary (NaN when a frequency is missing there). The Python module's
// sweep frame has the same columns.
struct SweepColumn {
  std::string name;
  std::function<double(const CycleSummary&)> value;
};
std::vector<SweepColumn> sweep_columns(const CycleSummary& first);

// Where a harmonic k omega (k = 1..harmonics) meets the middle of a mode's frequency band
// (omega_min + omega_max) / 2 between two adjacent speeds of a sweep (linear interpolation), per
// mode set (CycleSummary::modes: a link, or coupled links) and mode, in order of set, mode, k,
// speed; CampbellCrossing::link is the set's name. Only the swept range is searched.
std::vector<CampbellCrossing> campbell_crossings(const std::vector<CycleSummary>& results, int harmonics);

// The speed ranges (first and last speed, rad/s) of consecutive swept speeds whose verdict is
// parametrically unstable or resonant.
std::vector<std::pair<double, double>> unstable_zones(const std::vector<CycleSummary>& results);

// `flexlink sweep`: sweep_cycles over the scene file loaded with `overrides` and the speed (results
// identical to a serial run: each speed builds its own model), sweep.csv, report.html when options.cycle.report,
// and summary.json (with the Campbell crossings and the unstable speed ranges). on_done(k, total)
// after each speed (progress; it may throw to abandon the sweep, which then writes nothing). The
// output directory is locked before the first speed.
std::vector<CycleSummary> sweep_scene(const std::string& scene_file, const std::vector<std::string>& overrides,
                                      const std::filesystem::path& out_dir, const SweepOptions& options,
                                      const std::function<void(int, int)>& on_done = {});

}  // namespace flexlink
