#include "gaitid/core/time_function.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gaitid::core {

FourierFunction::FourierFunction(double period, double a0, std::vector<double> a,
                                 std::vector<double> b)
    : period_(period), a0_(a0), a_(std::move(a)), b_(std::move(b)) {
  if (!(period > 0.0)) throw std::invalid_argument("FourierFunction: period must be > 0");
  if (a_.size() != b_.size())
    throw std::invalid_argument("FourierFunction: cosine and sine coefficient counts differ (" +
                                std::to_string(a_.size()) + " vs " + std::to_string(b_.size()) + ")");
}

TimeSample FourierFunction::eval(double t) const {
  const double w = 2.0 * M_PI / period_;
  TimeSample s{a0_, 0.0, 0.0};
  if (a_.empty()) return s;
  // One sine and cosine; the higher harmonics by the angle-addition recurrence.
  const double c1 = std::cos(w * t), s1 = std::sin(w * t);
  double c = c1, sn = s1;
  for (std::size_t k = 0; k < a_.size(); ++k) {
    const double kw = static_cast<double>(k + 1) * w;
    s.x += a_[k] * c + b_[k] * sn;
    s.xd += kw * (-a_[k] * sn + b_[k] * c);
    s.xdd += -kw * kw * (a_[k] * c + b_[k] * sn);
    const double cn = c * c1 - sn * s1;
    sn = sn * c1 + c * s1;
    c = cn;
  }
  return s;
}

namespace {
void check_knots(const std::vector<double>& t, std::size_t n_values, const char* who) {
  if (t.size() < 2) throw std::invalid_argument(std::string(who) + ": need at least 2 samples");
  if (n_values != t.size())
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(t.size()) +
                                " times but " + std::to_string(n_values) + " values");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw std::invalid_argument(std::string(who) + ": time not strictly increasing at sample " +
                                  std::to_string(i) + " (t=" + std::to_string(t[i]) + ")");
}

// Solve a tridiagonal system in place (Thomas algorithm). a: sub, b: diag, c: super, d: rhs.
void thomas(std::vector<double>& a, std::vector<double>& b, std::vector<double>& c,
            std::vector<double>& d) {
  const std::size_t n = b.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    d[i] -= w * d[i - 1];
  }
  d[n - 1] /= b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) d[i] = (d[i] - c[i] * d[i + 1]) / b[i];
}
}  // namespace

CubicSpline::CubicSpline(std::vector<double> t, std::vector<double> x)
    : t_(std::move(t)), x_(std::move(x)) {
  check_knots(t_, x_.size(), "CubicSpline");
  const std::size_t n = t_.size();
  // Evenly spaced knots (to 1e-6 of a step): interval() starts from the index the step gives and
  // corrects it against the knots, so it returns what the binary search returns.
  if (n >= 2) {
    const double step = (t_.back() - t_.front()) / static_cast<double>(n - 1);
    bool even = step > 0.0;
    for (std::size_t i = 0; even && i < n; ++i) even = std::abs(t_[i] - (t_.front() + static_cast<double>(i) * step)) <= 1e-6 * step;
    if (even) inv_step_ = 1.0 / step;
  }
  m_.assign(n, 0.0);
  if (n < 4) {
    if (n == 3) {  // natural spline with one interior knot
      const double h0 = t_[1] - t_[0], h1 = t_[2] - t_[1];
      m_[1] = 6.0 * ((x_[2] - x_[1]) / h1 - (x_[1] - x_[0]) / h0) / (2.0 * (h0 + h1));
    }
    return;
  }
  // Not-a-knot: third derivative continuous at t_1 and t_{n-2}. Unknowns m_0..m_{n-1}.
  // Eliminate m_0 and m_{n-1} to get a tridiagonal system for m_1..m_{n-2}.
  const std::size_t k = n - 2;
  std::vector<double> a(k, 0.0), b(k, 0.0), c(k, 0.0), d(k, 0.0);
  std::vector<double> h(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = t_[i + 1] - t_[i];
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t i = j + 1;
    a[j] = h[i - 1];
    b[j] = 2.0 * (h[i - 1] + h[i]);
    c[j] = h[i];
    d[j] = 6.0 * ((x_[i + 1] - x_[i]) / h[i] - (x_[i] - x_[i - 1]) / h[i - 1]);
  }
  // m_0 = ((h0+h1) m_1 - h0 m_2)/h1
  {
    const double h0 = h[0], h1 = h[1];
    b[0] += h0 * (h0 + h1) / h1;
    if (k > 1) c[0] -= h0 * h0 / h1;
  }
  {
    const double hn1 = h[n - 2], hn2 = h[n - 3];
    // m_{n-1} = ((hn2+hn1) m_{n-2} - hn1 m_{n-3}) / hn2
    b[k - 1] += hn1 * (hn2 + hn1) / hn2;
    if (k > 1) a[k - 1] -= hn1 * hn1 / hn2;
  }
  if (k == 1) {
    m_[1] = d[0] / b[0];
  } else {
    thomas(a, b, c, d);
    for (std::size_t j = 0; j < k; ++j) m_[j + 1] = d[j];
  }
  m_[0] = ((h[0] + h[1]) * m_[1] - h[0] * m_[2]) / h[1];
  m_[n - 1] = ((h[n - 3] + h[n - 2]) * m_[n - 2] - h[n - 2] * m_[n - 3]) / h[n - 3];
}

