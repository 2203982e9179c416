#pragma once
// A whole-number command-line option read in decimal only: CLI11 converts integers with strtoll's
// base 0, so "016" would be 14 (octal) and "0x10" 16. This transform runs on the text before the
// conversion: it takes digits only (leading zeros are decimal: "016" is 16), checks the range, and
// hands CLI11 the number without leading zeros. Its message is short: "--modes: 0 is not a whole
// number from 1 to 1000" (CLI11's own range check prints the bounds of a double, 300 digits).
#include <CLI/CLI.hpp>

#include <string>

namespace flexlink {

inline CLI::Validator decimal_count(long low, long high) {
  return CLI::Validator(
      [low, high](std::string& text) -> std::string {
        const std::string range = std::to_string(low) + " to " + std::to_string(high);
        const std::size_t start = text.empty() || text[0] != '+' ? 0 : 1;
        bool digits = start < text.size();
        for (std::size_t i = start; i < text.size(); ++i) digits = digits && text[i] >= '0' && text[i] <= '9';
        std::string shown = text.substr(0, 40) + (text.size() > 40 ? "..." : "");
        for (char& c : shown)
          if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
        if (!digits) return "'" + shown + "' is not a whole number (decimal digits) from " + range;
        const std::size_t first = text.find_first_not_of('0', start);
        const std::string number = first == std::string::npos ? "0" : text.substr(first);
        if (number.size() > 18 || std::stol(number) < low || std::stol(number) > high)
          return "'" + shown + "' is not a whole number from " + range;
        text = number;
        return {};
      },
      "INT in [" + std::to_string(low) + ", " + std::to_string(high) + "]", "decimal_count");
}

}  // namespace flexlink
