#include "gaitid/io/gaitid_csv.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "text_util.hpp"

namespace gaitid::io {
using namespace detail;

namespace {
const char* kMagic = "# gaitid trial v1";

// "name[unit]" -> name, unit
bool split_header_field(const std::string& field, std::string& name, std::string& unit) {
  std::string f = trim(field);
  auto lb = f.find('[');
  if (lb == std::string::npos || f.empty() || f.back() != ']') return false;
  name = trim(f.substr(0, lb));
  unit = f.substr(lb + 1, f.size() - lb - 2);
  if (name.empty() || unit.find('[') != std::string::npos || unit.find(']') != std::string::npos)
    return false;
  return true;
}

bool bad_token(const std::string& s) {
  return s.find_first_of(",[]\n\r") != std::string::npos;
}

Trial parse_lines(const std::vector<std::string>& lines, const std::string& src) {
  Trial tr;
  Table& t = tr.table;
  t.source = src;
  if (lines.empty() || trim(lines[0]) != kMagic)
    throw ReadError(src, at_line(1), std::string("the first line '") + kMagic + "'",
                    lines.empty() ? std::string("an empty file") : "'" + lines[0].substr(0, 40) + "'");
  std::size_t li = 1;
  for (; li < lines.size(); ++li) {
    const std::string l = trim(lines[li]);
    if (l.empty()) continue;
    if (l[0] != '#') break;
    std::string body = trim(l.substr(1));
    auto colon = body.find(':');
    if (colon == std::string::npos || trim(body.substr(0, colon)).empty())
      throw ReadError(src, at_line(li + 1), "a metadata line '# key: value'", "'" + l.substr(0, 60) + "'");
    tr.metadata.emplace_back(trim(body.substr(0, colon)), trim(body.substr(colon + 1)));
  }
  if (li >= lines.size())
    throw ReadError(src, at_line(li + 1), "a header row 'time[s],name[unit],...'", "end of file");
  const std::size_t header_line = li + 1;
  auto fields = split(lines[li], ',');
  std::string n, u;
  if (!split_header_field(fields[0], n, u) || n != "time" || u != "s")
    throw ReadError(src, at_line(header_line), "a header row starting with 'time[s]'",
                    "'" + trim(fields[0]).substr(0, 40) + "'");
  for (std::size_t i = 1; i < fields.size(); ++i) {
    if (!split_header_field(fields[i], n, u))
      throw ReadError(src, at_line(header_line),
                      "field " + std::to_string(i + 1) + " of the form 'name[unit]'",
                      "'" + trim(fields[i]).substr(0, 40) + "'");
    if (t.find(n) >= 0)
      throw ReadError(src, at_line(header_line), "unique column names", "'" + n + "' twice");
    t.names.push_back(n);
    t.units.push_back(u);
    t.columns.emplace_back();
  }
  read_csv_rows(lines, li + 1, src, t);
  check_units(t);
  return tr;
}
}  // namespace

std::string Trial::meta(const std::string& key, const std::string& fallback) const {
  for (const auto& kv : metadata)
    if (kv.first == key) return kv.second;
  return fallback;
}

Trial read_gaitid_csv(const std::string& path) { return parse_lines(read_lines(path), path); }
Trial parse_gaitid_csv(const std::string& text, const std::string& source_name) {
  return parse_lines(split_lines(text), source_name);
}

std::string format_gaitid_csv(const Trial& tr) {
  const Table& t = tr.table;
  const std::string src = t.source.empty() ? std::string("<trial>") : t.source;
  if (t.names.size() != t.columns.size() || t.units.size() != t.names.size())
    throw ReadError(src, "table", "as many names and units as columns",
                    std::to_string(t.names.size()) + " names, " + std::to_string(t.units.size()) +
                        " units, " + std::to_string(t.columns.size()) + " columns");
  std::ostringstream o;
  o.precision(17);
  o << kMagic << '\n';
  for (const auto& kv : tr.metadata) {
    if (kv.first.empty() || kv.first.find_first_of(":\n\r") != std::string::npos ||
        kv.second.find_first_of("\n\r") != std::string::npos)
      throw ReadError(src, "metadata key '" + kv.first + "'", "a key without ':' or line breaks",
                      "a forbidden character");
    o << "# " << kv.first << ": " << kv.second << '\n';
  }
  o << "time[s]";
  for (std::size_t c = 0; c < t.names.size(); ++c) {
    if (t.names[c].empty() || bad_token(t.names[c]) || bad_token(t.units[c]))
      throw ReadError(src, "column '" + t.names[c] + "'", "a name and unit without , [ ] or line breaks",
                      "'" + t.names[c] + "[" + t.units[c] + "]'");
    if (t.columns[c].size() != t.time.size())
      throw ReadError(src, "column '" + t.names[c] + "'", std::to_string(t.time.size()) + " values",
                      std::to_string(t.columns[c].size()));
    o << ',' << t.names[c] << '[' << t.units[c] << ']';
  }
  o << '\n';
  auto put = [&](double v) {
    if (std::isnan(v)) o << "nan";
    else if (std::isinf(v)) o << (v > 0 ? "inf" : "-inf");
    else o << v;
  };
  for (std::size_t r = 0; r < t.time.size(); ++r) {
    put(t.time[r]);
    for (const auto& c : t.columns) {
      o << ',';
      put(c[r]);
    }
    o << '\n';
  }
  return o.str();
}

void write_gaitid_csv(const std::string& path, const Trial& trial) {
  namespace fs = std::filesystem;
  const std::string text = format_gaitid_csv(trial);
  static std::atomic<unsigned> counter{0};
  fs::path target(path);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  fs::path tmp = dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) +
                        "." + std::to_string(counter++));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw ReadError(path, "writing", "a writable folder '" + dir.string() + "'",
                      "cannot create temporary file " + tmp.string());
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw ReadError(path, "writing", "all " + std::to_string(text.size()) + " bytes written",
                      "a write error on " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw ReadError(path, "writing", "renaming the temporary file over the target",
                    ec.message());
  }
}

}  // namespace gaitid::io
