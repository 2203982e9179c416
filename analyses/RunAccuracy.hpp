#pragma once
// Accuracy of `run` (docs/analyses.md, "Accuracy of run"):
//
//  - the step chosen for the accuracy target (`accuracy:` in the scene, default 1e-3) when the
//    scene gives no count (time.steps or time.steps_per_revolution absent or `auto`);
//  - an estimated (relative) error of every link's max |deflection|, |moment| and |stress| (over
//    the whole run and the settled part) from runs of the same scene at coarser steps without
//    output: Richardson with the observed order on the peaks between the steps (the parabola
//    through three steps' values around a largest one), plus the sampling error of the reported
//    maximum over the computed steps (its distance to that parabola's peak);
//  - one warning when the estimate misses the target, which takes in the steps-per-period warning
//    of analyses/Warnings when both hold.
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/Scene.hpp"
#include "integrators/Integrator.hpp"
#include "model/ElasticModel.hpp"
#include "output/Extremes.hpp"

namespace flexlink {

struct Model;

// The scene's transient scheme as far as the estimate needs it.
struct RunScheme {
  int order = 2;         // of the global error
  bool adaptive = false; // chooses its own steps (dopri5): no estimate from the output step
};
RunScheme run_scheme(const Scene& scene);

// Per link, the largest |value| of each field it reports, between the steps: at each station the
// vertex of the parabola through three consecutive steps' values around a largest one (values only:
// the rates of modes the step does not resolve are the scheme's, and a Hermite interpolant through
// them overshoots by as much as the peak itself on a finite-element crank's root moment), over the
// whole run and from output.extremes_after on; and the largest |value| at the steps.
struct PeakSet {
  std::array<double, 3> peak{}, sampled{};  // deflection, moment, stress: between the steps, at the steps
};
struct RunPeaks {
  std::vector<PeakSet> all, settled;
};
class RunPeakTracker {
 public:
  RunPeakTracker(const Scene& scene, const ElasticModel& model);
  void observe(const State& x);
  const RunPeaks& peaks() const { return peaks_; }

 private:
  struct Field {
    Eigen::VectorXd value, rate;  // the samples two steps and one step back
  };
  const ElasticModel& model_;
  std::vector<unsigned> fields_;  // per link: kDeflection | kMoment | kStress as its summary reports
  std::vector<std::array<Field, 3>> last_;
  RunPeaks peaks_;
  bool settled_ = false;
  long steps_ = 0;  // samples observed
  double t_ = 0, t_before_ = 0, settled_from_ = 0;
  Eigen::VectorXd local_;
  StationOutput station_;
};

// What the accuracy of a run found before its reported run, kept in the model (Model::accuracy).
struct RunAccuracy {
  double target = 1e-3;
  bool automatic = false;
  RunScheme scheme;
  long first_guess = 0;           // automatic: the first guess of the steps
  double omega_first = 0;         // highest first frozen frequency of the blocks at t = 0 (rad/s)
  std::map<long, RunPeaks> runs;  // the runs without output, by their steps
  std::string not_estimated;      // why there is no estimate (empty: there is one)
};

// A scene whose count is automatic gets the first guess of its steps (set into steps and dt_):
// cheap, one frozen-mode solve at t = 0; `validate` and `info` use it. Nothing for a given count.
void provisional_steps(Scene& scene, Model& model);
// Everything `run` does before its reported run: for an automatic count the refinement that
// chooses it (scene.steps and dt_ set), and for either the coarser runs of the estimate, kept in
// model.accuracy. `interrupt` (may be empty) is called between the steps of those runs.
void prepare_run_accuracy(Scene& scene, Model& model, const std::function<void()>& interrupt = {});
// After the reported run (its tracker's peaks): every link's *_estimated_error, and the warning when
// the estimate misses the target; `warnings` are the run's (the steps-per-period one of
// analyses/Warnings is folded into it when both hold).
void apply_run_accuracy(const Scene& scene, const Model& model, const RunPeaks& reported, std::vector<LinkExtremes>& links,
                        std::vector<std::string>& warnings);

}  // namespace flexlink
