#include "gaitid/lab/column_map.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include "gaitid/io/error.hpp"
#include "lab_util.hpp"

namespace gaitid::lab {

using namespace detail;

SeriesKind coordinate_kind(const std::string& c) { return c == "pelvis_tx" || c == "pelvis_ty" ? SeriesKind::Length : SeriesKind::Angle; }


ColumnMap col(const std::string& c, double sign, double offset) {
  ColumnMap m;
  m.column = c;
  m.sign = sign;
  m.offset = offset;
  return m;
}
ColumnMap constant(double v) {
  ColumnMap m;
  m.constant = true;
  m.value = v;
  return m;
}


/// The mapped series in SI on the table's own time base, short NaN gaps filled (listed in gaps).
std::vector<double> read_series(const SpecContext& cx, const SeriesSource& src, const ColumnMap& m, const std::string& key, SeriesKind kind,
                                double max_gap_s, std::vector<std::string>* gaps) {
  const io::Table& t = *src.table;
  if (m.constant) return std::vector<double>(t.rows(), m.value);
  if (m.from_markers || m.from_floor) return std::vector<double>(t.rows(), 0.0);  // replaced once the feet are placed
  int ci = t.find(m.column);
  if (ci < 0) {
    std::string have;
    for (const auto& n : t.names) have += (have.empty() ? "" : ", ") + n;
    throw std::runtime_error(cx.path + ": " + key + ": column '" + m.column + "' is not in " + t.source +
                             " (the file has: " + have + ")");
  }
  const auto c = static_cast<std::size_t>(ci);
  io::Table one;
  one.source = t.source;
  one.time = t.time;
  one.names = {m.column};
  one.units = {t.units[c]};
  one.columns = {t.columns[c]};
  try {
    for (const auto& g : io::fill_gaps(one, max_gap_s))
      if (gaps)
        gaps->push_back(t.source + ": " + m.column + ": " + std::to_string(g.count) + " samples " + fixed3(g.t_start) +
                        "-" + fixed3(g.t_end) + " s filled linearly");
  } catch (const io::ReadError& e) {
    throw std::runtime_error(cx.path + ": " + key + ": " + e.what());
  }
  std::vector<double> v = one.columns[0];
  double scale = 1.0;
  const std::string file_unit = t.units[c];
  std::string unit = m.unit;
  if (kind == SeriesKind::Angle) {
    std::string declared = src.unit_known ? file_unit : (src.angles_in_degrees ? "deg" : "rad");
    if (unit.empty()) unit = declared;
    if (!declared.empty() && unit != declared)
      cx.fail(key + ".unit", "says " + unit + " but " + t.source + " stores " + m.column + " in " + declared +
                                 (src.unit_known ? "" : (src.angles_in_degrees ? " (inDegrees=yes)" : " (inDegrees=no)")));
    double big = 0;
    for (double x : v) if (std::isfinite(x)) big = std::max(big, std::abs(x));
    if (unit == "rad" && big > 2 * M_PI + 0.5)
      cx.fail(key, "column " + m.column + " of " + t.source + " reaches " + fmt(big) + ": that looks like degrees, not radians");
    scale = unit == "deg" ? kDeg : 1.0;
  } else if (kind == SeriesKind::Length) {
    if (unit.empty()) unit = file_unit.empty() ? "m" : file_unit;
    const double med = std::abs(median(v));
    if (unit == "m" && med > 30)
      cx.fail(key, "column " + m.column + " of " + t.source + " has a median of " + fmt(med) + ": that looks like millimetres, not metres");
    if (unit == "mm" && med < 3 && med > 0)
      cx.fail(key, "column " + m.column + " of " + t.source + " has a median of " + fmt(med) + ": that looks like metres, not millimetres");
    scale = unit == "mm" ? 1e-3 : 1.0;
  }
  for (double& x : v) x = m.sign * (x * scale) + m.offset;
  return v;
}

std::vector<double> on_time(const std::vector<double>& from_t, const std::vector<double>& v, const std::vector<double>& to_t) {
  std::vector<double> out;
  out.reserve(to_t.size());
  for (double t : to_t) out.push_back(io::interpolate(from_t, v, t));
  return out;
}

}  // namespace gaitid::lab
