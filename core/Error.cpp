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
    // UTF-8 C1 controls (U+0080..U+009F: NEL is a line break to some readers) and U+2028/U+2029.
    else if (c == 0xc2 && i + 1 < text.size() && (static_cast<unsigned char>(text[i + 1]) & 0xe0) == 0x80)
      out += fmt::format("\\u{:04x}", static_cast<unsigned char>(text[i + 1])), ++i;
    else if (c == 0xe2 && i + 2 < text.size() && text[i + 1] == '\x80' &&
             (text[i + 2] == '\xa8' || text[i + 2] == '\xa9'))
      out += fmt::format("\\u{:04x}", 0x2000 + static_cast<unsigned char>(text[i + 2]) - 0x80), i += 2;
    else out += static_cast<char>(c);
  }
  if (shown < text.size()) out += fmt::format("... ({} characters)", text.size());
  return out;
}

}  // namespace flexlink
