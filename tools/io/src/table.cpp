#include "gaitid/io/table.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gaitid::io {

namespace {
std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}
}  // namespace

int Table::find(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

int Table::column(const std::string& name) const {
  int i = find(name);
  if (i >= 0) return i;
  std::string list;
  const std::size_t shown = std::min<std::size_t>(names.size(), 200);
  for (std::size_t k = 0; k < shown; ++k) list += (k ? ", " : "") + names[k];
  if (names.size() > shown) list += ", ... (" + std::to_string(names.size()) + " in all)";
  throw ReadError(source.empty() ? std::string("<table>") : source,
                  "no column '" + name + "'; the file has the columns: " +
                      (list.empty() ? std::string("(none)") : list));
}

const std::vector<double>& Table::operator[](const std::string& name) const {
  return columns[static_cast<std::size_t>(column(name))];
}
std::vector<double>& Table::operator[](const std::string& name) {
  return columns[static_cast<std::size_t>(column(name))];
}

int Table::add_column(std::string name, std::string unit, std::vector<double> values) {
  if (values.size() != time.size())
    throw ReadError(source.empty() ? std::string("<table>") : source, "column '" + name + "'",
                    std::to_string(time.size()) + " values", std::to_string(values.size()));
  names.push_back(std::move(name));
  units.push_back(std::move(unit));
  columns.push_back(std::move(values));
  return static_cast<int>(names.size() - 1);
}

double Table::mean_dt() const {
  if (time.size() < 2) return 0.0;
  return (time.back() - time.front()) / static_cast<double>(time.size() - 1);
}

double interpolate(const std::vector<double>& time, const std::vector<double>& values, double t) {
  if (time.empty()) return std::nan("");
  if (t <= time.front()) return values.front();
  if (t >= time.back()) return values.back();
  auto it = std::upper_bound(time.begin(), time.end(), t);
  std::size_t j = static_cast<std::size_t>(it - time.begin());
  std::size_t i = j - 1;
  double w = (t - time[i]) / (time[j] - time[i]);
  return values[i] + w * (values[j] - values[i]);
}

void check_time_increasing(const Table& t, std::size_t first_data_line) {
  for (std::size_t r = 0; r < t.time.size(); ++r) {
    const std::string where =
        first_data_line ? at_line(first_data_line + r) : "row " + std::to_string(r + 1);
    if (!std::isfinite(t.time[r]))
      throw ReadError(t.source, where, "a finite time stamp", fmt(t.time[r]));
    if (r > 0 && !(t.time[r] > t.time[r - 1]))
      throw ReadError(t.source, where, "time increasing beyond " + fmt(t.time[r - 1]) + " s",
                      fmt(t.time[r]) + " s (non-increasing time)");
  }
}

Table resample_uniform(const Table& in, double rate_hz) {
  if (in.time.empty()) return resample_uniform(in, rate_hz, 0.0, -1.0);
  return resample_uniform(in, rate_hz, in.time.front(), in.time.back());
}

Table resample_uniform(const Table& in, double rate_hz, double t0, double t_end) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw ReadError(in.source, "resampling", "a positive rate", fmt(rate_hz) + " Hz");
  check_time_increasing(in);
  Table out;
  out.source = in.source;
  out.names = in.names;
  out.units = in.units;
  out.columns.assign(in.columns.size(), {});
  if (in.time.empty() || t_end < t0) return out;
  const double span = t_end - t0;
  if (span * rate_hz > 1e8)
    throw ReadError(in.source, "resampling", "fewer than 1e8 samples", fmt(span * rate_hz));
  const std::size_t n = static_cast<std::size_t>(std::floor(span * rate_hz + 1e-6)) + 1;
  out.time.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.time[k] = t0 + static_cast<double>(k) / rate_hz;
  for (auto& c : out.columns) c.resize(n);
  std::size_t j = 0;  // in.time[j] <= t < in.time[j+1]
  for (std::size_t k = 0; k < n; ++k) {
    const double t = out.time[k];
    while (j + 1 < in.time.size() && in.time[j + 1] <= t) ++j;
    const bool last = (j + 1 >= in.time.size());
    double w = 0.0;
    if (!last) w = (t - in.time[j]) / (in.time[j + 1] - in.time[j]);
    if (t < in.time.front()) w = 0.0;
    for (std::size_t c = 0; c < in.columns.size(); ++c) {
      const auto& v = in.columns[c];
      out.columns[c][k] = (last || w == 0.0) ? v[j] : v[j] + w * (v[j + 1] - v[j]);
    }
  }
  return out;
}

