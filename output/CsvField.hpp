#pragma once
// A CSV field as RFC 4180 writes it: as it is, or in double quotes (with its quotes doubled) when
// it holds a comma, a double quote, a line break, or leading/trailing blanks that a reader could
// trim. Link and joint names with such characters head columns of the CSV files; control
// characters in names are refused when the scene is read (core/Scene.cpp).
#include <string>

namespace flexlink {

inline std::string csv_field(const std::string& text) {
  const bool quote = text.find_first_of(",\"\r\n") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quote) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

}  // namespace flexlink
