#include "gaitid/io/gatk2d.hpp"

#include <cmath>

#include "text_util.hpp"

namespace gaitid::io {
using namespace detail;

namespace {

std::string gatk_unit(const std::string& name) {
  auto ends = [&](const char* s) {
    const std::string e(s);
    return name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".PosX") || ends(".PosY") || ends(".PosZ")) return "m";
  if (ends(".ForX") || ends(".ForY") || ends(".ForZ")) return "N";
  if (ends(".MomX") || ends(".MomY") || ends(".MomZ")) return "N.m";
  return "";
}

Table parse_lines(const std::vector<std::string>& lines, const std::string& src) {
  Table t;
  t.source = src;
  std::size_t li = 0;
  while (li < lines.size() && trim(lines[li]).empty()) ++li;
  if (li == lines.size()) throw ReadError(src, at_line(1), "a '%' header line naming the columns", "an empty file");
  std::string head = trim(lines[li]);
  if (head.empty() || head[0] != '%')
    throw ReadError(src, at_line(li + 1), "a '%' header line (e.g. '% TimeStamp<TAB>RSHO.PosX...')",
                    "'" + head.substr(0, 40) + "'");
  std::vector<std::string> names;
  for (auto& f : split(head.substr(1), '\t')) names.push_back(trim(f));
  if (names.empty() || names[0] != "TimeStamp")
    throw ReadError(src, at_line(li + 1), "the first column 'TimeStamp'", "'" + (names.empty() ? "" : names[0]) + "'");
  for (std::size_t i = 1; i < names.size(); ++i) {
    if (names[i].empty())
      throw ReadError(src, at_line(li + 1), "a column name in field " + std::to_string(i + 1), "an empty field");
    t.names.push_back(names[i]);
    t.units.push_back(gatk_unit(names[i]));
    t.columns.emplace_back();
  }
  for (++li; li < lines.size(); ++li) {
    if (trim(lines[li]).empty()) continue;
    const auto f = split(lines[li], '\t');
    if (f.size() != names.size())
      throw ReadError(src, at_line(li + 1), std::to_string(names.size()) + " tab-separated fields",
                      std::to_string(f.size()));
    const double tm = number_or_throw(f[0], src, li + 1, "TimeStamp");
    if (!std::isfinite(tm)) throw ReadError(src, at_line(li + 1), "a finite time stamp", "'" + trim(f[0]) + "'");
    if (!t.time.empty() && !(tm > t.time.back()))
      throw ReadError(src, at_line(li + 1), "time increasing beyond " + std::to_string(t.time.back()) + " s",
                      std::to_string(tm) + " s (non-increasing time)");
    t.time.push_back(tm);
    for (std::size_t c = 1; c < f.size(); ++c) t.columns[c - 1].push_back(number_or_throw(f[c], src, li + 1, names[c]));
  }
  if (t.time.size() < 2) throw ReadError(src, "data rows", "at least 2 rows", std::to_string(t.time.size()));
  check_units(t);
  return t;
}

}  // namespace

Table parse_gatk2d(const std::string& text, const std::string& source_name) {
  return parse_lines(split_lines(text), source_name);
}

Table read_gatk2d(const std::string& path) { return parse_lines(read_lines(path), path); }

}  // namespace gaitid::io