std::vector<Gap> fill_gaps(Table& t, double max_gap_s) {
  // First find and validate every gap, then fill: on a throw the table is unchanged.
  std::vector<Gap> gaps;
  std::vector<std::size_t> gap_col;
  const std::size_t n = t.time.size();
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const auto& v = t.columns[c];
    std::size_t r = 0;
    while (r < n) {
      if (!std::isnan(v[r])) {
        ++r;
        continue;
      }
      std::size_t e = r;
      while (e < n && std::isnan(v[e])) ++e;  // [r, e) NaN
      Gap g;
      g.column = t.names[c];
      g.first = r;
      g.count = e - r;
      g.t_start = t.time[r];
      g.t_end = t.time[e - 1];
      const std::string range = fmt(g.t_start) + "-" + fmt(g.t_end) + " s";
      if (r == 0 || e == n) {
        throw ReadError(t.source, "column '" + g.column + "'",
                        "gaps only inside the recording (they are interpolated)",
                        std::to_string(g.count) + " missing samples at " + range +
                            (g.count == n ? " (the whole column)" : "") +
                            ", touching the " + (r == 0 ? "start" : "end") + " of the recording");
      }
      g.span = t.time[e] - t.time[r - 1];
      if (g.span > max_gap_s) {
        throw ReadError(t.source, "column '" + g.column + "'",
                        "gaps no longer than " + fmt(max_gap_s) + " s",
                        "a gap of " + std::to_string(g.count) + " missing samples at " + range +
                            " (bridging " + fmt(g.span) + " s)");
      }
      gaps.push_back(g);
      gap_col.push_back(c);
      r = e;
    }
  }
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    auto& v = t.columns[gap_col[k]];
    const std::size_t r = gaps[k].first, e = r + gaps[k].count;
    const double t0 = t.time[r - 1], t1 = t.time[e], v0 = v[r - 1], v1 = v[e];
    for (std::size_t i = r; i < e; ++i) v[i] = v0 + (v1 - v0) * (t.time[i] - t0) / (t1 - t0);
  }
  return gaps;
}

void check_units(const Table& t) {
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const std::string& u = c < t.units.size() ? t.units[c] : std::string();
    std::vector<double> a;
    a.reserve(t.columns[c].size());
    for (double x : t.columns[c])
      if (std::isfinite(x)) a.push_back(std::fabs(x));
    if (a.empty()) continue;
    std::sort(a.begin(), a.end());
    const double median = a[a.size() / 2], maxv = a.back();
    const std::string where = "column '" + t.names[c] + "' [" + u + "]";
    if (u == "m" && median > 30.0)
      throw ReadError(t.source, where, "values in metres (typically below 30)",
                      "median |value| " + fmt(median) + ", max " + fmt(maxv) +
                          ": looks like millimetres");
    if (u == "mm" && maxv < 3.0 && maxv > 0.0)
      throw ReadError(t.source, where, "values in millimetres",
                      "all |values| <= " + fmt(maxv) + ": looks like metres");
    if (u == "rad" && maxv > 2 * 3.14159265358979 + 0.5)
      throw ReadError(t.source, where, "angles in radians (within +-2 pi)",
                      "max |value| " + fmt(maxv) + ": looks like degrees");
  }
}

}  // namespace gaitid::io
