#pragma once
// The report's SVG plotting: line plots with axes, ticks, labels and a legend as inline SVG, and the
// small helpers the page needs (HTML escaping, nice tick steps, even sampling of stations).
#include <string>
#include <vector>

namespace flexlink::svg {

// Line colours, cycled.
extern const char* const kPalette[10];

std::string escape(const std::string& s);
// Largest of 1, 2, 5 times a power of ten not above x (x > 0).
double nice_floor(double x);
// Tick step close to range/5 from 1, 2, 5 times a power of ten.
double nice_step(double range);

struct Series {
  std::string name;
  std::vector<double> x, y;
};

// One line plot as inline SVG, with axes, ticks, labels and a legend.
std::string svg_plot(const std::string& cls, const std::string& title, const std::string& xlabel,
                     const std::string& ylabel, const std::vector<Series>& series);

// A length unit for an axis whose values reach max_abs metres: mm from 1 mm up, µm from 1 µm, nm
// below (and mm for 0), so the tick labels read as plain numbers. value_in_unit = metres * scale.
struct LengthUnit {
  double scale = 1e3;
  const char* name = "mm";
};
LengthUnit length_unit(double max_abs);

// Evenly spaced indices 0..n-1, at most `max` of them, always including the first and last.
std::vector<int> sample(int n, int max);

}  // namespace flexlink::svg
