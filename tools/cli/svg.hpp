#pragma once
// One SVG line plot per file (fit and diagnose write them beside the HTML page); drawn by plot.hpp.
#include <string>
#include <vector>

namespace gaitid::cli {
struct Series {
  std::string label, color;
  std::vector<double> x, y;
};
std::string svg_plot(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                     const std::vector<Series>& series);
}  // namespace gaitid::cli
