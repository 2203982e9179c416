#pragma once
#include "core/Registry.hpp"
#include "integrators/Integrator.hpp"

namespace flexlink {

// integrator.type -> Integrator.
using IntegratorRegistry = Registry<Integrator>;
const IntegratorRegistry& integrators();

}  // namespace flexlink
