#pragma once
// report.html: a self-contained page (inline SVG, CSS and JavaScript, nothing fetched) with the
// pictures an engineer looks at first, modelled on the seed paper's figures 8-14:
//  - deflection of chosen points of every link against time,
//  - each link's deflected shape along its chord at chosen instants,
//  - bending stress (or moment, when the section gives no outer-fibre distance) along each link
//    at the instant of its largest value,
//  - the drive torque against time (with its parts when the mechanism has process loads or springs),
//  - an animation of the mechanism with the deflection exaggerated by a stated factor, with its
//    springs, dampers and process loads when it has any (output/ReportLoads.hpp).
//
// Use: construct before the run (the output file is opened then, so an unwritable directory fails
// before any step), observe() every recorded step in time order, commit() once at the end. A
// Report destroyed without commit() leaves no report.html behind (AtomicFile).
//
// Memory stays bounded for any run length and size: at most kMaxFrames frames are kept (every
// other one is dropped when the limit is reached, so the kept frames stay evenly spaced) and at
// most kMaxStations stations per link are drawn; chosen points and extremes see every step.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "output/Recorder.hpp"
#include "core/Scene.hpp"
#include "model/ElasticModel.hpp"

namespace flexlink {

class Report {
 public:
  static constexpr std::size_t kMaxFrames = 512;
  static constexpr int kMaxStations = 200;

  Report(const Scene& scene, const ElasticModel& model, const std::filesystem::path& dir);
  ~Report();
  Report(const Report&) = delete;
  Report& operator=(const Report&) = delete;

  // Checks the scene's output.report keys against the mechanism without writing anything (for
  // `flexlink validate`); throws InputError like the constructor would.
  static void check_options(const Scene& scene, const ElasticModel& model);

  // The state at a recorded step: rigid motion at rigid.t and the model's global DOF values u
  // (turned into station values by each element's output mapping).
  void observe(const RigidState& rigid, const Vector& u);
  // Writes report.html; `summary_lines` are shown as a key/value table at the top.
  void commit(const std::vector<std::pair<std::string, std::string>>& summary_lines);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flexlink
