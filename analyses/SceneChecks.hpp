#pragma once
// The checks of a scene that need its built model, in one place for `flexlink validate`, `info`
// and the Python module's load/set/validate: the report's options and the output selection
// (output.links / output.points against the model's links and stations, stress asked of a link
// that gives none). InputError naming the scene key.
#include "core/Scene.hpp"
#include "model/ElasticModel.hpp"

namespace flexlink {

void check_outputs(const Scene& scene, const ElasticModel& model);

// Whether step `step` of `last` is recorded: every output.every-th from t = 0, and the last one
// (run, the steady cycle, the Python module's in-memory runs).
inline bool recorded_step(long step, long last, long every) { return step % every == 0 || step == last; }

}  // namespace flexlink
