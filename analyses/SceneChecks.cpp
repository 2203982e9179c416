#include "analyses/SceneChecks.hpp"

#include "output/Recorder.hpp"
#include "output/Report.hpp"

namespace flexlink {

void check_outputs(const Scene& scene, const ElasticModel& model) {
  Report::check_options(scene, model);
  RecordRows columns(scene, model);  // selects the columns as run does, and refuses what does not fit
}

}  // namespace flexlink
