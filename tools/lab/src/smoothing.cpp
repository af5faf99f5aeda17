#include "gaitid/lab/smoothing.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "gaitid/core/time_function.hpp"

namespace gaitid::lab {

double smoothing_lambda(double dt_s, double cutoff_hz) {
  if (!(dt_s > 0.0) || !(cutoff_hz > 0.0))
    throw std::invalid_argument("smoothing_lambda: expected dt > 0 and cutoff > 0, found dt = " + std::to_string(dt_s) +
                                " s, cutoff = " + std::to_string(cutoff_hz) + " Hz");
  const double w = 2.0 * M_PI * cutoff_hz;
  return (std::sqrt(2.0) - 1.0) / (dt_s * w * w * w * w);
}

SmoothedSeries smooth_series(const std::vector<double>& time, const std::vector<double>& values, double cutoff_hz) {
  if (time.size() != values.size())
    throw std::invalid_argument("smooth_series: " + std::to_string(values.size()) + " values for " +
                                std::to_string(time.size()) + " times");
  for (std::size_t i = 1; i < time.size(); ++i)
    if (!(time[i] > time[i - 1]))
      throw std::invalid_argument("smooth_series: time must increase strictly, t[" + std::to_string(i) +
                                  "] = " + std::to_string(time[i]) + " after " + std::to_string(time[i - 1]));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SmoothedSeries s;
  s.x.assign(time.size(), nan);
  s.xd.assign(time.size(), nan);
  s.xdd.assign(time.size(), nan);
  std::vector<double> t, x;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (std::isfinite(values[i])) t.push_back(time[i]), x.push_back(values[i]);
  s.valid = t.size();
  if (t.size() < 4) return s;
  std::unique_ptr<core::CubicSpline> sp;
  if (cutoff_hz > 0.0) {
    const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    sp = core::make_smoothing_spline(t, x, 0.0, smoothing_lambda(dt, cutoff_hz));
  } else {
    sp = std::make_unique<core::CubicSpline>(t, x);
  }
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] < t.front() || time[i] > t.back()) continue;
    const core::TimeSample v = sp->eval(time[i]);
    s.x[i] = v.x, s.xd[i] = v.xd, s.xdd[i] = v.xdd;
  }
  return s;
}

}  // namespace gaitid::lab
