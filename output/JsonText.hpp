#pragma once
// A JSON string literal's contents: quotes, backslashes and control characters escaped. Every
// summary.json writer uses it (a scene path or a link name may hold any of them).
#include <string>

#include <fmt/format.h>

namespace flexlink {

inline std::string json_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", static_cast<int>(c));
    else out += c;
  }
  return out;
}

}  // namespace flexlink
