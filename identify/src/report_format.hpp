#pragma once
/// \file report_format.hpp
/// How the report writes a number (internal): 4 decimals, or 4 significant digits for very large or
/// small magnitudes; inf / -inf / nan.
#include <cmath>
#include <cstdio>
#include <string>

namespace gaitid::identify::detail {

inline std::string fmt(double v) {
  char b[64];
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3)) std::snprintf(b, sizeof b, "%.4g", v);
  else std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

}  // namespace gaitid::identify::detail
