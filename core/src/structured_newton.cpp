#include "gaitid/core/structured_newton.hpp"

#include <cmath>
#include <utility>

namespace gaitid::core {

StructuredNewtonMatrix::StructuredNewtonMatrix(int nf, int nc)
    : nf_(nf), nc_(nc), D_(Eigen::MatrixXd::Zero(nf + nc, 2 * nf + nc)) {
  const auto f = static_cast<std::size_t>(nf), c = static_cast<std::size_t>(nc);
  act_.reserve(c);
  P_.assign(f * f, 0.0);
  Q_.assign(f * c, 0.0);
  R_.assign(c * f, 0.0);
  T_.assign(c * f, 0.0);
  E_.assign(c * f, 0.0);
  S_.assign(f * f, 0.0);
  piv_.assign(f, 0);
  rv_.assign(f, 0.0);
}

bool StructuredNewtonMatrix::factor(double gamma) {
  const int nf = nf_, nc = nc_;
  const double g = gamma;
  gamma_ = gamma;
  // Blocks of D_: Dvq = D_(0:nf, 0:nf), Dvv = D_(0:nf, nf:2nf), Dvz = D_(0:nf, 2nf:), Dzq = D_(nf:, 0:nf),
  // Dzv = D_(nf:, nf:2nf). A contact takes part when its z row or its z column is nonzero.
  act_.clear();
  for (int c = 0; c < nc; ++c) {
    bool nz = false;
    for (int j = 0; j < 2 * nf && !nz; ++j) nz = D_(nf + c, j) != 0.0;
    for (int i = 0; i < nf && !nz; ++i) nz = D_(i, 2 * nf + c) != 0.0;
    if (nz) act_.push_back(c);
  }
  const int na = static_cast<int>(act_.size());
  for (int k = 0; k < na; ++k) {
    const int c = act_[static_cast<std::size_t>(k)];
    for (int j = 0; j < nf; ++j) {
      const double e = D_(nf + c, nf + j) + g * D_(nf + c, j);  // E = Dzv + gamma Dzq
      E_[static_cast<std::size_t>(k * nf + j)] = e;
      T_[static_cast<std::size_t>(k * nf + j)] = g * e;
      R_[static_cast<std::size_t>(k * nf + j)] = g * D_(nf + c, j);
    }
  }
  for (int i = 0; i < nf; ++i) {
    for (int k = 0; k < na; ++k) Q_[static_cast<std::size_t>(i * na + k)] = g * D_(i, 2 * nf + act_[static_cast<std::size_t>(k)]);
    for (int j = 0; j < nf; ++j) {
      double dzq = 0.0, dze = 0.0;  // (Dvz Dzq)_ij, (Dvz E)_ij over the active contacts
      for (int k = 0; k < na; ++k) {
        const double dvz = D_(i, 2 * nf + act_[static_cast<std::size_t>(k)]);
        dzq += dvz * D_(nf + act_[static_cast<std::size_t>(k)], j);
        dze += dvz * E_[static_cast<std::size_t>(k * nf + j)];
      }
      P_[static_cast<std::size_t>(i * nf + j)] = g * (D_(i, j) + g * dzq);
      const double G = D_(i, nf + j) + g * D_(i, j) + g * dze;
      S_[static_cast<std::size_t>(i * nf + j)] = (i == j ? 1.0 : 0.0) - g * G;
    }
  }
  // In-place LU with partial pivoting (row-major).
  double* S = S_.data();
  for (int k = 0; k < nf; ++k) {
    int p = k;
    double big = std::abs(S[k * nf + k]);
    for (int i = k + 1; i < nf; ++i)
      if (std::abs(S[i * nf + k]) > big) { big = std::abs(S[i * nf + k]); p = i; }
    piv_[static_cast<std::size_t>(k)] = p;
    if (!(big > 0.0) || !std::isfinite(big)) return false;
    if (p != k)
      for (int j = 0; j < nf; ++j) std::swap(S[k * nf + j], S[p * nf + j]);
    const double inv = 1.0 / S[k * nf + k];
    for (int i = k + 1; i < nf; ++i) {
      const double l = (S[i * nf + k] *= inv);
      if (l == 0.0) continue;
      for (int j = k + 1; j < nf; ++j) S[i * nf + j] -= l * S[k * nf + j];
    }
  }
  return true;
}

void StructuredNewtonMatrix::solve(const double* b, double* x) const {
  const int nf = nf_, na = static_cast<int>(act_.size());
  const double g = gamma_;
  const double* bq = b;
  const double* bv = b + nf;
  const double* bz = b + 2 * nf;
  double* rv = rv_.data();
  for (int i = 0; i < nf; ++i) {  // rhs_v = b_v + P b_q + Q b_z
    const double* Pi = P_.data() + i * nf;
    const double* Qi = Q_.data() + i * na;
    double s = bv[i];
    for (int j = 0; j < nf; ++j) s += Pi[j] * bq[j];
    for (int k = 0; k < na; ++k) s += Qi[k] * bz[act_[static_cast<std::size_t>(k)]];
    rv[i] = s;
  }
  const double* S = S_.data();
  for (int k = 0; k < nf; ++k) {
    const int p = piv_[static_cast<std::size_t>(k)];
    if (p != k) std::swap(rv[k], rv[p]);
  }
  for (int i = 1; i < nf; ++i) {
    double s = rv[i];
    for (int j = 0; j < i; ++j) s -= S[i * nf + j] * rv[j];
    rv[i] = s;
  }
  for (int i = nf - 1; i >= 0; --i) {
    double s = rv[i];
    for (int j = i + 1; j < nf; ++j) s -= S[i * nf + j] * rv[j];
    rv[i] = s / S[i * nf + i];
  }
  // x_z = b_z + R b_q + T x_v (inactive contacts: x_z = b_z); x_q = b_q + gamma x_v. b is read
  // before x is written at each index, so they may alias.
  for (int c = 0; c < nc_; ++c) x[2 * nf + c] = bz[c];
  for (int k = 0; k < na; ++k) {
    const int c = act_[static_cast<std::size_t>(k)];
    const double* Rk = R_.data() + k * nf;
    const double* Tk = T_.data() + k * nf;
    double s = bz[c];
    for (int j = 0; j < nf; ++j) s += Rk[j] * bq[j] + Tk[j] * rv[j];
    x[2 * nf + c] = s;
  }
  for (int i = 0; i < nf; ++i) {
    x[i] = bq[i] + g * rv[i];
    x[nf + i] = rv[i];
  }
}

Eigen::MatrixXd StructuredNewtonMatrix::dense(double gamma) const {
  const int nf = nf_, nc = nc_, n = size();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int a = 0; a < nf; ++a) J(a, nf + a) = 1.0;
  J.block(nf, 0, nf, n) = D_.topRows(nf);
  J.block(2 * nf, 0, nc, 2 * nf) = D_.block(nf, 0, nc, 2 * nf);
  return Eigen::MatrixXd::Identity(n, n) - gamma * J;
}

}  // namespace gaitid::core
