#include "gaitid/io/opensim.hpp"

#include <cmath>

#include "text_util.hpp"

namespace gaitid::io {
using namespace detail;

namespace {

TrcData parse_trc_lines(const std::vector<std::string>& lines, const std::string& src) {
  TrcData d;
  d.table.source = src;
  if (lines.size() < 5)
    throw ReadError(src, at_line(lines.size() + 1), "the 5 header lines of a .trc file",
                    "end of file after " + std::to_string(lines.size()) + " lines");
  if (lines[0].rfind("PathFileType", 0) != 0)
    throw ReadError(src, at_line(1), "'PathFileType ...'", "'" + lines[0].substr(0, 40) + "'");
  auto keys = split(lines[1], '\t');
  auto vals = split(lines[2], '\t');
  std::map<std::string, std::string> kv;
  for (std::size_t i = 0; i < keys.size() && i < vals.size(); ++i) kv[trim(keys[i])] = trim(vals[i]);
  auto need = [&](const std::string& k) -> std::string {
    auto it = kv.find(k);
    if (it == kv.end() || it->second.empty())
      throw ReadError(src, at_line(3), "a value for header key '" + k + "'", "none");
    return it->second;
  };
  d.data_rate = number_or_throw(need("DataRate"), src, 3, "DataRate");
  d.camera_rate = kv.count("CameraRate") ? number_or_throw(kv["CameraRate"], src, 3, "CameraRate")
                                         : d.data_rate;
  const double nm_d = number_or_throw(need("NumMarkers"), src, 3, "NumMarkers");
  const double nf_d = number_or_throw(need("NumFrames"), src, 3, "NumFrames");
  if (!(nm_d >= 0 && nm_d < 100000 && nm_d == std::floor(nm_d)))
    throw ReadError(src, at_line(3), "a marker count 0..99999", need("NumMarkers"));
  if (!(nf_d >= 0 && nf_d < 1e8 && nf_d == std::floor(nf_d)))
    throw ReadError(src, at_line(3), "a frame count", need("NumFrames"));
  const std::size_t nm = static_cast<std::size_t>(nm_d), nf = static_cast<std::size_t>(nf_d);
  d.file_units = need("Units");
  double scale;
  const std::string ul = lower(d.file_units);
  if (ul == "mm") scale = 1e-3;
  else if (ul == "cm") scale = 1e-2;
  else if (ul == "m") scale = 1.0;
  else throw ReadError(src, at_line(3), "Units mm, cm or m", "'" + d.file_units + "'");

  auto names = split(lines[3], '\t');
  if (names.size() < 2 || trim(names[0]) != "Frame#" || trim(names[1]) != "Time")
    throw ReadError(src, at_line(4), "'Frame#<TAB>Time<TAB>markers...'",
                    "'" + lines[3].substr(0, 40) + "'");
  for (std::size_t i = 2; i < names.size(); ++i) {
    std::string n = trim(names[i]);
    if (!n.empty()) d.markers.push_back(n);
  }
  if (d.markers.size() != nm)
    throw ReadError(src, at_line(4), std::to_string(nm) + " marker names (NumMarkers)",
                    std::to_string(d.markers.size()));
  for (const auto& m : d.markers)
    for (const char* ax : {".x", ".y", ".z"}) {
      d.table.names.push_back(m + ax);
      d.table.units.push_back("m");
      d.table.columns.emplace_back();
    }
  std::vector<std::size_t> line_of_row;
  for (std::size_t li = 5; li < lines.size(); ++li) {
    const std::string& l = lines[li];
    if (trim(l).empty()) continue;
    auto f = split(l, '\t');
    if (f.size() == 1) f = split_ws(l);
    while (f.size() > 2 + 3 * nm && trim(f.back()).empty()) f.pop_back();
    if (f.size() < 2)
      throw ReadError(src, at_line(li + 1), "Frame# and Time", "'" + l.substr(0, 40) + "'");
    if (f.size() > 2 + 3 * nm)
      throw ReadError(src, at_line(li + 1), std::to_string(2 + 3 * nm) + " fields",
                      std::to_string(f.size()));
    double fr = number_or_throw(f[0], src, li + 1, "Frame#");
    double t = number_or_throw(f[1], src, li + 1, "Time");
    d.frames.push_back(std::isfinite(fr) && std::fabs(fr) < 2e9 ? static_cast<int>(fr) : -1);
    d.table.time.push_back(t);
    line_of_row.push_back(li + 1);
    for (std::size_t c = 0; c < 3 * nm; ++c) {
      double v = (2 + c < f.size()) ? number_or_throw(f[2 + c], src, li + 1, d.table.names[c])
                                    : std::nan("");
      d.table.columns[c].push_back(v * scale);
    }
  }
  if (d.table.time.size() != nf)
    throw ReadError(src, "data rows", std::to_string(nf) + " frames (NumFrames)",
                    std::to_string(d.table.time.size()) + " rows");
  for (std::size_t r = 1; r < d.table.time.size(); ++r)
    if (!(d.table.time[r] > d.table.time[r - 1]))
      throw ReadError(src, at_line(line_of_row[r]), "time increasing beyond " +
                          std::to_string(d.table.time[r - 1]) + " s",
                      std::to_string(d.table.time[r]) + " s (non-increasing time)");
  // Values against the declared unit: check on the file's own numbers.
  Table raw;
  raw.source = src;
  for (std::size_t c = 0; c < d.table.columns.size(); ++c) {
    raw.names.push_back(d.table.names[c]);
    raw.units.push_back(ul);
    std::vector<double> v = d.table.columns[c];
    for (auto& x : v) x /= scale;
    raw.columns.push_back(std::move(v));
  }
  if (ul == "m" || ul == "mm") check_units(raw);
  return d;
}

StorageData parse_storage_lines(const std::vector<std::string>& lines, const std::string& src) {
  StorageData d;
  d.table.source = src;
  std::size_t li = 0;
  bool found_end = false;
  for (; li < lines.size(); ++li) {
    const std::string l = trim(lines[li]);
    if (li == 0) d.title = l;
    if (l == "endheader") {
      found_end = true;
      ++li;
      break;
    }
    auto eq = l.find('=');
    if (eq != std::string::npos) d.header[trim(l.substr(0, eq))] = trim(l.substr(eq + 1));
  }
  if (!found_end)
    throw ReadError(src, at_line(lines.size() + 1), "a header ending with 'endheader'",
                    "end of file");
  if (d.header.count("inDegrees")) {
    std::string v = lower(d.header["inDegrees"]);
    if (v == "yes") d.in_degrees = true;
    else if (v == "no") d.in_degrees = false;
    else throw ReadError(src, "header key inDegrees", "yes or no", "'" + d.header["inDegrees"] + "'");
  }
  while (li < lines.size() && trim(lines[li]).empty()) ++li;
  if (li >= lines.size())
    throw ReadError(src, at_line(li + 1), "a column-name row after endheader", "end of file");
  auto names = split_ws(lines[li]);
  if (names.empty() || lower(names[0]) != "time")
    throw ReadError(src, at_line(li + 1), "a column-name row starting with 'time'",
                    "'" + lines[li].substr(0, 40) + "'");
  if (d.header.count("nColumns")) {
    double nc;
    if (!parse_number(d.header["nColumns"], nc, false) || nc != static_cast<double>(names.size()))
      throw ReadError(src, at_line(li + 1), d.header["nColumns"] + " columns (nColumns)",
                      std::to_string(names.size()) + " column names");
  }
  const std::size_t header_line = li + 1;
  for (std::size_t i = 1; i < names.size(); ++i) {
    d.table.names.push_back(names[i]);
    d.table.units.push_back("");
    d.table.columns.emplace_back();
  }
  std::vector<std::size_t> line_of_row;
  for (++li; li < lines.size(); ++li) {
    if (trim(lines[li]).empty()) continue;
    auto f = split_ws(lines[li]);
    if (f.size() != names.size())
      throw ReadError(src, at_line(li + 1), std::to_string(names.size()) + " fields",
                      std::to_string(f.size()));
    d.table.time.push_back(number_or_throw(f[0], src, li + 1, "time"));
    for (std::size_t c = 1; c < f.size(); ++c)
      d.table.columns[c - 1].push_back(number_or_throw(f[c], src, li + 1, names[c]));
    line_of_row.push_back(li + 1);
  }
  if (d.header.count("nRows")) {
    double nr;
    if (!parse_number(d.header["nRows"], nr, false) ||
        nr != static_cast<double>(d.table.time.size()))
      throw ReadError(src, "data rows after " + at_line(header_line), d.header["nRows"] + " rows (nRows)",
                      std::to_string(d.table.time.size()) + " rows");
  }
  for (std::size_t r = 0; r < d.table.time.size(); ++r) {
    if (!std::isfinite(d.table.time[r]))
      throw ReadError(src, at_line(line_of_row[r]), "a finite time", "NaN/inf");
    if (r > 0 && !(d.table.time[r] > d.table.time[r - 1]))
      throw ReadError(src, at_line(line_of_row[r]),
                      "time increasing beyond " + std::to_string(d.table.time[r - 1]) + " s",
                      std::to_string(d.table.time[r]) + " s (non-increasing time)");
  }
  return d;
}

}  // namespace

TrcData read_trc(const std::string& path) { return parse_trc_lines(read_lines(path), path); }
TrcData parse_trc(const std::string& text, const std::string& source_name) {
  return parse_trc_lines(split_lines(text), source_name);
}
StorageData read_storage(const std::string& path) {
  return parse_storage_lines(read_lines(path), path);
}
StorageData parse_storage(const std::string& text, const std::string& source_name) {
  return parse_storage_lines(split_lines(text), source_name);
}

}  // namespace gaitid::io
