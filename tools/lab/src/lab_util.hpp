#pragma once
// Internal helpers of the lab-trial library (not installed): number formatting for summaries and
// messages, the median of the finite samples, window lists as text.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "gaitid/lab/trial_spec.hpp"

namespace gaitid::lab::detail {

constexpr double kDeg = M_PI / 180.0;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

inline std::string fmt(double v, int prec = 4) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}
inline std::string fixed3(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

inline double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

inline std::string windows_text(const Windows& w) {
  if (w.empty()) return "none";
  std::string s;
  for (const auto& x : w) s += (s.empty() ? "" : ", ") + ("[" + fixed3(x[0]) + ", " + fixed3(x[1]) + "]");
  return s;
}

inline std::string side_name(const std::string& s) { return s == "r" ? "right" : "left"; }

}  // namespace gaitid::lab::detail
