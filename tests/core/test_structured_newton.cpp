// The reduced Newton solve (structured_newton.hpp) against a dense LU of the whole I - gamma J.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "gaitid/core/structured_newton.hpp"

using gaitid::core::StructuredNewtonMatrix;

namespace {
void fill_random(StructuredNewtonMatrix& A, std::mt19937& rng, int inactive_contact) {
  std::normal_distribution<double> N(0.0, 1.0);
  const int nf = A.nf(), nc = A.nc();
  Eigen::MatrixXd& D = A.rows();
  for (int i = 0; i < nf + nc; ++i)
    for (int j = 0; j < 2 * nf + nc; ++j) D(i, j) = (i < nf ? 1e4 : 1.0) * N(rng);  // stiff dynamics rows
  for (int c = 0; c < nc; ++c)
    for (int j = 2 * nf; j < 2 * nf + nc; ++j) D(nf + c, j) = 0.0;  // zdot never depends on z
  if (inactive_contact >= 0) {  // a contact off the floor: its row and column vanish
    D.row(nf + inactive_contact).setZero();
    D.col(2 * nf + inactive_contact).setZero();
  }
}
}  // namespace

TEST(StructuredNewton, SolveMatchesDenseLU) {
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int nf : {1, 6, 12})
    for (int nc : {0, 3, 6}) {
      StructuredNewtonMatrix A(nf, nc);
      for (double gamma : {1e-6, 1e-4, 3e-3}) {
        fill_random(A, rng, nc > 0 ? nc - 1 : -1);
        ASSERT_TRUE(A.factor(gamma));
        const Eigen::MatrixXd dense = A.dense(gamma);
        Eigen::VectorXd b(A.size());
        for (int i = 0; i < A.size(); ++i) b(i) = N(rng);
        const Eigen::VectorXd ref = dense.partialPivLu().solve(b);
        Eigen::VectorXd x(A.size());
        A.solve(b.data(), x.data());
        EXPECT_LT((x - ref).norm(), 1e-10 * ref.norm()) << "nf " << nf << " nc " << nc << " gamma " << gamma;
        EXPECT_LT((dense * x - b).norm(), 1e-10 * b.norm());
        Eigen::VectorXd y = b;  // in place
        A.solve(y.data(), y.data());
        EXPECT_EQ(y, x);
      }
    }
}

TEST(StructuredNewton, SingularReducedMatrixIsReported) {
  StructuredNewtonMatrix A(2, 0);
  A.rows().setZero();
  A.rows()(0, 2) = 1.0 / 0.5;  // d qdd_0 / d qd_0 = 1/gamma makes the reduced matrix's first row vanish
  EXPECT_FALSE(A.factor(0.5));
}
