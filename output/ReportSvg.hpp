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

// Evenly spaced indices 0..n-1, at most `max` of them, always including the first and last.
std::vector<int> sample(int n, int max);

}  // namespace flexlink::svg
