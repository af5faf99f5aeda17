#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace gaitid::cli::plot {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kMinus = "\xe2\x88\x92";  // U+2212

std::string superscript(int e) {
  static const char* const d[] = {"\xe2\x81\xb0", "\xc2\xb9", "\xc2\xb2", "\xc2\xb3", "\xe2\x81\xb4",
                                  "\xe2\x81\xb5", "\xe2\x81\xb6", "\xe2\x81\xb7", "\xe2\x81\xb8", "\xe2\x81\xb9"};
  std::string s = e < 0 ? "\xe2\x81\xbb" : "";  // U+207B superscript minus
  for (char c : std::to_string(std::abs(e))) s += d[c - '0'];
  return s;
}
std::string with_minus(std::string s) {
  if (!s.empty() && s[0] == '-') s = kMinus + s.substr(1);
  return s;
}
std::string strip_zeros(std::string s) {
  if (s.find('.') == std::string::npos) return s;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}
std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", std::max(0, decimals), v);
  std::string s = b;
  if (s == "-0" || (s.rfind("-0.", 0) == 0 && s.find_first_not_of("-0.") == std::string::npos)) s = s.substr(1);
  return with_minus(s);
}
/// Mantissa with `decimals` decimals times 10^e.
std::string scientific(double v, int e, int decimals) {
  const double m = v / std::pow(10.0, e);
  std::string ms = strip_zeros(fixed(m, decimals));  // 1.0 x 10^9 is 10^9
  const std::string one = "1", minus_one = std::string(kMinus) + "1";
  if (ms == one) return "10" + superscript(e);
  if (ms == minus_one) return std::string(kMinus) + "10" + superscript(e);
  return ms + "\xc3\x97" "10" + superscript(e);  // U+00D7
}
std::string f1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  std::string s = b;
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  if (s == "-0") s = "0";
  return s;
}
/// Rough width of sans-serif text (px): what the layout reserves for it.
double text_width(const std::string& s, double font) {
  double n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;  // count code points, not bytes
  return 0.58 * font * n;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add_positive(double v) { if (v > 0) add(v); }
};

Ticks axis_ticks(const Range& r, const Axis& a, int target) {
  if (a.log && r.lo > 0 && std::isfinite(r.hi)) return log_ticks(r.lo, r.hi);
  return a.tight ? tight_ticks(r.lo, r.hi, target) : nice_ticks(r.lo, r.hi, target);
}

/// Position along an axis: pixel a at t.lo, b at t.hi.
double map(const Ticks& t, double v, double a, double b) {
  if (t.log) return a + (std::log10(v) - std::log10(t.lo)) / (std::log10(t.hi) - std::log10(t.lo)) * (b - a);
  return a + (v - t.lo) / (t.hi - t.lo) * (b - a);
}

// Legend entries laid out in rows above the plotting area.
struct LegendItem {
  enum Kind { Stroke, Box, Dot } kind = Stroke;
  std::string label, color, dash;
  double width = 1.6;
  bool points = false;
  LegendItem(Kind k, std::string l, std::string c, std::string d = "", double w = 1.6, bool p = false)
      : kind(k), label(std::move(l)), color(std::move(c)), dash(std::move(d)), width(w), points(p) {}
};
double legend_height(const std::vector<LegendItem>& items, double x0, double x1) {
  if (items.empty()) return 0;
  double x = x0, rows = 1;
  for (const auto& it : items) {
    const double w = 26 + text_width(it.label, 11) + 14;
    if (x + w > x1 && x > x0) { x = x0; ++rows; }
    x += w;
  }
  return rows * 16;
}
void draw_legend(std::ostringstream& o, const std::vector<LegendItem>& items, double x0, double x1, double y0) {
  double x = x0, y = y0 + 11;
  for (const auto& it : items) {
    const double w = 26 + text_width(it.label, 11) + 14;
    if (x + w > x1 && x > x0) { x = x0; y += 16; }
    if (it.kind == LegendItem::Box) {
      o << "<rect x=\"" << f1(x) << "\" y=\"" << f1(y - 8) << "\" width=\"20\" height=\"9\" fill=\"" << it.color
        << "\" stroke=\"#999\" stroke-width=\"0.5\"/>";
    } else if (it.kind == LegendItem::Dot) {
      o << "<circle cx=\"" << f1(x + 10) << "\" cy=\"" << f1(y - 4) << "\" r=\"3\" fill=\"" << it.color << "\"/>";
    } else {
      o << "<line x1=\"" << f1(x) << "\" y1=\"" << f1(y - 4) << "\" x2=\"" << f1(x + 20) << "\" y2=\"" << f1(y - 4) << "\" stroke=\""
        << it.color << "\" stroke-width=\"" << it.width << "\"" << (it.dash.empty() ? "" : " stroke-dasharray=\"" + it.dash + "\"") << "/>";
      if (it.points) o << "<circle cx=\"" << f1(x + 10) << "\" cy=\"" << f1(y - 4) << "\" r=\"2.5\" fill=\"" << it.color << "\"/>";
    }
    o << "<text x=\"" << f1(x + 25) << "\" y=\"" << f1(y) << "\" font-size=\"11\">" << escape(it.label) << "</text>";
    x += w;
  }
  o << "\n";
}