std::size_t CubicSpline::interval(double t) const {
  // The largest i <= n - 2 with t_[i] <= t (0 before the first knot).
  const std::size_t last = t_.size() - 2;
  if (inv_step_ > 0.0 && !std::isnan(t)) {
    const double g = (t - t_.front()) * inv_step_;
    if (!(g > 0.0)) return 0;  // at or before the first knot
    std::size_t i = g >= static_cast<double>(last) ? last : static_cast<std::size_t>(g);
    while (i > 0 && t_[i] > t) --i;
    while (i < last && t_[i + 1] <= t) ++i;
    return i;
  }
  auto it = std::upper_bound(t_.begin(), t_.end(), t);
  std::size_t i = static_cast<std::size_t>(it - t_.begin());
  if (i == 0) return 0;
  return std::min(i - 1, t_.size() - 2);
}

TimeSample CubicSpline::eval(double t) const {
  const std::size_t i = interval(t);
  const double h = t_[i + 1] - t_[i];
  auto inner = [&](double tt) {
    const double A = (t_[i + 1] - tt) / h, B = (tt - t_[i]) / h;
    TimeSample s;
    s.x = A * x_[i] + B * x_[i + 1] + ((A * A * A - A) * m_[i] + (B * B * B - B) * m_[i + 1]) * h * h / 6.0;
    s.xd = (x_[i + 1] - x_[i]) / h - (3.0 * A * A - 1.0) / 6.0 * h * m_[i] + (3.0 * B * B - 1.0) / 6.0 * h * m_[i + 1];
    s.xdd = A * m_[i] + B * m_[i + 1];
    return s;
  };
  if (t < t_.front()) {
    TimeSample e = inner(t_.front());
    return {e.x + e.xd * (t - t_.front()), e.xd, 0.0};
  }
  if (t > t_.back()) {
    TimeSample e = inner(t_.back());
    return {e.x + e.xd * (t - t_.back()), e.xd, 0.0};
  }
  return inner(t);
}

