#pragma once
// Internal helpers for the text readers (not installed).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gaitid/io/error.hpp"
#include "gaitid/io/table.hpp"

namespace gaitid::io::detail {

inline std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r' || s[b] == '\n' || s[b] == '\0')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r' || s[e - 1] == '\n' ||
                   s[e - 1] == '\0'))
    --e;
  return s.substr(b, e - b);
}

inline void chomp(std::string& s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n')) s.pop_back();
}

/// Split on one delimiter character, keeping empty fields.
inline std::vector<std::string> split(const std::string& s, char delim) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == delim) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

/// Split on runs of blanks (space/tab).
inline std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      if (!cur.empty()) out.push_back(cur), cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

/// Strict number parse: whole field must be a number ("nan"/"NaN" allowed, empty -> NaN when
/// allow_empty). Returns false on failure.
inline bool parse_number(const std::string& field, double& out, bool allow_empty = true) {
  std::string f = trim(field);
  if (f.empty()) {
    if (!allow_empty) return false;
    out = std::nan("");
    return true;
  }
  const char* b = f.c_str();
  char* e = nullptr;
  out = std::strtod(b, &e);
  if (e == b || *e != '\0') return false;
  return true;
}

inline double number_or_throw(const std::string& field, const std::string& file, std::size_t line,
                              const std::string& what) {
  double v;
  if (!parse_number(field, v)) {
    std::string shown = field.size() > 40 ? field.substr(0, 40) + "..." : field;
    throw ReadError(file, at_line(line), "a number for " + what, "'" + shown + "'");
  }
  return v;
}

inline std::ifstream open_or_throw(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReadError(path, "cannot open file", "an existing, readable file", "nothing (missing or unreadable)");
  return in;
}

/// Reads a whole file into lines (no line ending characters).
inline std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(in, l)) {
    chomp(l);
    lines.push_back(l);
  }
  return lines;
}

/// Lines from an in-memory buffer (for the fuzzer / tests).
inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) {
    chomp(l);
    lines.push_back(l);
  }
  return lines;
}

/// The data rows of a comma-separated table (gaitid's CSV, Moore 2015's), lines[first] onwards: blank
/// lines skipped, each row with as many fields as the header (t.names plus the time), time in field 0
/// finite and increasing, every other field a number (empty: NaN). Appends to t.time and t.columns,
/// whose names are set. Every error names the file, the line, what was expected and what was found.
inline void read_csv_rows(const std::vector<std::string>& lines, std::size_t first, const std::string& src, Table& t) {
  const std::size_t n_fields = t.names.size() + 1;
  for (std::size_t li = first; li < lines.size(); ++li) {
    if (trim(lines[li]).empty()) continue;
    auto f = split(lines[li], ',');
    if (f.size() != n_fields)
      throw ReadError(src, at_line(li + 1), std::to_string(n_fields) + " comma-separated fields", std::to_string(f.size()));
    double tm = number_or_throw(f[0], src, li + 1, "time");
    if (!std::isfinite(tm)) throw ReadError(src, at_line(li + 1), "a finite time stamp", "'" + trim(f[0]) + "'");
    if (!t.time.empty() && !(tm > t.time.back()))
      throw ReadError(src, at_line(li + 1), "time increasing beyond " + std::to_string(t.time.back()) + " s",
                      std::to_string(tm) + " s (non-increasing time)");
    t.time.push_back(tm);
    for (std::size_t c = 1; c < f.size(); ++c) t.columns[c - 1].push_back(number_or_throw(f[c], src, li + 1, t.names[c - 1]));
  }
}

inline std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace gaitid::io::detail
