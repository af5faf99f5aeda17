#include "residual_covariance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gaitid::identify::detail {

// Newey-West: S = sum over the (trial, channel) blocks of sum_{|l| <= L} (1 - |l| / (L + 1)) sum_t g_t g_{t-l}^T, g_t = J_t^T r_t.
// The bandwidth is Andrews' (1991) plug-in for Bartlett weights and AR(1) residuals,
// L = 1.1447 (a n)^(1/3), a = 4 rho^2 / ((1 - rho)^2 (1 + rho)^2), rho the pooled lag-1 autocorrelation.
NeweyWest newey_west(const Evaluation& e, const Eigen::MatrixXd& J, bool sandwich, bool ar1) {
  const int nc = static_cast<int>(Channel::kCount);
  NeweyWest o;
  o.lag1.assign(static_cast<std::size_t>(nc), std::numeric_limits<double>::quiet_NaN());
  o.bandwidth.assign(static_cast<std::size_t>(nc), 0);
  for (int c = 0; c < nc; ++c) {
    double num = 0, den = 0, n = 0, blocks = 0;
    for (const auto& b : e.blocks) {
      if (static_cast<int>(b.channel) != c) continue;
      for (std::size_t t = 0; t < b.count; ++t) {
        const double x = e.residuals[b.begin + t];
        den += x * x;
        if (t > 0) num += x * e.residuals[b.begin + t - 1];
      }
      n += static_cast<double>(b.count);
      blocks += 1;
    }
    if (blocks == 0 || den <= 0) continue;
    const double rho = num / den;
    o.lag1[static_cast<std::size_t>(c)] = rho;
    if (sandwich && rho > 0) {
      const double q = std::min(rho, 0.97);
      const double a = 4 * q * q / ((1 - q) * (1 - q) * (1 + q) * (1 + q));
      const double nb = n / blocks;
      o.bandwidth[static_cast<std::size_t>(c)] = static_cast<int>(std::min(nb - 1, std::ceil(1.1447 * std::cbrt(a * nb))));
    }
  }
  const int p = static_cast<int>(J.cols());
  if (!sandwich || J.rows() != static_cast<Eigen::Index>(e.residuals.size()) || p == 0) return o;
  o.S = Eigen::MatrixXd::Zero(p, p);
  if (ar1) {
    // Parametric: the residual of each (trial, channel) block an AR(1) series with the channel's lag-1
    // autocorrelation (bias-corrected, Kendall 1954: rho + (1 + 3 rho) / n) and variance; S = J^T Sigma J.
    const int nc2 = static_cast<int>(Channel::kCount);
    std::vector<double> var(static_cast<std::size_t>(nc2), 0.0), cnt(static_cast<std::size_t>(nc2), 0.0);
    for (const auto& b : e.blocks)
      for (std::size_t t = 0; t < b.count; ++t) {
        var[static_cast<std::size_t>(b.channel)] += e.residuals[b.begin + t] * e.residuals[b.begin + t];
        cnt[static_cast<std::size_t>(b.channel)] += 1;
      }
    for (const auto& b : e.blocks) {
      const auto c = static_cast<std::size_t>(b.channel);
      const double s2c = cnt[c] > p ? var[c] / (cnt[c] - p * cnt[c] / static_cast<double>(e.residuals.size())) : var[c] / std::max(1.0, cnt[c]);
      double rho = std::isfinite(o.lag1[c]) ? o.lag1[c] : 0.0;
      rho = std::clamp(rho + (1 + 3 * rho) / static_cast<double>(b.count), 0.0, 0.99);
      const Eigen::Index m = static_cast<Eigen::Index>(b.count);
      const Eigen::MatrixXd Jb = J.middleRows(static_cast<Eigen::Index>(b.begin), m);
      Eigen::MatrixXd R(m, m);
      for (Eigen::Index i = 0; i < m; ++i)
        for (Eigen::Index j = 0; j < m; ++j) R(i, j) = std::pow(rho, static_cast<double>(std::abs(i - j)));
      o.S += s2c * Jb.transpose() * R * Jb;
    }
    return o;
  }
  for (const auto& b : e.blocks) {
    const int L = o.bandwidth[static_cast<std::size_t>(b.channel)];
    Eigen::MatrixXd G(static_cast<Eigen::Index>(b.count), p);
    for (std::size_t t = 0; t < b.count; ++t)
      G.row(static_cast<Eigen::Index>(t)) = J.row(static_cast<Eigen::Index>(b.begin + t)) * e.residuals[b.begin + t];
    o.S += G.transpose() * G;
    for (int l = 1; l <= L && l < static_cast<int>(b.count); ++l) {
      const double w = 1.0 - static_cast<double>(l) / (L + 1);
      const Eigen::Index m = static_cast<Eigen::Index>(b.count) - l;
      const Eigen::MatrixXd X = G.bottomRows(m).transpose() * G.topRows(m);
      o.S += w * (X + X.transpose());
    }
  }
  return o;
}

double ar1_variance_inflation(const Evaluation& e, const Eigen::MatrixXd& J, int k) {
  const Eigen::Index n = J.rows(), p = J.cols();
  if (p == 0 || k < 0 || k >= p || n != static_cast<Eigen::Index>(e.residuals.size()) || n <= p || !J.allFinite()) return 1.0;
  const NeweyWest nw = newey_west(e, J, true, true);
  if (nw.S.rows() != p) return 1.0;
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
  if (lu.rank() < p) return 1.0;
  const Eigen::MatrixXd inv = lu.inverse();
  double rss = 0;
  for (double r : e.residuals) rss += r * r;
  const double white = rss / static_cast<double>(n - p) * inv(k, k);
  const double sandwich = (inv * nw.S * inv)(k, k);
  if (!(white > 0) || !std::isfinite(sandwich)) return 1.0;
  return std::max(1.0, sandwich / white);
}

}  // namespace gaitid::identify::detail