void svg_open(std::ostringstream& o, double w, double h, const std::string& title) {
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << f1(w) << " " << f1(h) << "\" width=\"" << f1(w) << "\" height=\""
    << f1(h) << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"11\" role=\"img\"";
  if (!title.empty()) o << " aria-label=\"" << escape(title) << "\"";
  o << ">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!title.empty()) {
    // 13 px, smaller where a long title would run past the edges (bold glyphs about 7 % wider).
    const double fs = std::clamp(13.0 * (w - 12.0) / std::max(1.0, 1.07 * text_width(title, 13.0)), 8.0, 13.0);
    o << "<text x=\"" << f1(w / 2) << "\" y=\"17\" text-anchor=\"middle\" font-size=\"" << f1(fs) << "\" font-weight=\"bold\">" << escape(title)
      << "</text>\n";
  }
}

void polyline(std::ostringstream& o, const std::vector<std::pair<double, double>>& pts, const Line& l) {
  if (pts.size() < 2) return;
  o << "<polyline fill=\"none\" stroke=\"" << l.color << "\" stroke-width=\"" << l.width << "\" stroke-linejoin=\"round\"";
  if (!l.dash.empty()) o << " stroke-dasharray=\"" << l.dash << "\"";
  o << " points=\"";
  for (std::size_t i = 0; i < pts.size(); ++i) o << (i ? " " : "") << f1(pts[i].first) << "," << f1(pts[i].second);
  o << "\"/>\n";
}
}  // namespace

Ticks nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) { lo = 0; hi = 1; }
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
    const double d = lo != 0.0 ? 0.1 * std::abs(lo) : 1.0;
    lo -= d;
    hi += d;
  }
  target = std::max(1, target);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double m = f <= 1.0 + 1e-9 ? 1.0 : f <= 2.0 + 1e-9 ? 2.0 : f <= 5.0 + 1e-9 ? 5.0 : 10.0;
  Ticks t;
  t.step = m * mag;
  const double k0 = std::floor(lo / t.step + 1e-9), k1 = std::ceil(hi / t.step - 1e-9);
  t.lo = k0 * t.step;
  t.hi = k1 * t.step;
  for (double k = k0; k <= k1 + 0.5; k += 1.0) t.values.push_back(k == 0.0 ? 0.0 : k * t.step);
  return t;
}

Ticks tight_ticks(double lo, double hi, int target) {
  Ticks t = nice_ticks(lo, hi, target);
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return t;
  t.lo = lo;
  t.hi = hi;
  std::vector<double> in;
  for (double v : t.values)
    if (v >= lo - 1e-9 * t.step && v <= hi + 1e-9 * t.step) in.push_back(v);
  // Rounding the step up can leave two ticks inside (0 and 0.5 on 0 .. 0.86): take the next finer step.
  if (in.size() < 3 && target < 64) return tight_ticks(lo, hi, 2 * target);
  t.values = in;
  return t;
}

Ticks log_ticks(double lo, double hi) {
  Ticks t;
  t.log = true;
  if (!(lo > 0) || !(hi > 0) || !std::isfinite(lo) || !std::isfinite(hi)) { lo = 1; hi = 10; }
  if (lo > hi) std::swap(lo, hi);
  if (hi <= lo * (1 + 1e-12)) { lo /= 2; hi *= 2; }
  const int e0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9)), e1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  const bool fine = std::log10(hi) - std::log10(lo) < 3.0;
  std::vector<double> cand;
  for (int e = e0; e <= e1; ++e)
    for (double m : {1.0, 2.0, 5.0})
      if (m == 1.0 || fine) cand.push_back(m * std::pow(10.0, e));
  // The enclosing ticks, and every candidate between them.
  double a = cand.front(), b = cand.back();
  for (double c : cand) if (c <= lo * (1 + 1e-9)) a = c;
  for (auto it = cand.rbegin(); it != cand.rend(); ++it) if (*it >= hi * (1 - 1e-9)) b = *it;
  for (double c : cand) if (c >= a && c <= b) t.values.push_back(c);
  t.lo = a;
  t.hi = b;
  t.step = 0;
  return t;
}

std::string tick_label(double v, const Ticks& t) {
  if (v == 0.0) return "0";
  const int e = static_cast<int>(std::floor(std::log10(std::abs(v)) + 1e-9));
  if (t.log) {
    if (e >= 5 || e < -3) {
      const double m = v / std::pow(10.0, e);
      return scientific(v, e, std::abs(m - std::round(m)) < 1e-6 ? 0 : 1);
    }
    return fixed(v, std::max(0, -e));
  }
  const int se = static_cast<int>(std::floor(std::log10(t.step) + 1e-9));
  const double big = std::max(std::abs(t.lo), std::abs(t.hi));
  if (big >= 1e5 || (t.step < 1e-3 && big < 1e-2)) return scientific(v, e, std::max(0, e - se));
  return fixed(v, std::max(0, -se));
}

