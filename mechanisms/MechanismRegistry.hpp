#pragma once
#include <memory>
#include <string>

#include "core/Registry.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

// mechanism.type -> Mechanism. The second argument is the model form ("load" | "moment").
using MechanismRegistry = Registry<Mechanism, const std::string&>;
const MechanismRegistry& mechanisms();

}  // namespace flexlink
