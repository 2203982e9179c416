#pragma once
#include <memory>
#include <optional>

#include "core/Registry.hpp"
#include "core/SceneReader.hpp"
#include "integrators/Integrator.hpp"

namespace flexlink {

// integrator.type -> Integrator.
using IntegratorRegistry = Registry<Integrator>;
const IntegratorRegistry& integrators();
// The scheme a scene asks for (its `integrator:` map), or the default when it names none:
// Newmark's average acceleration (beta 1/4, gamma 1/2), written here once.
std::unique_ptr<Integrator> make_integrator(const std::optional<SceneNode>& integrator);

}  // namespace flexlink
