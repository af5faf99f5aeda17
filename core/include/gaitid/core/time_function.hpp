#pragma once
/// \file time_function.hpp
/// Scalar functions of time with first and second derivatives: what drives a coordinate,
/// scales a measured moment or moves the treadmill belt. Evaluation never allocates.
#include <memory>
#include <vector>

namespace gaitid::core {

/// Value, first and second time derivative of a scalar function at one instant.
struct TimeSample {
  double x = 0.0;    ///< value
  double xd = 0.0;   ///< first derivative (unit/s)
  double xdd = 0.0;  ///< second derivative (unit/s^2)
};

/// A scalar function of time. Implementations are immutable after construction, so one
/// instance may be shared by many threads.
class TimeFunction {
 public:
  virtual ~TimeFunction() = default;
  virtual TimeSample eval(double t) const = 0;
  double value(double t) const { return eval(t).x; }
};

/// A constant.
class ConstantFunction final : public TimeFunction {
 public:
  explicit ConstantFunction(double c) : c_(c) {}
  TimeSample eval(double) const override { return {c_, 0.0, 0.0}; }
 private:
  double c_;
};

/// Fourier series x(t) = a0 + sum_k a_k cos(k w t) + b_k sin(k w t), w = 2 pi / period.
class FourierFunction final : public TimeFunction {
 public:
  FourierFunction(double period, double a0, std::vector<double> a, std::vector<double> b);
  TimeSample eval(double t) const override;
  double period() const { return period_; }
 private:
  double period_, a0_;
  std::vector<double> a_, b_;
};

/// Cubic spline through samples (t_i, x_i), t strictly increasing, at least 2 samples.
/// Not-a-knot end conditions for 4+ samples (natural for fewer). Outside [t_0, t_n] it
/// extrapolates linearly with the end slope (zero second derivative), so a driven coordinate
/// never explodes when an integrator peeks past the window.
class CubicSpline final : public TimeFunction {
 public:
  CubicSpline(std::vector<double> t, std::vector<double> x);
  TimeSample eval(double t) const override;
  double t_begin() const { return t_.front(); }
  double t_end() const { return t_.back(); }
 private:
  std::size_t interval(double t) const;
  std::vector<double> t_, x_, m_;  // m_: second derivatives at the knots
  double inv_step_ = 0.0;  ///< 1 / knot spacing where the knots are evenly spaced (a lab's sampling); 0: not
};

/// Smoothing spline (Reinsch): minimises sum w_i (x_i - s(t_i))^2 + lambda * int s''^2.
/// `lambda` is chosen so that the RMS residual equals `rms_target` (the noise level) when
/// rms_target > 0; otherwise lambda is used as given. Result is a cubic spline on the knots t_i.
std::unique_ptr<CubicSpline> make_smoothing_spline(const std::vector<double>& t,
                                                   const std::vector<double>& x,
                                                   double rms_target, double lambda = 0.0);

/// Piecewise quintic Hermite interpolant of samples with value, first and second derivative:
/// reproduces a trajectory whose q, qd, qdd are all known (e.g. a simulation's output).
class QuinticHermite final : public TimeFunction {
 public:
  QuinticHermite(std::vector<double> t, std::vector<double> x, std::vector<double> xd,
                 std::vector<double> xdd);
  TimeSample eval(double t) const override;
 private:
  std::vector<double> t_, x_, xd_, xdd_;
};

/// A function shifted in time and scaled: s * f(t - shift) + offset.
class ShiftedFunction final : public TimeFunction {
 public:
  ShiftedFunction(std::shared_ptr<const TimeFunction> f, double shift, double scale = 1.0,
                  double offset = 0.0)
      : f_(std::move(f)), shift_(shift), scale_(scale), offset_(offset) {}
  TimeSample eval(double t) const override {
    TimeSample s = f_->eval(t - shift_);
    return {scale_ * s.x + offset_, scale_ * s.xd, scale_ * s.xdd};
  }
 private:
  std::shared_ptr<const TimeFunction> f_;
  double shift_, scale_, offset_;
};

/// The response y of a first-order lag, tau y' = u - y with y(t0) = u(t0), to an input u that is a cubic
/// polynomial between breakpoints (a CubicSpline's knots, shifted with it): exact on each piece,
/// y = y_p + (y(a) - y_p(a)) exp(-(t - a) / tau), with the particular solution
/// y_p = u - tau du/dt + tau^2 d2u/dt2 - tau^3 d3u/dt3. The pieces are found once at construction (two
/// evaluations of u each), so an evaluation costs a binary search and one exp. Before t0 it is the
/// input; past the last breakpoint the last piece's cubic continues.
class FirstOrderLag final : public TimeFunction {
 public:
  /// \param[in] u      the input, a cubic on each [breaks[i], breaks[i+1]] and on [breaks.back(), inf)
  /// \param[in] tau    time constant (s), > 0
  /// \param[in] breaks t0 = breaks.front(), then the input's breakpoints after it, strictly increasing
  FirstOrderLag(std::shared_ptr<const TimeFunction> u, double tau, std::vector<double> breaks);
  TimeSample eval(double t) const override;

 private:
  struct Piece {
    double a;               ///< start (s)
    double u0, u1, u2, u3;  ///< the input's value and first three derivatives at a
    double c;               ///< y(a) - y_p(a): the amplitude of the decaying part
  };
  std::shared_ptr<const TimeFunction> u_;
  double tau_;
  std::vector<Piece> pieces_;
};

}  // namespace gaitid::core
