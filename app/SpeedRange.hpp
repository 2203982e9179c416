#pragma once
// The command line's speed ranges (flexlink sweep --speed, and flexlink.speed_range() in Python).
#include <string>
#include <vector>

namespace flexlink {

// Parses FROM:TO:STEP (rad/s) or with an "rpm" suffix on the whole (e.g. 500:3000:25rpm); InputError
// naming --speed otherwise.
std::vector<double> parse_speed_range(const std::string& text);

}  // namespace flexlink
