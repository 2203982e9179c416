#include "core/Error.hpp"

namespace flexlink {

InputError::InputError(const std::string& where, const std::string& message)
    : Error(where + ": " + message) {}

}  // namespace flexlink
