#pragma once
/// \file plot.hpp
/// Small SVG charts for gaitid's reports: axes with "nice" ticks (steps of 1, 2 or 5 x 10^n), a unit on
/// every axis, stacked panels sharing the x axis (the angle fit with its residual under it), shaded
/// spans (the stance sub-phases), reference lines (a profile's threshold), contact bands, horizontal
/// bar charts and a correlation matrix. The legend is laid out above the plotting area, never on the
/// data. Output is deterministic (the same input gives the same bytes), with no ids and no scripts,
/// so many charts can be inlined in one HTML page.
///
/// Hand-written rather than a library. Debian packages PLplot (libplplot-dev) and MathGL (libmgl-dev),
/// drawing libraries with their own fonts and page model, and gnuplot-iostream, which drives a gnuplot
/// process at run time; none has the contact bands, interval strips or legend-outside-the-data layout
/// here as a chart type, so they would be composed by hand on top of a dependency all the same. No
/// templating library either (libctemplate-dev): one page of a few sections is written by plain code.
#include <string>
#include <utility>
#include <vector>

namespace gaitid::cli::plot {

/// The colours used everywhere, one meaning each.
namespace color {
inline constexpr const char* kMeasured = "#000000";   ///< measured data
inline constexpr const char* kSimulated = "#d62728";  ///< the fitted model
inline constexpr const char* kHeldOut = "#1f77b4";    ///< the fitted model on held-out trials
inline constexpr const char* kCandidate = "#9467bd";  ///< the diagnosis' candidate extension
inline constexpr const char* kOrthosis = "#2ca02c";   ///< the AFO's own moment / energy
inline constexpr const char* kMuscle = "#ff7f0e";     ///< the scaled muscle moment alpha*M
inline constexpr const char* kReference = "#7f7f7f";  ///< hand-tuned values, thresholds, zero lines
inline constexpr const char* kStick = "#3b6ea8";      ///< a contact sphere sticking
inline constexpr const char* kSlide = "#f0a030";      ///< a contact sphere sliding
inline constexpr const char* kFree = "#f4f4f4";       ///< a contact sphere off the floor
}  // namespace color

/// Ticks of an axis: from `lo` to `hi` in steps of `step`, both ends multiples of the step.
struct Ticks {
  double lo = 0, hi = 1, step = 1;
  std::vector<double> values;
  bool log = false;  ///< values are decades (and 2, 5 within them) of a logarithmic axis
};

/// Linear ticks covering [lo, hi]: the step is the smallest of 1, 2, 5 x 10^n not below
/// (hi - lo) / target, and the ends are the data's rounded outward to multiples of it.
/// A degenerate range (lo == hi, or not finite) is widened around its value.
Ticks nice_ticks(double lo, double hi, int target = 5);
/// The same step, but the range [lo, hi] kept as it is and only the multiples of the step inside it
/// as tick values (an end that is within 1e-9 steps of a multiple counts as one).
Ticks tight_ticks(double lo, double hi, int target = 5);
/// Logarithmic ticks covering [lo, hi] (both > 0): decades, plus 2 and 5 within them when the range
/// spans less than three decades; the ends are the enclosing tick values.
Ticks log_ticks(double lo, double hi);
/// A tick's label: as many decimals as the step needs, U+2212 for the minus sign, "a×10ⁿ" for values of
/// 10^5 and above (and below 10^-3 on a linear axis).
std::string tick_label(double v, const Ticks& t);

/// A number in running text and tables: `digits` significant digits, trailing zeros dropped,
/// U+2212 minus, scientific "a×10ⁿ" outside [10^-3, 10^5); "–" for NaN, "∞" for infinity.
std::string number(double v, int digits = 4);
/// Escapes &, <, >, " for HTML and SVG text.
std::string escape(const std::string& s);

/// An axis: what it shows and its unit ("deg", "N", "% of stance"; "1" for a pure number, shown as
/// "(–)"). `include` values are kept inside the range (0 for forces, a threshold line).
struct Axis {
  std::string label, unit;
  std::vector<double> include;
  bool log = false;
  /// The range is the data's (and `include`'s) exactly, the ticks the nice values inside it: for a time
  /// axis, where rounding the end out to a tick would leave an empty band after toe off.
  bool tight = false;
  std::string title() const;
};

struct Line {
  std::string label, color;
  std::vector<double> x, y;
  double width = 1.6;
  std::string dash;          ///< SVG stroke-dasharray, empty: solid
  bool points = false;       ///< markers at each point as well (profile grids)
  bool line = true;          ///< false: markers only
  bool legend = true;
  Line() = default;
  Line(std::string label_, std::string color_, std::vector<double> x_, std::vector<double> y_, double width_ = 1.6, std::string dash_ = "",
       bool points_ = false, bool line_ = true, bool legend_ = true)
      : label(std::move(label_)), color(std::move(color_)), x(std::move(x_)), y(std::move(y_)), width(width_), dash(std::move(dash_)),
        points(points_), line(line_), legend(legend_) {}
};
/// A horizontal reference line across the panel.
struct HLine {
  double y = 0;
  std::string label, color = color::kReference, dash = "5 3";
  bool legend = true;
};
/// A vertical reference line across every panel.
struct VLine {
  double x = 0;
  std::string label, color = color::kReference, dash = "5 3";
  bool legend = true;
};
/// A shaded x range across every panel; `tag` is written in the strip above the top panel (stance
/// sub-phases), `label` goes in the legend (when legend is true).
struct Span {
  double x0 = 0, x1 = 0;
  std::string fill = "#eeeeee", tag, label;
  bool legend = false;
};

struct Panel {
  Axis y;
  std::vector<Line> lines;
  std::vector<HLine> hlines;
  double height = 220;       ///< px of the plotting area
};

/// One or more panels stacked over a shared x axis.
struct Chart {
  std::string title;
  Axis x;
  std::vector<Panel> panels;
  std::vector<Span> spans;
  std::vector<VLine> vlines;
  double width = 640;
};
std::string render(const Chart& c);

/// Contact bands: one row per sphere, coloured by its state at each sample, its normal force drawn
/// over the row (scaled to the row's maximum, written at the row's right end).
struct BandRow {
  std::string label;
  std::vector<int> state;      ///< per sample: 0 free, 1 stick, 2 slide
  std::vector<double> load;    ///< per sample (N); may be empty
};
struct BandChart {
  std::string title;
  Axis x;
  std::vector<double> x_values;  ///< sample positions
  std::vector<BandRow> rows;
  std::vector<Span> spans;       ///< drawn as tagged boundaries, not fills (the bands carry the colour)
  double width = 640;
};
std::string render(const BandChart& c);

/// Horizontal grouped bars: one group per category, one bar per series.
struct BarSeries {
  std::string label, color;
  std::vector<double> values;  ///< per category; NaN: no bar
};
struct BarChart {
  std::string title;
  Axis x;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  std::vector<VLine> vlines;
  double width = 640;
};
std::string render(const BarChart& c);

/// A correlation matrix: the lower triangle, each cell coloured from −1 (blue) through 0 (white) to +1
/// (red), with its value; rows named, columns numbered. NaN cells are hatched grey.
std::string correlation_matrix(const std::vector<std::string>& names, const std::vector<std::vector<double>>& r);

/// One parameter drawn against its bounds: a strip from `lower` to `upper` (log when `log`), the 95 %
/// interval as a bar (an arrow where it leaves the box; the whole strip hatched when not identifiable),
/// the profile interval as a line above it, the value as a dot, the initial value as a tick and the
/// source's hand-tuned value as an open diamond.
struct IntervalRow {
  double lower = 0, upper = 1, value = 0, initial = 0;
  double ci_lo = 0, ci_hi = 0;
  bool has_ci = true, identifiable = true;
  bool has_profile = false;
  double profile_lo = 0, profile_hi = 0;
  bool has_source = false;
  double source = 0;
  bool log = false;
  std::string color = color::kSimulated;
};
std::string interval_strip(const IntervalRow& r, double width = 300);

}  // namespace gaitid::cli::plot
