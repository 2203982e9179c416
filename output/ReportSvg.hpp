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


// A shaded band between two curves lo(x) and hi(x) (e.g. a natural frequency's min/max over a
// revolution against the crank speed).
struct Band {
  std::string name;
  std::vector<double> x, lo, hi;
};

// A marked point with a short label beside it (a peak, a crossing).
struct Marker {
  double x = 0, y = 0;
  std::string label;
};

// A chart with more than lines: the plot of svg_plot plus dots (scatter series without a line),
// bands, vertical shaded zones (x0..x1, e.g. unstable speed ranges), horizontal reference lines
// (e.g. rho = 1), markers with labels, and optional fixed axis ranges and size (a complex plane
// needs equal scales). Everything is clipped to the plot frame; non-finite values are not drawn.
struct Chart {
  std::string cls, title, xlabel, ylabel;
  std::vector<Series> lines;
  std::vector<Series> dots;
  std::vector<Band> bands;
  std::vector<std::pair<double, double>> zones;
  std::string zone_name;  // legend entry of the zones (none when empty)
  std::vector<std::pair<double, std::string>> hlines;  // value, legend name
  std::vector<Marker> markers;
  // Lines drawn without a legend entry each but one shared entry (e.g. the harmonics k ω), a label
  // at their right end.
  std::vector<Series> guides;
  std::string guide_name;
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  // fixed ranges when lo < hi, else from the data
  double width = 640, height = 300;
};
std::string svg_chart(const Chart& chart);

}  // namespace flexlink::svg
