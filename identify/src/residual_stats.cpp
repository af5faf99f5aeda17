// Randomness and size of a residual against the noise level (diagnose.hpp: residual_stats).
#include <cmath>
#include <limits>

#include "diagnose_detail.hpp"

namespace gaitid::identify {

using detail::rms;
using detail::sumsq;

ResidualStats residual_stats(const std::vector<double>& r, double noise_deg) {
  ResidualStats s;
  s.n = static_cast<int>(r.size());
  if (r.empty()) return s;
  double sum = 0;
  for (double x : r) sum += x;
  s.bias_deg = sum / s.n;
  s.rmse_deg = rms(r);
  double c0 = 0, c1 = 0, dw = 0;
  for (int i = 0; i < s.n; ++i) {
    const double a = r[static_cast<std::size_t>(i)] - s.bias_deg;
    c0 += a * a;
    if (i > 0) {
      const double b = r[static_cast<std::size_t>(i - 1)] - s.bias_deg;
      c1 += a * b;
      const double d = r[static_cast<std::size_t>(i)] - r[static_cast<std::size_t>(i - 1)];
      dw += d * d;
    }
  }
  s.lag1_autocorrelation = c0 > 0 ? c1 / c0 : 0.0;
  const double ss = sumsq(r);
  s.durbin_watson = ss > 0 ? dw / ss : 0.0;
  // Wald-Wolfowitz runs of the sign about zero (the model should leave no bias either).
  int n1 = 0, n2 = 0, prev = 0;
  for (double x : r) {
    const int sg = x > 0 ? 1 : (x < 0 ? -1 : 0);
    if (!sg) continue;
    (sg > 0 ? n1 : n2)++;
    if (sg != prev) ++s.runs;
    prev = sg;
  }
  const double N = n1 + n2;
  if (n1 > 0 && n2 > 0 && N > 2) {
    s.runs_expected = 2.0 * n1 * n2 / N + 1.0;
    const double var = 2.0 * n1 * n2 * (2.0 * n1 * n2 - N) / (N * N * (N - 1.0));
    s.runs_z = var > 0 ? (s.runs - s.runs_expected) / std::sqrt(var) : 0.0;
    s.runs_p = 0.5 * std::erfc(-s.runs_z / std::sqrt(2.0));  // P(Z <= z): too few runs
  } else {
    s.runs_expected = 1.0;
    s.runs_z = -std::numeric_limits<double>::infinity();
    s.runs_p = 0.0;  // one sign throughout: a pure bias
  }
  if (noise_deg > 0) {
    s.noise_deg = noise_deg;
  } else {
    // White noise of variance s^2 gives second differences of variance 6 s^2; a smooth residual adds little.
    double d2 = 0;
    int m = 0;
    for (int i = 1; i + 1 < s.n; ++i) {
      const double d = r[static_cast<std::size_t>(i + 1)] - 2.0 * r[static_cast<std::size_t>(i)] + r[static_cast<std::size_t>(i - 1)];
      d2 += d * d;
      ++m;
    }
    s.noise_deg = m > 0 ? std::sqrt(d2 / (6.0 * m)) : 0.0;
    s.noise_estimated = true;
  }
  s.systematic = s.runs_p < 1e-3 && s.rmse_deg > 1.5 * s.noise_deg;
  return s;
}

}  // namespace gaitid::identify
