#include "gaitid/io/events.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gaitid::io {

namespace {
/// Merge windows separated by a dip shorter than min_gap, then drop complete windows shorter than
/// min_duration (a window cut by the record's start or end is kept).
std::vector<StanceWindow> merge_and_drop(const std::vector<StanceWindow>& raw, double min_gap, double min_duration) {
  std::vector<StanceWindow> merged;
  for (const auto& w : raw) {
    if (!merged.empty() && w.start - merged.back().end < min_gap) {
      merged.back().end = w.end;
      merged.back().last = w.last;
      merged.back().ends_in_contact = w.ends_in_contact;
    } else {
      merged.push_back(w);
    }
  }
  std::vector<StanceWindow> out;
  for (const auto& w : merged)
    if (w.duration() >= min_duration || (!w.complete() && w.duration() > 0)) out.push_back(w);
  return out;
}
}  // namespace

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
  std::vector<StanceWindow> out = merge_and_drop(raw, o.min_gap, o.min_duration);
  return out;
}

namespace {

/// Horizontal velocity relative to the floor (central differences, one-sided at the ends).
std::vector<double> relative_speed(const std::vector<double>& t, const std::vector<double>& x, double belt) {
  const std::size_t n = t.size();
  std::vector<double> v(n, NAN);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
    v[i] = (x[b] - x[a]) / (t[b] - t[a]) - belt;  // NaN propagates
  }
  return v;
}

double lowest(const std::vector<double>& y) {
  double m = INFINITY;
  for (double v : y)
    if (std::isfinite(v)) m = std::min(m, v);
  return m;
}

/// Time at which y crosses thr between samples i and j (linear); t[j] when it does not.
double crossing(const std::vector<double>& t, const std::vector<double>& y, std::size_t i, std::size_t j, double thr) {
  const double a = y[i], b = y[j];
  if (!std::isfinite(a) || !std::isfinite(b) || a == b) return t[j];
  const double w = (thr - a) / (b - a);
  if (!(w >= 0.0 && w <= 1.0)) return t[j];
  return t[i] + w * (t[j] - t[i]);
}

}  // namespace

