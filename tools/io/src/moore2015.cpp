#include "gaitid/io/moore2015.hpp"

#include <cmath>

#include "text_util.hpp"

namespace gaitid::io {
using namespace detail;

std::string moore2015_unit(const std::string& c) {
  auto has = [&](const char* s) { return c.find(s) != std::string::npos; };
  if (c == "time") return "s";
  if (has("Moment")) return "N.m";
  if (has("Angle")) return "rad";
  if (has("BeltSpeed")) return "m/s";
  if (has("GRF")) return "N";
  if (has("COP") || has("Foot_") || has("COM_")) return "m";
  return "";
}

namespace {

Table parse_raw_lines(const std::vector<std::string>& lines, const std::string& src) {
  Table t;
  t.source = src;
  if (lines.empty()) throw ReadError(src, at_line(1), "a header row 'time,...'", "an empty file");
  auto names = split(lines[0], ',');
  for (auto& n : names) n = trim(n);
  if (names.empty() || names[0] != "time")
    throw ReadError(src, at_line(1), "a header row starting with 'time'",
                    "'" + lines[0].substr(0, 40) + "'");
  for (std::size_t i = 1; i < names.size(); ++i) {
    if (names[i].empty())
      throw ReadError(src, at_line(1), "a column name in field " + std::to_string(i + 1), "an empty field");
    t.names.push_back(names[i]);
    t.units.push_back(moore2015_unit(names[i]));
    t.columns.emplace_back();
  }
  read_csv_rows(lines, 1, src, t);
  if (t.time.size() < 2)
    throw ReadError(src, "data rows", "at least 2 rows", std::to_string(t.time.size()));
  return t;
}

Moore2015Events parse_events_lines(const std::vector<std::string>& lines, const std::string& src) {
  Moore2015Events ev;
  ev.source = src;
  if (lines.empty()) throw ReadError(src, at_line(1), "a header row 'lto,rto,lhs,rhs'", "an empty file");
  auto names = split(lines[0], ',');
  int idx[4] = {-1, -1, -1, -1};
  const char* want[4] = {"lto", "rto", "lhs", "rhs"};
  for (std::size_t i = 0; i < names.size(); ++i)
    for (int k = 0; k < 4; ++k)
      if (lower(trim(names[i])) == want[k]) idx[k] = static_cast<int>(i);
  for (int k = 0; k < 4; ++k)
    if (idx[k] < 0)
      throw ReadError(src, at_line(1), std::string("a column '") + want[k] + "' (lto,rto,lhs,rhs)",
                      "'" + lines[0].substr(0, 60) + "'");
  std::vector<double>* out[4] = {&ev.lto, &ev.rto, &ev.lhs, &ev.rhs};
  std::size_t last = 0;  // the last row: NaN there is a recording that stopped mid-stride
  for (std::size_t li = 1; li < lines.size(); ++li)
    if (!trim(lines[li]).empty()) last = li;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    if (trim(lines[li]).empty()) continue;
    auto f = split(lines[li], ',');
    if (f.size() != names.size())
      throw ReadError(src, at_line(li + 1), std::to_string(names.size()) + " fields",
                      std::to_string(f.size()));
    for (int k = 0; k < 4; ++k) {
      double v = number_or_throw(f[static_cast<std::size_t>(idx[k])], src, li + 1, want[k]);
      if (std::isnan(v) && li == last) {
        ev.incomplete.push_back(want[k]);
        continue;
      }
      if (!std::isfinite(v))
        throw ReadError(src, at_line(li + 1), std::string("a finite time for ") + want[k] + (li == last ? "" : " (NaN is read in the last row only, where a recording stopped mid-stride)"),
                        "'" + f[idx[k]] + "'");
      if (!out[k]->empty() && !(v > out[k]->back()))
        throw ReadError(src, at_line(li + 1),
                        std::string(want[k]) + " increasing beyond " + std::to_string(out[k]->back()),
                        std::to_string(v) + " (non-increasing time)");
      out[k]->push_back(v);
    }
  }
  if (!ev.incomplete.empty()) {
    std::string cols;
    for (const auto& c : ev.incomplete) cols += (cols.empty() ? "" : ", ") + c;
    ev.notes.push_back(src + ": " + at_line(last + 1) + ", the last row, has NaN for " + cols +
                       " (the recording stopped mid-stride): those events are left out and the incomplete stride skipped");
  }
  return ev;
}

}  // namespace

Table read_moore2015_raw(const std::string& path) { return parse_raw_lines(read_lines(path), path); }
Table parse_moore2015_raw(const std::string& text, const std::string& source_name) {
  return parse_raw_lines(split_lines(text), source_name);
}
Table read_moore2015(const std::string& path, double rate_hz) {
  return resample_uniform(read_moore2015_raw(path), rate_hz);
}
Moore2015Events read_moore2015_events(const std::string& path) {
  return parse_events_lines(read_lines(path), path);
}
Moore2015Events parse_moore2015_events(const std::string& text, const std::string& source_name) {
  return parse_events_lines(split_lines(text), source_name);
}

}  // namespace gaitid::io
