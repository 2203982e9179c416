#pragma once
// Per-link extremes of the station fields over the steps observed: ONE rule (output/Fields.hpp
// says which fields a link reports; the largest |value| wins, strictly, so a tie keeps the
// earliest step and station) for run's summary (against time), steady's peaks and each speed of a
// sweep (against crank angle, from the time of the peak).
#include <limits>
#include <string>
#include <vector>

#include "core/Scene.hpp"
#include "model/ElasticModel.hpp"

namespace flexlink {

// The largest |value| of each field a link's summary reports, with where (1-based station) and
// when it occurs.
struct ExtremeSet {
  double max_deflection = 0, max_deflection_t = 0;
  int max_deflection_point = 0;  // 1-based
  double max_moment = 0, max_moment_t = 0;
  int max_moment_point = 0;
  double max_stress = 0, max_stress_t = 0;
  int max_stress_point = 0;
  // run's estimated relative errors of the three (analyses/RunAccuracy; NaN: not estimated).
  double max_deflection_estimated_error = std::numeric_limits<double>::quiet_NaN();
  double max_moment_estimated_error = std::numeric_limits<double>::quiet_NaN();
  double max_stress_estimated_error = std::numeric_limits<double>::quiet_NaN();
};

// Per-link extremes over every computed step, whatever output.every, output.links or
// output.points write: over the whole run (the ExtremeSet base) and, with output.extremes_after,
// over the settled part t >= extremes_after (`settled`).
struct LinkExtremes : ExtremeSet {
  std::string name;
  bool rigid = false;  // no DOFs: no columns in the CSV files, nothing but the name in the summary
  bool has_moment = false, has_stress = false;  // computed: moment or stress was asked for
  bool has_settled = false;  // output.extremes_after given: `settled` holds the steps from then on
  ExtremeSet settled;
};

// An observer of the steps: observe(t, u) at every computed step with the model's elements at t.
class Extremes {
 public:
  // with_moment: the moment's extremes too, where the link reports them (run, steady); a sweep's
  // speeds report deflection and stress only.
  Extremes(const Scene& scene, const ElasticModel& model, bool with_moment = true);
  void observe(double t, const Vector& u);
  const std::vector<LinkExtremes>& links() const { return links_; }

 private:
  const ElasticModel& model_;
  std::vector<LinkExtremes> links_;
  std::vector<unsigned> fields_;        // per link: the fields observe() computes
  std::vector<StationOutput> values_;   // per link, observe()'s buffers
  Eigen::VectorXd local_;
  bool settled_ = false;
  double settled_from_ = 0;  // output.extremes_after (s), when given
};

}  // namespace flexlink
