#pragma once
#include <memory>
#include <string>

#include "core/Registry.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink {

// mechanism.type -> MechanismParts (the mechanism and its link elements), through the mechanism's
// YAML adapter (read_four_bar() etc.). The second argument is the model form ("load" | "moment").
using MechanismRegistry = Registry<MechanismParts, const std::string&>;
const MechanismRegistry& mechanisms();

}  // namespace flexlink