std::string number(double v, int digits) {
  if (std::isnan(v)) return "\xe2\x80\x93";  // en dash
  if (std::isinf(v)) return v > 0 ? "\xe2\x88\x9e" : std::string(kMinus) + "\xe2\x88\x9e";
  if (v == 0.0) return "0";
  const int e = static_cast<int>(std::floor(std::log10(std::abs(v))));
  if (e >= 5 || e < -3) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*e", std::max(0, digits - 1), v);
    std::string s = b;
    const auto epos = s.find('e');
    const std::string mant = strip_zeros(s.substr(0, epos));
    const int ex = std::stoi(s.substr(epos + 1));
    return with_minus(mant) + "\xc3\x97" "10" + superscript(ex);
  }
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", std::max(0, digits - 1 - e), v);
  return with_minus(strip_zeros(b));
}

std::string escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string Axis::title() const {
  if (unit.empty()) return label;
  return label + " (" + (unit == "1" ? std::string("\xe2\x80\x93") : unit) + ")";
}

std::string render(const Chart& c) {
  const double W = c.width, L = 62, R = 26;  // R: half a scientific tick label at the right end
  const double x0 = L, x1 = W - R;
  std::vector<LegendItem> legend;
  for (const auto& s : c.spans)
    if (s.legend && !s.label.empty()) legend.push_back({LegendItem::Box, s.label, s.fill});
  for (const auto& p : c.panels) {
    for (const auto& l : p.lines)
      if (l.legend && !l.label.empty())
        legend.push_back({l.line ? LegendItem::Stroke : LegendItem::Dot, l.label, l.color, l.dash, l.width, l.points});
    for (const auto& h : p.hlines)
      if (h.legend && !h.label.empty()) legend.push_back({LegendItem::Stroke, h.label, h.color, h.dash, 1.2});
  }
  for (const auto& v : c.vlines)
    if (v.legend && !v.label.empty()) legend.push_back({LegendItem::Stroke, v.label, v.color, v.dash, 1.2});
  const double top = c.title.empty() ? 6 : 26;
  const double lh = legend_height(legend, x0, x1);
  const bool tags = std::any_of(c.spans.begin(), c.spans.end(), [](const Span& s) { return !s.tag.empty(); });
  const double strip = tags ? 14 : 0;
  double y = top + lh + strip + 6;
  const double panels_top = y;
  std::vector<double> py;
  for (const auto& p : c.panels) {
    py.push_back(y);
    y += p.height + 12;
  }
  const double panels_bottom = y - 12;
  const double H = panels_bottom + 44;

  Range xr;
  for (double v : c.x.include) xr.add(v);
  for (const auto& p : c.panels)
    for (const auto& l : p.lines)
      for (std::size_t i = 0; i < l.x.size() && i < l.y.size(); ++i)
        if (std::isfinite(l.y[i])) c.x.log ? xr.add_positive(l.x[i]) : xr.add(l.x[i]);
  for (const auto& s : c.spans) { xr.add(s.x0); xr.add(s.x1); }
  for (const auto& v : c.vlines) xr.add(v.x);
  const Ticks xt = axis_ticks(xr, c.x, std::max(3, static_cast<int>((x1 - x0) / 90)));
  auto X = [&](double v) { return map(xt, v, x0, x1); };

  std::ostringstream o;
  svg_open(o, W, H, c.title);
  draw_legend(o, legend, x0, x1, top);
  for (std::size_t k = 0; k < c.panels.size(); ++k) {
    const Panel& p = c.panels[k];
    const double ya = py[k], yb = py[k] + p.height;
    Range yr;
    for (double v : p.y.include) yr.add(v);
    for (const auto& l : p.lines)
      for (std::size_t i = 0; i < l.x.size() && i < l.y.size(); ++i)
        if (std::isfinite(l.x[i])) p.y.log ? yr.add_positive(l.y[i]) : yr.add(l.y[i]);
    for (const auto& h : p.hlines) yr.add(h.y);
    const Ticks yt = axis_ticks(yr, p.y, std::max(2, static_cast<int>(p.height / 45)));
    auto Y = [&](double v) { return map(yt, v, yb, ya); };
    for (const auto& s : c.spans)
      o << "<rect x=\"" << f1(X(s.x0)) << "\" y=\"" << f1(ya) << "\" width=\"" << f1(std::max(0.0, X(s.x1) - X(s.x0))) << "\" height=\""
        << f1(p.height) << "\" fill=\"" << s.fill << "\"/>\n";
    for (double v : yt.values)
      o << "<line x1=\"" << f1(x0) << "\" y1=\"" << f1(Y(v)) << "\" x2=\"" << f1(x1) << "\" y2=\"" << f1(Y(v))
        << "\" stroke=\"#e3e3e3\"/><text x=\"" << f1(x0 - 5) << "\" y=\"" << f1(Y(v) + 4) << "\" text-anchor=\"end\">" << tick_label(v, yt)
        << "</text>\n";
    for (double v : xt.values)
      o << "<line x1=\"" << f1(X(v)) << "\" y1=\"" << f1(ya) << "\" x2=\"" << f1(X(v)) << "\" y2=\"" << f1(yb) << "\" stroke=\"#e3e3e3\"/>";
    o << "\n";
    for (const auto& h : p.hlines)
      o << "<line x1=\"" << f1(x0) << "\" y1=\"" << f1(Y(h.y)) << "\" x2=\"" << f1(x1) << "\" y2=\"" << f1(Y(h.y)) << "\" stroke=\"" << h.color
        << "\" stroke-width=\"1.2\"" << (h.dash.empty() ? "" : " stroke-dasharray=\"" + h.dash + "\"") << "/>\n";
    for (const auto& v : c.vlines)
      o << "<line x1=\"" << f1(X(v.x)) << "\" y1=\"" << f1(ya) << "\" x2=\"" << f1(X(v.x)) << "\" y2=\"" << f1(yb) << "\" stroke=\"" << v.color
        << "\" stroke-width=\"1.2\"" << (v.dash.empty() ? "" : " stroke-dasharray=\"" + v.dash + "\"") << "/>\n";
    for (const auto& l : p.lines) {
      std::vector<std::pair<double, double>> seg;
      for (std::size_t i = 0; i < l.x.size() && i < l.y.size(); ++i) {
        const bool ok = std::isfinite(l.x[i]) && std::isfinite(l.y[i]) && (!c.x.log || l.x[i] > 0) && (!p.y.log || l.y[i] > 0);
        if (ok) seg.emplace_back(X(l.x[i]), Y(l.y[i]));
        if ((!ok || i + 1 == std::min(l.x.size(), l.y.size())) && !seg.empty()) {
          if (l.line) polyline(o, seg, l);
          if (l.points || !l.line)
            for (const auto& [px, pyv] : seg) o << "<circle cx=\"" << f1(px) << "\" cy=\"" << f1(pyv) << "\" r=\"2.5\" fill=\"" << l.color << "\"/>";
          seg.clear();
        }
      }
    }
    o << "<rect x=\"" << f1(x0) << "\" y=\"" << f1(ya) << "\" width=\"" << f1(x1 - x0) << "\" height=\"" << f1(p.height)
      << "\" fill=\"none\" stroke=\"#444\"/>\n";
    const std::string yt_title = p.y.title();
    const double fs = std::clamp(p.height / std::max(1.0, text_width(yt_title, 1.0)), 8.0, 11.0);
    const double cy = 0.5 * (ya + yb);
    o << "<text x=\"13\" y=\"" << f1(cy) << "\" text-anchor=\"middle\" font-size=\"" << f1(fs) << "\" transform=\"rotate(-90 13 " << f1(cy) << ")\">"
      << escape(yt_title) << "</text>\n";
  }
  for (const auto& s : c.spans)
    if (!s.tag.empty())
      o << "<text x=\"" << f1(0.5 * (X(s.x0) + X(s.x1))) << "\" y=\"" << f1(panels_top - 5) << "\" text-anchor=\"middle\" font-size=\"10\" fill=\"#555\">"
        << escape(s.tag) << "</text>\n";
  for (double v : xt.values)
    o << "<text x=\"" << f1(X(v)) << "\" y=\"" << f1(panels_bottom + 15) << "\" text-anchor=\"middle\">" << tick_label(v, xt) << "</text>";
  o << "\n<text x=\"" << f1(0.5 * (x0 + x1)) << "\" y=\"" << f1(panels_bottom + 34) << "\" text-anchor=\"middle\">" << escape(c.x.title()) << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

std::string render(const BandChart& c) {
  double lw = 40;
  for (const auto& r : c.rows) lw = std::max(lw, text_width(r.label, 11) + 12);
  const double W = c.width, L = lw + 8, R = 78;
  const double x0 = L, x1 = W - R;
  std::vector<LegendItem> legend{{LegendItem::Box, "stick", color::kStick},
                                 {LegendItem::Box, "slide", color::kSlide},
                                 {LegendItem::Box, "free (off the floor)", color::kFree}};
  const bool loads = std::any_of(c.rows.begin(), c.rows.end(), [](const BandRow& r) { return !r.load.empty(); });
  if (loads) legend.push_back({LegendItem::Stroke, "normal force, scaled to the row's largest", "#222", "", 1.0});
  const double top = c.title.empty() ? 6 : 26;
  const double lh = legend_height(legend, 10, W - 10);
  const bool tags = std::any_of(c.spans.begin(), c.spans.end(), [](const Span& s) { return !s.tag.empty(); });
  const double row_h = 22, gap = 6;
  const double ya = top + lh + (tags ? 14 : 0) + 6;
  const double yb = ya + static_cast<double>(c.rows.size()) * (row_h + gap) - gap;
  const double H = yb + 44;
  Range xr;
  for (double v : c.x_values) xr.add(v);
  for (const auto& s : c.spans) { xr.add(s.x0); xr.add(s.x1); }
  for (double v : c.x.include) xr.add(v);
  const Ticks xt = axis_ticks(xr, c.x, std::max(3, static_cast<int>((x1 - x0) / 90)));
  auto X = [&](double v) { return map(xt, v, x0, x1); };
  const std::size_t n = c.x_values.size();
  auto edge = [&](std::size_t i) {  // left edge of sample i's cell (i == n: right edge of the last)
    if (n == 1) return i == 0 ? X(c.x_values[0]) - 2 : X(c.x_values[0]) + 2;
    if (i == 0) return X(c.x_values[0] - 0.5 * (c.x_values[1] - c.x_values[0]));
    if (i >= n) return X(c.x_values[n - 1] + 0.5 * (c.x_values[n - 1] - c.x_values[n - 2]));
    return X(0.5 * (c.x_values[i - 1] + c.x_values[i]));
  };
  std::ostringstream o;
  svg_open(o, W, H, c.title);
  draw_legend(o, legend, 10, W - 10, top);
  for (double v : xt.values)
    o << "<line x1=\"" << f1(X(v)) << "\" y1=\"" << f1(ya - 2) << "\" x2=\"" << f1(X(v)) << "\" y2=\"" << f1(yb + 2) << "\" stroke=\"#e3e3e3\"/>";
  o << "\n";
  const char* const fills[] = {color::kFree, color::kStick, color::kSlide};
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    const BandRow& row = c.rows[r];
    const double y = ya + static_cast<double>(r) * (row_h + gap);
    o << "<text x=\"" << f1(L - 6) << "\" y=\"" << f1(y + row_h / 2 + 4) << "\" text-anchor=\"end\">" << escape(row.label) << "</text>\n";
    const std::size_t m = std::min(n, row.state.size());
    for (std::size_t i = 0; i < m;) {
      std::size_t j = i;
      while (j < m && row.state[j] == row.state[i]) ++j;
      const int s = std::clamp(row.state[i], 0, 2);
      o << "<rect x=\"" << f1(edge(i)) << "\" y=\"" << f1(y) << "\" width=\"" << f1(edge(j) - edge(i)) << "\" height=\"" << f1(row_h)
        << "\" fill=\"" << fills[s] << "\"/>";
      i = j;
    }
    o << "<rect x=\"" << f1(edge(0)) << "\" y=\"" << f1(y) << "\" width=\"" << f1(edge(n) - edge(0)) << "\" height=\"" << f1(row_h)
      << "\" fill=\"none\" stroke=\"#999\" stroke-width=\"0.6\"/>\n";
    double mx = 0;
    for (double v : row.load) if (std::isfinite(v)) mx = std::max(mx, v);
    if (mx > 0) {
      Line l;
      l.color = "#222";
      l.width = 1.0;
      std::vector<std::pair<double, double>> pts;
      for (std::size_t i = 0; i < std::min(n, row.load.size()); ++i)
        if (std::isfinite(row.load[i])) pts.emplace_back(X(c.x_values[i]), y + row_h - 2 - (row_h - 4) * std::max(0.0, row.load[i]) / mx);
      polyline(o, pts, l);
      o << "<text x=\"" << f1(x1 + 6) << "\" y=\"" << f1(y + row_h / 2 + 4) << "\" font-size=\"10\" fill=\"#444\">max " << number(mx, 3) << " N</text>\n";
    } else if (!row.load.empty()) {
      o << "<text x=\"" << f1(x1 + 6) << "\" y=\"" << f1(y + row_h / 2 + 4) << "\" font-size=\"10\" fill=\"#444\">no load</text>\n";
    }
  }
  for (const auto& s : c.spans) {
    for (double b : {s.x0, s.x1})
      o << "<line x1=\"" << f1(X(b)) << "\" y1=\"" << f1(ya - 3) << "\" x2=\"" << f1(X(b)) << "\" y2=\"" << f1(yb + 3)
        << "\" stroke=\"#666\" stroke-width=\"0.8\" stroke-dasharray=\"2 2\"/>";
    if (!s.tag.empty())
      o << "<text x=\"" << f1(0.5 * (X(s.x0) + X(s.x1))) << "\" y=\"" << f1(ya - 5) << "\" text-anchor=\"middle\" font-size=\"10\" fill=\"#555\">"
        << escape(s.tag) << "</text>";
    o << "\n";
  }
  o << "<line x1=\"" << f1(x0) << "\" y1=\"" << f1(yb + 4) << "\" x2=\"" << f1(x1) << "\" y2=\"" << f1(yb + 4) << "\" stroke=\"#444\"/>";
  for (double v : xt.values)
    o << "<line x1=\"" << f1(X(v)) << "\" y1=\"" << f1(yb + 4) << "\" x2=\"" << f1(X(v)) << "\" y2=\"" << f1(yb + 8) << "\" stroke=\"#444\"/><text x=\""
      << f1(X(v)) << "\" y=\"" << f1(yb + 19) << "\" text-anchor=\"middle\">" << tick_label(v, xt) << "</text>";
  o << "\n<text x=\"" << f1(0.5 * (x0 + x1)) << "\" y=\"" << f1(yb + 37) << "\" text-anchor=\"middle\">" << escape(c.x.title()) << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

std::string render(const BarChart& c) {
  double lw = 40;
  for (const auto& s : c.categories) lw = std::max(lw, text_width(s, 11) + 12);
  const double W = c.width, L = lw + 8, R = 20;
  const double x0 = L, x1 = W - R;
  std::vector<LegendItem> legend;
  for (const auto& s : c.series) if (!s.label.empty()) legend.push_back({LegendItem::Box, s.label, s.color});
  for (const auto& v : c.vlines) if (v.legend && !v.label.empty()) legend.push_back({LegendItem::Stroke, v.label, v.color, v.dash, 1.2});
  const double top = c.title.empty() ? 6 : 26;
  const double lh = legend_height(legend, 10, W - 10);
  const double bar = 11, ns = static_cast<double>(std::max<std::size_t>(1, c.series.size()));
  const double group = ns * bar + 10;
  const double ya = top + lh + 8;
  const double yb = ya + group * static_cast<double>(c.categories.size());
  const double H = yb + 42;
  Range xr;
  xr.add(0.0);
  for (double v : c.x.include) xr.add(v);
  for (const auto& s : c.series) for (double v : s.values) xr.add(v);
  for (const auto& v : c.vlines) xr.add(v.x);
  const Ticks xt = nice_ticks(xr.lo, xr.hi, std::max(3, static_cast<int>((x1 - x0) / 90)));
  auto X = [&](double v) { return map(xt, v, x0, x1); };
  std::ostringstream o;
  svg_open(o, W, H, c.title);
  draw_legend(o, legend, 10, W - 10, top);
  for (double v : xt.values)
    o << "<line x1=\"" << f1(X(v)) << "\" y1=\"" << f1(ya) << "\" x2=\"" << f1(X(v)) << "\" y2=\"" << f1(yb) << "\" stroke=\"#e3e3e3\"/><text x=\""
      << f1(X(v)) << "\" y=\"" << f1(yb + 15) << "\" text-anchor=\"middle\">" << tick_label(v, xt) << "</text>";
  o << "\n";
  for (std::size_t k = 0; k < c.categories.size(); ++k) {
    const double gy = ya + group * static_cast<double>(k);
    o << "<text x=\"" << f1(L - 6) << "\" y=\"" << f1(gy + group / 2 + 4) << "\" text-anchor=\"end\">" << escape(c.categories[k]) << "</text>";
    for (std::size_t s = 0; s < c.series.size(); ++s) {
      const double v = k < c.series[s].values.size() ? c.series[s].values[k] : kNaN;
      if (!std::isfinite(v)) continue;
      const double a = X(std::min(0.0, v)), b = X(std::max(0.0, v));
      o << "<rect x=\"" << f1(a) << "\" y=\"" << f1(gy + 5 + bar * static_cast<double>(s)) << "\" width=\"" << f1(std::max(0.5, b - a))
        << "\" height=\"" << f1(bar - 1) << "\" fill=\"" << c.series[s].color << "\"><title>" << escape(c.categories[k]) << ", "
        << escape(c.series[s].label) << ": " << number(v) << "</title></rect>";
    }
    o << "\n";
  }
  o << "<line x1=\"" << f1(X(0)) << "\" y1=\"" << f1(ya) << "\" x2=\"" << f1(X(0)) << "\" y2=\"" << f1(yb) << "\" stroke=\"#444\"/>\n";
  for (const auto& v : c.vlines)
    o << "<line x1=\"" << f1(X(v.x)) << "\" y1=\"" << f1(ya) << "\" x2=\"" << f1(X(v.x)) << "\" y2=\"" << f1(yb) << "\" stroke=\"" << v.color
      << "\" stroke-width=\"1.2\"" << (v.dash.empty() ? "" : " stroke-dasharray=\"" + v.dash + "\"") << "/>\n";
  o << "<rect x=\"" << f1(x0) << "\" y=\"" << f1(ya) << "\" width=\"" << f1(x1 - x0) << "\" height=\"" << f1(yb - ya)
    << "\" fill=\"none\" stroke=\"#444\"/>\n";
  o << "<text x=\"" << f1(0.5 * (x0 + x1)) << "\" y=\"" << f1(yb + 33) << "\" text-anchor=\"middle\">" << escape(c.x.title()) << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

namespace {
std::string diverging(double r) {
  // -1 (#2166ac) .. 0 (white) .. +1 (#b2182b)
  r = std::clamp(r, -1.0, 1.0);
  const double a = std::abs(r);
  const int tr = r < 0 ? 0x21 : 0xb2, tg = r < 0 ? 0x66 : 0x18, tb = r < 0 ? 0xac : 0x2b;
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(std::lround(255 + a * (tr - 255))),
                static_cast<int>(std::lround(255 + a * (tg - 255))), static_cast<int>(std::lround(255 + a * (tb - 255))));
  return b;
}
}  // namespace

std::string correlation_matrix(const std::vector<std::string>& names, const std::vector<std::vector<double>>& r) {
  const std::size_t n = names.size();
  double lw = 40;
  for (std::size_t i = 0; i < n; ++i) lw = std::max(lw, text_width(std::to_string(i + 1) + "  " + names[i], 11) + 10);
  const double cell = 42, top = 22, L = lw;
  // Wide enough for the cells and for the colour scale with its label.
  const double W = std::max(L + cell * static_cast<double>(n) + 12, 10 + 200 + 10 + text_width("correlation r (\xe2\x80\x93)", 10) + 8);
  const double H = top + cell * static_cast<double>(n) + 46;
  std::ostringstream o;
  svg_open(o, W, H, "");
  for (std::size_t j = 0; j < n; ++j)
    o << "<text x=\"" << f1(L + cell * (static_cast<double>(j) + 0.5)) << "\" y=\"" << f1(top - 6) << "\" text-anchor=\"middle\" fill=\"#555\">" << j + 1 << "</text>";
  o << "\n";
  for (std::size_t i = 0; i < n; ++i) {
    const double y = top + cell * static_cast<double>(i);
    o << "<text x=\"" << f1(L - 6) << "\" y=\"" << f1(y + cell / 2 + 4) << "\" text-anchor=\"end\"><tspan fill=\"#555\">" << i + 1 << "</tspan>  "
      << escape(names[i]) << "</text>";
    for (std::size_t j = 0; j <= i; ++j) {
      const double v = i < r.size() && j < r[i].size() ? r[i][j] : kNaN;
      const double x = L + cell * static_cast<double>(j);
      const bool ok = std::isfinite(v);
      o << "<rect x=\"" << f1(x) << "\" y=\"" << f1(y) << "\" width=\"" << f1(cell - 1) << "\" height=\"" << f1(cell - 1) << "\" fill=\""
        << (ok ? diverging(v) : std::string("#dddddd")) << "\"><title>" << escape(names[i]) << " ~ " << escape(names[j]) << ": r = " << number(v, 3)
        << "</title></rect>";
      o << "<text x=\"" << f1(x + cell / 2) << "\" y=\"" << f1(y + cell / 2 + 4) << "\" text-anchor=\"middle\" font-size=\"10\" fill=\""
        << (ok && std::abs(v) > 0.6 ? "white" : "black") << "\">" << (ok ? fixed(v, 2) : std::string("\xe2\x80\x93")) << "</text>";
    }
    o << "\n";
  }
  // Colour scale: 21 steps from -1 to 1.
  const double sy = top + cell * static_cast<double>(n) + 12, sw = 200, sx = 10;
  for (int k = 0; k <= 20; ++k)
    o << "<rect x=\"" << f1(sx + sw * k / 21.0) << "\" y=\"" << f1(sy) << "\" width=\"" << f1(sw / 21.0 + 0.3) << "\" height=\"9\" fill=\""
      << diverging(-1.0 + k / 10.0) << "\"/>";
  o << "<rect x=\"" << f1(sx) << "\" y=\"" << f1(sy) << "\" width=\"" << f1(sw) << "\" height=\"9\" fill=\"none\" stroke=\"#999\" stroke-width=\"0.5\"/>";
  o << "<text x=\"" << f1(sx) << "\" y=\"" << f1(sy + 22) << "\" font-size=\"10\">" << kMinus << "1</text><text x=\"" << f1(sx + sw / 2)
    << "\" y=\"" << f1(sy + 22) << "\" font-size=\"10\" text-anchor=\"middle\">0</text><text x=\"" << f1(sx + sw) << "\" y=\"" << f1(sy + 22)
    << "\" font-size=\"10\" text-anchor=\"end\">+1</text><text x=\"" << f1(sx + sw + 10) << "\" y=\"" << f1(sy + 9)
    << "\" font-size=\"10\">correlation r (" << "\xe2\x80\x93" << ")</text>\n";
  o << "</svg>\n";
  return o.str();
}

std::string interval_strip(const IntervalRow& r, double width) {
  const double a = 8, b = width - 8, H = 34, yc = 15;
  const bool log = r.log && r.lower > 0 && r.upper > r.lower;
  Ticks t;
  t.lo = r.lower;
  t.hi = r.upper > r.lower ? r.upper : r.lower + 1;
  t.log = log;
  auto P = [&](double v) {
    if (log) v = std::max(v, t.lo * 1e-12);
    return std::clamp(map(t, v, a, b), a - 6, b + 6);
  };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << f1(width) << " " << f1(H) << "\" width=\"" << f1(width) << "\" height=\"" << f1(H)
    << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"9\" class=\"strip\">";
  o << "<title>value " << number(r.value) << "; 95 % interval " << (r.identifiable && r.has_ci ? "[" + number(r.ci_lo) + ", " + number(r.ci_hi) + "]" : std::string("none"))
    << (r.has_profile ? "; profile [" + number(r.profile_lo) + ", " + number(r.profile_hi) + "]" : std::string(""))
    << "; bounds [" << number(r.lower) << ", " << number(r.upper) << "]" << (log ? " (log axis)" : "")
    << (r.has_source ? "; hand-tuned " + number(r.source) : std::string("")) << "</title>";
  o << "<rect x=\"" << f1(a) << "\" y=\"" << f1(yc - 4) << "\" width=\"" << f1(b - a) << "\" height=\"8\" fill=\"#f2f2f2\" stroke=\"#bbb\" stroke-width=\"0.6\"/>";
  if (!r.identifiable) {
    o << "<rect x=\"" << f1(a) << "\" y=\"" << f1(yc - 4) << "\" width=\"" << f1(b - a) << "\" height=\"8\" fill=\"none\" stroke=\"" << r.color
      << "\" stroke-dasharray=\"3 2\"/><text x=\"" << f1(0.5 * (a + b)) << "\" y=\"" << f1(yc - 6) << "\" text-anchor=\"middle\" fill=\"" << r.color
      << "\">not identifiable</text>";
  } else if (r.has_ci && std::isfinite(r.ci_lo) && std::isfinite(r.ci_hi)) {
    const double lo = P(std::max(r.ci_lo, r.lower)), hi = P(std::min(r.ci_hi, r.upper));
    o << "<rect x=\"" << f1(lo) << "\" y=\"" << f1(yc - 4) << "\" width=\"" << f1(std::max(1.5, hi - lo)) << "\" height=\"8\" fill=\"" << r.color
      << "\" fill-opacity=\"0.35\" stroke=\"" << r.color << "\" stroke-width=\"0.8\"/>";
    if (r.ci_lo < r.lower) o << "<path d=\"M" << f1(a - 6) << " " << f1(yc) << " L" << f1(a) << " " << f1(yc - 5) << " L" << f1(a) << " " << f1(yc + 5) << "Z\" fill=\"" << r.color << "\"/>";
    if (r.ci_hi > r.upper) o << "<path d=\"M" << f1(b + 6) << " " << f1(yc) << " L" << f1(b) << " " << f1(yc - 5) << " L" << f1(b) << " " << f1(yc + 5) << "Z\" fill=\"" << r.color << "\"/>";
  }
  if (r.has_profile && std::isfinite(r.profile_lo) && std::isfinite(r.profile_hi)) {
    const double lo = P(std::max(r.profile_lo, r.lower)), hi = P(std::min(r.profile_hi, r.upper));
    o << "<path d=\"M" << f1(lo) << " " << f1(yc - 9) << " v4 M" << f1(lo) << " " << f1(yc - 7) << " H" << f1(hi) << " M" << f1(hi) << " " << f1(yc - 9)
      << " v4\" stroke=\"#7a0f10\" stroke-width=\"1.5\" fill=\"none\"/>";
  }
  o << "<line x1=\"" << f1(P(r.initial)) << "\" y1=\"" << f1(yc - 6) << "\" x2=\"" << f1(P(r.initial)) << "\" y2=\"" << f1(yc + 6)
    << "\" stroke=\"#888\" stroke-width=\"1.2\"/>";
  if (r.has_source) {
    const double x = P(std::clamp(r.source, r.lower, r.upper));
    o << "<path d=\"M" << f1(x) << " " << f1(yc - 5) << " l5 5 l-5 5 l-5 -5 Z\" fill=\"white\" stroke=\"black\" stroke-width=\"1.2\"/>";
  }
  o << "<circle cx=\"" << f1(P(r.value)) << "\" cy=\"" << f1(yc) << "\" r=\"3.5\" fill=\"" << r.color << "\" stroke=\"white\" stroke-width=\"0.8\"/>";
  o << "<text x=\"" << f1(a) << "\" y=\"" << f1(H - 2) << "\" fill=\"#666\">" << number(r.lower, 3) << "</text><text x=\"" << f1(b) << "\" y=\"" << f1(H - 2)
    << "\" text-anchor=\"end\" fill=\"#666\">" << number(r.upper, 3) << "</text>";
  if (log) o << "<text x=\"" << f1(0.5 * (a + b)) << "\" y=\"" << f1(H - 2) << "\" text-anchor=\"middle\" fill=\"#999\">log scale</text>";
  o << "</svg>";
  return o.str();
}

}  // namespace gaitid::cli::plot
