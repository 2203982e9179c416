#include "core/Error.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace flexlink {

InputError::InputError(const std::string& where, const std::string& message)
    : Error(where + ": " + message) {}

std::string printable(std::string_view text, std::size_t max) {
  std::string out;
  const std::size_t shown = std::min(text.size(), max);
  for (std::size_t i = 0; i < shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  if (shown < text.size()) out += fmt::format("... ({} characters)", text.size());
  return out;
}

}  // namespace flexlink
