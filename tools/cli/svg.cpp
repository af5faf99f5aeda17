#include "svg.hpp"

#include "plot.hpp"

namespace gaitid::cli {

std::string svg_plot(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                     const std::vector<Series>& series) {
  // The labels carry their units already ("time (s)"); plot.hpp gives the nice ticks and the legend
  // above the axes.
  plot::Chart c;
  c.title = title;
  c.x.label = xlabel;
  plot::Panel p;
  p.y.label = ylabel;
  p.height = 280;
  for (const auto& s : series) {
    plot::Line l;
    l.label = s.label;
    l.color = s.color;
    l.x = s.x;
    l.y = s.y;
    p.lines.push_back(std::move(l));
  }
  c.panels.push_back(std::move(p));
  return plot::render(c);
}

}  // namespace gaitid::cli