std::unique_ptr<CubicSpline> make_smoothing_spline(const std::vector<double>& t,
                                                   const std::vector<double>& x,
                                                   double rms_target, double lambda) {
  check_knots(t, x.size(), "make_smoothing_spline");
  const std::size_t n = t.size();
  if (n < 4) return std::make_unique<CubicSpline>(t, x);
  // Reinsch algorithm: (R + lambda Q^T Q) gamma = Q^T x, s = x - lambda Q gamma, with banded
  // matrices solved densely by a pentadiagonal LDL^T (n is at most a few thousand).
  std::vector<double> h(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = t[i + 1] - t[i];
  const std::size_t m = n - 2;
  auto solve = [&](double lam, std::vector<double>& s) {
    // Build the pentadiagonal symmetric matrix A = R + lam Q^T Q (m x m), bands d0,d1,d2.
    std::vector<double> d0(m, 0.0), d1(m, 0.0), d2(m, 0.0), rhs(m, 0.0);
    // Q is n x m with Q(i-1,j)=1/h_{j}, Q(i,j) = -1/h_j - 1/h_{j+1}, Q(i+1,j) = 1/h_{j+1} (i=j+1)
    auto q = [&](std::size_t row, std::size_t j) -> double {
      const std::size_t i = j + 1;
      if (row == i - 1) return 1.0 / h[i - 1];
      if (row == i) return -1.0 / h[i - 1] - 1.0 / h[i];
      if (row == i + 1) return 1.0 / h[i];
      return 0.0;
    };
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = j + 1;
      d0[j] = (h[i - 1] + h[i]) / 3.0;
      if (j + 1 < m) d1[j] = h[i] / 6.0;
      for (std::size_t r = i - 1; r <= i + 1; ++r) {
        d0[j] += lam * q(r, j) * q(r, j);
        if (j + 1 < m) d1[j] += lam * q(r, j) * q(r, j + 1);
        if (j + 2 < m) d2[j] += lam * q(r, j) * q(r, j + 2);
      }
      rhs[j] = (x[i + 1] - x[i]) / h[i] - (x[i] - x[i - 1]) / h[i - 1];
    }
    // LDL^T of a pentadiagonal matrix.
    std::vector<double> D(m), L1(m, 0.0), L2(m, 0.0);
    for (std::size_t j = 0; j < m; ++j) {
      double dj = d0[j];
      if (j >= 1) dj -= L1[j - 1] * L1[j - 1] * D[j - 1];
      if (j >= 2) dj -= L2[j - 2] * L2[j - 2] * D[j - 2];
      D[j] = dj;
      if (j + 1 < m) {
        double v = d1[j];
        if (j >= 1) v -= L1[j - 1] * L2[j - 1] * D[j - 1];
        L1[j] = v / dj;
      }
      if (j + 2 < m) L2[j] = d2[j] / dj;
    }
    std::vector<double> g = rhs;
    for (std::size_t j = 0; j < m; ++j) {
      if (j >= 1) g[j] -= L1[j - 1] * g[j - 1];
      if (j >= 2) g[j] -= L2[j - 2] * g[j - 2];
    }
    for (std::size_t j = 0; j < m; ++j) g[j] /= D[j];
    for (std::size_t j = m; j-- > 0;) {
      if (j + 1 < m) g[j] -= L1[j] * g[j + 1];
      if (j + 2 < m) g[j] -= L2[j] * g[j + 2];
    }
    s = x;
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = j + 1;
      s[i - 1] -= lam * q(i - 1, j) * g[j];
      s[i] -= lam * q(i, j) * g[j];
      s[i + 1] -= lam * q(i + 1, j) * g[j];
    }
  };
  std::vector<double> s;
  if (rms_target > 0.0) {
    auto rms = [&](double lam) {
      solve(lam, s);
      double acc = 0.0;
      for (std::size_t i = 0; i < n; ++i) acc += (s[i] - x[i]) * (s[i] - x[i]);
      return std::sqrt(acc / static_cast<double>(n));
    };
    // Bisection on log(lambda): the residual grows monotonically with lambda.
    double lo = -30.0, hi = 30.0;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (rms(std::exp(mid)) > rms_target) hi = mid; else lo = mid;
    }
    solve(std::exp(lo), s);
  } else {
    solve(lambda, s);
  }
  return std::make_unique<CubicSpline>(t, s);
}

QuinticHermite::QuinticHermite(std::vector<double> t, std::vector<double> x, std::vector<double> xd,
                               std::vector<double> xdd)
    : t_(std::move(t)), x_(std::move(x)), xd_(std::move(xd)), xdd_(std::move(xdd)) {
  check_knots(t_, x_.size(), "QuinticHermite");
  if (xd_.size() != t_.size() || xdd_.size() != t_.size())
    throw std::invalid_argument("QuinticHermite: derivative sample counts differ from time count");
}

