#include "gaitid/io/events.hpp"

#include <cmath>
#include <stdexcept>

namespace gaitid::io {

std::vector<StanceWindow> detect_stance(const std::vector<double>& t, const std::vector<double>& f,
                                        const StanceOptions& o) {
  if (t.size() != f.size())
    throw std::invalid_argument("detect_stance: time and force sizes differ (" +
                                std::to_string(t.size()) + " vs " + std::to_string(f.size()) + ")");
  if (o.off_threshold > o.on_threshold)
    throw std::invalid_argument("detect_stance: off_threshold must not exceed on_threshold");
  std::vector<StanceWindow> raw;
  const std::size_t n = t.size();
  auto val = [&](std::size_t i) { return std::isnan(f[i]) ? -INFINITY : f[i]; };
  auto cross = [&](std::size_t i, std::size_t j, double thr) {  // between samples i and j
    if (!o.interpolate) return t[j];
    double a = val(i), b = val(j);
    if (!std::isfinite(a) || !std::isfinite(b) || a == b) return t[j];
    double w = (thr - a) / (b - a);
    return t[i] + w * (t[j] - t[i]);
  };
  bool on = false;
  StanceWindow cur;
  for (std::size_t i = 0; i < n; ++i) {
    if (!on && val(i) >= o.on_threshold) {
      on = true;
      cur = StanceWindow{};
      cur.first = i;
      if (i == 0) {
        cur.start = t[0];
        cur.starts_in_contact = true;
      } else {
        cur.start = cross(i - 1, i, o.on_threshold);
      }
    } else if (on && val(i) < o.off_threshold) {
      on = false;
      cur.last = i - 1;
      cur.end = cross(i - 1, i, o.off_threshold);
      raw.push_back(cur);
    }
  }
  if (on && n > 0) {
    cur.last = n - 1;
    cur.end = t[n - 1];
    cur.ends_in_contact = true;
    raw.push_back(cur);
  }
  // merge windows separated by short dips, then drop short ones
  std::vector<StanceWindow> merged;
  for (const auto& w : raw) {
    if (!merged.empty() && w.start - merged.back().end < o.min_gap) {
      merged.back().end = w.end;
      merged.back().last = w.last;
      merged.back().ends_in_contact = w.ends_in_contact;
    } else {
      merged.push_back(w);
    }
  }
  std::vector<StanceWindow> out;
  for (const auto& w : merged)
    if (w.duration() >= o.min_duration || (!w.complete() && w.duration() > 0)) out.push_back(w);
  return out;
}

std::vector<double> heel_strikes(const std::vector<StanceWindow>& w) {
  std::vector<double> r;
  for (const auto& s : w)
    if (!s.starts_in_contact) r.push_back(s.start);
  return r;
}
std::vector<double> toe_offs(const std::vector<StanceWindow>& w) {
  std::vector<double> r;
  for (const auto& s : w)
    if (!s.ends_in_contact) r.push_back(s.end);
  return r;
}

}  // namespace gaitid::io
