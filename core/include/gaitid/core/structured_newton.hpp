#pragma once
/// \file structured_newton.hpp
/// The Newton matrix of the BDF corrector, I - gamma J, for gaitid's state y = [q_f, qd_f, z]
/// (nf, nf, nc), solved by eliminating the blocks that the structure fixes instead of a dense
/// (2 nf + nc)^2 LU. The Jacobian has the form
///
///     J = [ 0    I    0  ]   d q_f / dt  = qd_f
///         [ Dvq  Dvv  Dvz ]   d qd_f / dt = qdd_f(q, qd, z)
///         [ Dzq  Dzv  0  ]   d z / dt    = slip velocity (never depends on z)
///
/// so x_q and x_z follow from x_v and only an nf x nf system is factored:
///   E = Dzv + gamma Dzq,  S = I - gamma (Dvv + gamma Dvq + gamma Dvz E).
#include <Eigen/Core>
#include <vector>

namespace gaitid::core {

class StructuredNewtonMatrix {
 public:
  StructuredNewtonMatrix(int nf, int nc);
  int nf() const { return nf_; }
  int nc() const { return nc_; }
  int size() const { return 2 * nf_ + nc_; }
  /// The Jacobian's nontrivial rows, (nf + nc) x (2 nf + nc): rows 0..nf-1 are d qdd_f / dy,
  /// rows nf.. are d zdot / dy. The z columns of the z rows are ignored (taken as zero).
  Eigen::MatrixXd& rows() { return D_; }
  const Eigen::MatrixXd& rows() const { return D_; }
  /// LU factorisation (partial pivoting) of the reduced matrix for this gamma. False when singular.
  bool factor(double gamma);
  /// x = (I - gamma J)^-1 b with the gamma of the last factor(); x and b (size()) may alias.
  void solve(const double* b, double* x) const;
  /// The dense I - gamma J (size() x size()) that this represents, for tests.
  Eigen::MatrixXd dense(double gamma) const;

 private:
  int nf_, nc_;
  double gamma_ = 0.0;
  Eigen::MatrixXd D_;   ///< (nf + nc) x n Jacobian rows
  // Products formed once per factor(), row-major, for the solve: rhs_v = b_v + P b_q + Q b_z,
  // x_v = S^-1 rhs_v, x_z = b_z + R b_q + T x_v, x_q = b_q + gamma x_v; only the contacts whose
  // rows or columns are nonzero (in contact) take part.
  std::vector<int> act_;   ///< active contacts
  std::vector<double> P_, Q_, R_, T_, S_;  ///< nf x nf, nf x na, na x nf, na x nf, nf x nf (LU)
  std::vector<double> E_;  ///< na x nf
  std::vector<int> piv_;
  mutable std::vector<double> rv_;
};

}  // namespace gaitid::core