TimeSample QuinticHermite::eval(double t) const {
  if (t <= t_.front()) {
    const double d = t - t_.front();
    return {x_.front() + xd_.front() * d + 0.5 * xdd_.front() * d * d, xd_.front() + xdd_.front() * d, xdd_.front()};
  }
  if (t >= t_.back()) {
    const double d = t - t_.back();
    return {x_.back() + xd_.back() * d + 0.5 * xdd_.back() * d * d, xd_.back() + xdd_.back() * d, xdd_.back()};
  }
  auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - t_.begin()) - 1;
  const double h = t_[i + 1] - t_[i];
  const double s = (t - t_[i]) / h;
  // Polynomial p(s) = c0 + c1 s + ... + c5 s^5 in the scaled variable s in [0,1].
  const double p0 = x_[i], v0 = xd_[i] * h, a0 = xdd_[i] * h * h;
  const double p1 = x_[i + 1], v1 = xd_[i + 1] * h, a1 = xdd_[i + 1] * h * h;
  const double c0 = p0, c1 = v0, c2 = 0.5 * a0;
  const double c3 = 10.0 * (p1 - p0) - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
  const double c4 = -15.0 * (p1 - p0) + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
  const double c5 = 6.0 * (p1 - p0) - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1;
  TimeSample r;
  r.x = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
  r.xd = (c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))) / h;
  r.xdd = (2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))) / (h * h);
  return r;
}

FirstOrderLag::FirstOrderLag(std::shared_ptr<const TimeFunction> u, double tau, std::vector<double> breaks)
    : u_(std::move(u)), tau_(tau) {
  if (!u_) throw std::invalid_argument("FirstOrderLag: no input function");
  if (!(tau > 0.0) || !std::isfinite(tau)) throw std::invalid_argument("FirstOrderLag: tau must be > 0, found " + std::to_string(tau));
  if (breaks.empty()) throw std::invalid_argument("FirstOrderLag: need at least the start time");
  for (std::size_t i = 1; i < breaks.size(); ++i)
    if (!(breaks[i] > breaks[i - 1]))
      throw std::invalid_argument("FirstOrderLag: breakpoints not strictly increasing at " + std::to_string(i));
  pieces_.reserve(breaks.size());
  const double tau2 = tau * tau, tau3 = tau2 * tau;
  double y_a = u_->value(breaks.front());  // y(t0) = u(t0)
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    const double a = breaks[i];
    // The piece's cubic from two interior points (a knot itself may belong to either neighbour).
    const double h = i + 1 < breaks.size() ? breaks[i + 1] - a : (i > 0 ? a - breaks[i - 1] : 0.01);
    const double q = 0.25 * h;
    const TimeSample s1 = u_->eval(a + q), s3 = u_->eval(a + 3.0 * q);
    Piece p;
    p.a = a;
    p.u3 = (s3.xdd - s1.xdd) / (2.0 * q);
    p.u2 = s1.xdd - p.u3 * q;
    p.u1 = s1.xd - p.u2 * q - 0.5 * p.u3 * q * q;
    p.u0 = s1.x - p.u1 * q - 0.5 * p.u2 * q * q - p.u3 * q * q * q / 6.0;
    p.c = y_a - (p.u0 - tau * p.u1 + tau2 * p.u2 - tau3 * p.u3);
    pieces_.push_back(p);
    if (i + 1 < breaks.size()) {  // y at the next breakpoint, the next piece's start
      const double u_b = p.u0 + h * (p.u1 + h * (0.5 * p.u2 + h * p.u3 / 6.0));
      const double u1_b = p.u1 + h * (p.u2 + 0.5 * h * p.u3), u2_b = p.u2 + h * p.u3;
      y_a = u_b - tau * u1_b + tau2 * u2_b - tau3 * p.u3 + p.c * std::exp(-h / tau);
    }
  }
}

TimeSample FirstOrderLag::eval(double t) const {
  if (t < pieces_.front().a) return u_->eval(t);
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t, [](double x, const Piece& p) { return x < p.a; });
  const Piece& p = *(it - 1);
  const double s = t - p.a, tau = tau_;
  const double u = p.u0 + s * (p.u1 + s * (0.5 * p.u2 + s * p.u3 / 6.0));
  const double u1 = p.u1 + s * (p.u2 + 0.5 * s * p.u3), u2 = p.u2 + s * p.u3;
  const double e = p.c * std::exp(-s / tau);
  TimeSample y;
  y.x = u - tau * u1 + tau * tau * u2 - tau * tau * tau * p.u3 + e;
  y.xd = u1 - tau * u2 + tau * tau * p.u3 - e / tau;
  y.xdd = u2 - tau * p.u3 + e / (tau * tau);
  return y;
}

}  // namespace gaitid::core
