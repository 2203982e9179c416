#pragma once
// One run of a scene: mechanism -> elastic model -> integrator -> recorder. The model is built once
// (build_model) and shared by the stability check, `info` and the run.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/ElasticModel.hpp"
#include "core/LinearSolver.hpp"
#include "analyses/Stability.hpp"
#include "analyses/Warnings.hpp"
#include "output/Recorder.hpp"
#include "output/ResultDoc.hpp"
#include "core/Scene.hpp"
#include "integrators/Integrator.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

struct RunAccuracy;

struct RunSummary {
  std::string scene, mechanism, integrator, solver;
  long steps = 0, recorded = 0, factorizations = 0;
  long integrator_steps = 0, rejected_steps = 0;  // internal steps of the scheme (adaptive: its own)
  int dofs = 0;
  double dt = 0, t_end = 0, wall_seconds = 0;
  std::vector<LinkExtremes> links;  // over every computed step; settled ones with extremes_after
  std::optional<double> extremes_after;  // s: output.extremes_after
  std::vector<std::string> files;
  std::vector<std::string> warnings;  // analyses/Warnings.hpp: one line each, also in summary.json
  std::shared_ptr<const RunAccuracy> accuracy;  // analyses/RunAccuracy: what the estimate ran
};

// Everything built from a scene, ready to step. Exposed for tests and benchmarks.
struct Model {
  std::shared_ptr<const Mechanism> mechanism;  // the same object as system->mechanism()
  std::unique_ptr<ElasticModel> system;
  std::unique_ptr<Integrator> integrator;
  std::unique_ptr<LinearSolver> solver;
  // What the analyses of this model found once, for the next one to reuse: the stability walk
  // (stability_of(), analyses/Stability) and the warnings about the model (model_warnings(),
  // analyses/Warnings). A check and the run after it then walk the motion once.
  std::optional<StabilityReport> stability;
  std::optional<std::vector<std::string>> warnings;
  std::optional<StepResolution> step_resolution;  // the steps-per-period part of `warnings`
  // run's accuracy (analyses/RunAccuracy): the coarser runs of the estimate, found before the run.
  std::shared_ptr<const RunAccuracy> accuracy;
};
// Checks what needs the built model (stress output needs a fibre distance; the CSV output must
// stay below kMaxOutputBytes) and throws InputError naming the scene key.
inline constexpr double kMaxOutputBytes = 50e9;
// Throws InputError at the mechanism's key when the linkage cannot assemble at t = 0 (check_start).
Model build_model(const Scene& scene);
// The mechanism and its link elements alone, read from the scene without the start check:
// `flexlink info` describes a linkage that cannot start (analyses/CrankRange).
std::unique_ptr<MechanismParts> build_mechanism(const Scene& scene);

// Runs the scene to its end, writing the requested outputs into out_dir (created if needed) and
// summary.json (always the last file written). `on_step(n)` is called after every committed step
// (progress display; it may throw to abandon the run, which then leaves no output file behind).
// With `report`, report.html (output/Report) is written too, before summary.json.
RunSummary run_scene(const Scene& scene, const std::filesystem::path& out_dir,
                     const std::function<void(long)>& on_step = {}, bool report = false);
// The same on a model already built from the scene (build_model(scene)); the run starts it at t = 0.
RunSummary run_scene(const Scene& scene, Model& model, const std::filesystem::path& out_dir,
                     const std::function<void(long)>& on_step = {}, bool report = false);

// The run's result document: summary.json's members but "files" (OutputSet adds them), and the
// Python module's run summary — the same keys and values.
ResultDoc run_document(const RunSummary& r);
// The warnings of a run (analyses/Warnings): about the input, the model (a forced step, a step too
// coarse for a link's vibration) and the results (deflections large against the link), in that order.
std::vector<std::string> run_warnings(const Scene& scene, Model& model, const std::vector<LinkExtremes>& links);

// Steps the model through the scene's motion without writing anything; calls visit(state, rigid)
// at t = 0 and after every step. Used by tests to read trajectories in memory.
void simulate(const Scene& scene, Model& model,
              const std::function<void(const State&, const RigidState&)>& visit);

}  // namespace flexlink
