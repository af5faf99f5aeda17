#pragma once
/// \file smoothing.hpp
/// Low-pass smoothing and differentiation of measured series with core's smoothing spline
/// (Reinsch), tuned to behave like the zero-lag dual-pass Butterworth filter that gait labs use.
#include <vector>

namespace gaitid::lab {

/// Smoothing-spline weight lambda (for core::make_smoothing_spline) with the frequency response of a
/// dual-pass (zero-lag) 2nd-order Butterworth low-pass of cutoff `cutoff_hz` on samples `dt_s` apart.
/// For uniform samples the spline's gain is 1 / (1 + lambda dt w^4) and the dual-pass Butterworth's
/// is 1 / (1 + (w / w_p)^4) with w_p = 2 pi cutoff / 0.802 (Winter's correction, so that the gain
/// at the cutoff is 1/sqrt(2)); equal gains give lambda = (sqrt(2) - 1) / (dt (2 pi cutoff)^4).
/// \param[in] dt_s sample interval (s), > 0
/// \param[in] cutoff_hz cutoff (Hz), > 0
double smoothing_lambda(double dt_s, double cutoff_hz);

/// A smoothed series with its first and second time derivatives, on the input's time base.
struct SmoothedSeries {
  std::vector<double> x, xd, xdd;
  std::size_t valid = 0;  ///< finite input samples the spline was fitted to
};

/// Fits a smoothing spline to the finite samples of `values` (NaN = missing) and evaluates it, with
/// its derivatives, at every time. Interior gaps are bridged by the spline; samples before the first
/// or after the last finite sample are NaN (no extrapolation). `cutoff_hz` <= 0: an interpolating
/// cubic spline. Fewer than 4 finite samples: all NaN. Throws std::invalid_argument for unequal
/// lengths or a non-increasing time.
SmoothedSeries smooth_series(const std::vector<double>& time, const std::vector<double>& values, double cutoff_hz);

}  // namespace gaitid::lab