std::vector<StanceWindow> detect_stance_markers(const std::vector<double>& t, const std::vector<double>& hx,
                                                const std::vector<double>& hy, const std::vector<double>& tx,
                                                const std::vector<double>& ty, const MarkerStanceOptions& opt,
                                                double* belt_used) {
  MarkerStanceOptions o = opt;
  const std::size_t n = t.size();
  for (const auto* v : {&hx, &hy, &tx, &ty})
    if (v->size() != n)
      throw std::invalid_argument("detect_stance_markers: a marker series has " + std::to_string(v->size()) +
                                  " samples, time has " + std::to_string(n));
  if (n < 3) throw std::invalid_argument("detect_stance_markers: expected at least 3 samples, found " + std::to_string(n));
  for (std::size_t i = 1; i < n; ++i)
    if (!(t[i] > t[i - 1]))
      throw std::invalid_argument("detect_stance_markers: time must increase (t[" + std::to_string(i) + "] = " +
                                  std::to_string(t[i]) + " after " + std::to_string(t[i - 1]) + ")");
  if (!(o.heel_height > 0) || !(o.toe_height > 0) || !(o.speed_tolerance > 0))
    throw std::invalid_argument("detect_stance_markers: heel_height, toe_height and speed_tolerance must be > 0");
  const double heel_thr = lowest(hy) + o.heel_height, toe_thr = lowest(ty) + o.toe_height;
  if (!std::isfinite(heel_thr) || !std::isfinite(toe_thr)) return {};
  if (std::isnan(o.belt_speed)) {
    const auto v = relative_speed(t, hx, 0.0);
    std::vector<double> low;
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(hy[i]) && hy[i] <= heel_thr && std::isfinite(v[i])) low.push_back(v[i]);
    if (low.empty()) throw std::invalid_argument("detect_stance_markers: no low heel sample to estimate the belt speed from");
    std::nth_element(low.begin(), low.begin() + static_cast<long>(low.size() / 2), low.end());
    o.belt_speed = low[low.size() / 2];
  }
  const bool estimate = std::isnan(opt.belt_speed);
  for (int pass = 0;; ++pass) {
  const auto hv = relative_speed(t, hx, o.belt_speed), tv = relative_speed(t, tx, o.belt_speed);
  auto down = [&](const std::vector<double>& y, const std::vector<double>& v, double thr, std::size_t i) {
    return std::isfinite(y[i]) && y[i] <= thr && std::isfinite(v[i]) && std::abs(v[i]) < o.speed_tolerance;
  };
  std::vector<StanceWindow> raw;
  for (std::size_t i = 0; i < n;) {
    auto any = [&](std::size_t k) { return down(hy, hv, heel_thr, k) || down(ty, tv, toe_thr, k); };
    if (!any(i)) { ++i; continue; }
    StanceWindow w;
    w.first = i;
    std::size_t j = i;
    while (j + 1 < n && any(j + 1)) ++j;
    w.last = j;
    // A marker comes down when the later of its two conditions is met and lifts off with the
    // earlier: interpolate both crossings.
    auto speed_of = [&](const std::vector<double>& v) {
      std::vector<double> a(n);
      for (std::size_t k = 0; k < n; ++k) a[k] = std::abs(v[k]);
      return a;
    };
    if (i == 0) {
      w.start = t[0];
      w.starts_in_contact = true;
    } else {  // heel strike (or, for a forefoot landing, the toe's)
      const bool heel = down(hy, hv, heel_thr, i);
      const auto& y = heel ? hy : ty;
      const auto sp = speed_of(heel ? hv : tv);
      w.start = std::max(crossing(t, y, i - 1, i, heel ? heel_thr : toe_thr), crossing(t, sp, i - 1, i, o.speed_tolerance));
      if (y[i - 1] <= (heel ? heel_thr : toe_thr) && sp[i - 1] < o.speed_tolerance) w.start = t[i];  // NaN neighbour
      w.start = std::clamp(w.start, t[i - 1], t[i]);
    }
    if (j + 1 == n) {
      w.end = t[n - 1];
      w.ends_in_contact = true;
    } else {  // toe off (or the heel's lift when the toe never came down)
      const bool toe = down(ty, tv, toe_thr, j);
      const auto& y = toe ? ty : hy;
      const auto sp = speed_of(toe ? tv : hv);
      const double ty_c = y[j + 1] > (toe ? toe_thr : heel_thr) ? crossing(t, y, j, j + 1, toe ? toe_thr : heel_thr) : t[j + 1];
      const double sp_c = sp[j + 1] >= o.speed_tolerance ? crossing(t, sp, j, j + 1, o.speed_tolerance) : t[j + 1];
      w.end = std::clamp(std::min(ty_c, sp_c), t[j], t[j + 1]);
    }
    raw.push_back(w);
    i = j + 1;
  }
  std::vector<StanceWindow> out = merge_and_drop(raw, o.min_gap, o.min_duration);
  // An estimated belt speed is refined once: the median heel velocity over the middle half of the
  // windows found (the flat foot), which excludes the landing and the heel rise.
  if (estimate && pass == 0) {
    const auto v = relative_speed(t, hx, 0.0);
    std::vector<double> mid;
    for (const auto& w : out)
      for (std::size_t i = 0; i < n; ++i)
        if (t[i] >= w.start + 0.25 * w.duration() && t[i] <= w.end - 0.25 * w.duration() && std::isfinite(v[i])) mid.push_back(v[i]);
    if (!mid.empty()) {
      std::nth_element(mid.begin(), mid.begin() + static_cast<long>(mid.size() / 2), mid.end());
      o.belt_speed = mid[mid.size() / 2];
      continue;
    }
  }
  if (belt_used) *belt_used = o.belt_speed;
  return out;
  }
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
