#pragma once
// Minimal SVG line plots (no plotting library is packaged that we want to depend on).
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
