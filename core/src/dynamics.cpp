#include "gaitid/core/dynamics.hpp"

#include <cmath>

#include "gaitid/core/kinematics.hpp"

namespace gaitid::core {

namespace {
// Spatial inertia about the world origin of a body with mass m, inertia Ic about its centre c.
inline Mat3 spatial_inertia(double m, double Icom, const Vec2& c) {
  Mat3 I;
  I << Icom + m * c.squaredNorm(), -m * c.y(), m * c.x(),
       -m * c.y(), m, 0.0,
       m * c.x(), 0.0, m;
  return I;
}
// Motion cross product m1 x m2.
inline Vec3 crm(const Vec3& a, const Vec3& b) {
  return {0.0, -a(0) * b(2) + a(2) * b(0), a(0) * b(1) - a(1) * b(0)};
}
// Force cross product v x* f.
inline Vec3 crf(const Vec3& v, const Vec3& f) {
  return {v(1) * f(2) - v(2) * f(1), -v(0) * f(2), v(0) * f(1)};
}
inline Mat3 body_inertia(const Model& model, const Workspace& ws, int i) {
  const Body& b = model.bodies[static_cast<std::size_t>(i)];
  const double th = ws.theta[static_cast<std::size_t>(i)];
  const double c = std::cos(th), s = std::sin(th);
  const Vec2 p = ws.p_WB[static_cast<std::size_t>(i)];
  const Vec2 com{p.x() + c * b.com.x() - s * b.com.y(), p.y() + s * b.com.x() + c * b.com.y()};
  return spatial_inertia(b.mass, b.inertia, com);
}
}  // namespace

const Eigen::MatrixXd& mass_matrix(const Model& model, Workspace& ws) {
  const int n = model.nq();
  for (int i = 0; i < n; ++i) ws.Ic[static_cast<std::size_t>(i)] = body_inertia(model, ws, i);
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.bodies[static_cast<std::size_t>(i)].parent;
    if (p >= 0) ws.Ic[static_cast<std::size_t>(p)] += ws.Ic[static_cast<std::size_t>(i)];
  }
  for (int i = 0; i < n; ++i) {
    const Vec3 F = ws.Ic[static_cast<std::size_t>(i)] * ws.S[static_cast<std::size_t>(i)];
    ws.M(i, i) = ws.S[static_cast<std::size_t>(i)].dot(F);
    for (int j = model.bodies[static_cast<std::size_t>(i)].parent; j >= 0;
         j = model.bodies[static_cast<std::size_t>(j)].parent) {
      const double v = ws.S[static_cast<std::size_t>(j)].dot(F);
      ws.M(i, j) = v;
      ws.M(j, i) = v;
    }
    // Entries between i and non-ancestors are never written: zero since the Workspace was built.
  }
  return ws.M;
}

void clear_external_forces(Workspace& ws) {
  for (auto& f : ws.f_ext) f.setZero();
}

const Eigen::VectorXd& inverse_dynamics(const Model& model, Workspace& ws,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  const int n = model.nq();
  const Vec3 a0(0.0, -model.gravity.x(), -model.gravity.y());
  for (int i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const int p = model.bodies[si].parent;
    const Vec3 Vp = p < 0 ? Vec3::Zero().eval() : ws.V[static_cast<std::size_t>(p)];
    const Vec3 Ap = p < 0 ? a0 : ws.A[static_cast<std::size_t>(p)];
    // Sdot qd = V_parent x (S qd) = V_parent x V_i, since S x S = 0.
    ws.A[si] = Ap + crm(Vp, ws.V[si]) + ws.S[si] * qdd(i);
    const Mat3 I = body_inertia(model, ws, i);
    ws.F[si] = I * ws.A[si] + crf(ws.V[si], I * ws.V[si]) - ws.f_ext[si];
  }
  for (int i = n - 1; i >= 0; --i) {
    const auto si = static_cast<std::size_t>(i);
    ws.tau(i) = ws.S[si].dot(ws.F[si]);
    const int p = model.bodies[si].parent;
    if (p >= 0) ws.F[static_cast<std::size_t>(p)] += ws.F[si];
  }
  return ws.tau;
}

bool forward_dynamics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& tau,
                      const std::vector<bool>& driven, const Eigen::Ref<const Eigen::VectorXd>& qdd_driven) {
  const int n = model.nq();
  int nf = 0;
  for (int i = 0; i < n; ++i) {
    if (driven[static_cast<std::size_t>(i)]) {
      ws.qdd_tmp(i) = qdd_driven(i);
    } else {
      ws.qdd_tmp(i) = 0.0;
      ws.free_idx[static_cast<std::size_t>(nf++)] = i;
    }
  }
  inverse_dynamics(model, ws, ws.qdd_tmp);  // bias + driven inertia - external
  mass_matrix(model, ws);
  for (int a = 0; a < nf; ++a) {
    const int i = ws.free_idx[static_cast<std::size_t>(a)];
    ws.rhs_f(a) = tau(i) - ws.tau(i);
    for (int b = 0; b <= a; ++b) ws.Mff(a, b) = ws.M(i, ws.free_idx[static_cast<std::size_t>(b)]);
  }
  // In-place Cholesky of the lower triangle, then two triangular solves.
  for (int j = 0; j < nf; ++j) {
    double d = ws.Mff(j, j);
    for (int k = 0; k < j; ++k) d -= ws.Mff(j, k) * ws.Mff(j, k);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    ws.Mff(j, j) = d;
    for (int i = j + 1; i < nf; ++i) {
      double s = ws.Mff(i, j);
      for (int k = 0; k < j; ++k) s -= ws.Mff(i, k) * ws.Mff(j, k);
      ws.Mff(i, j) = s / d;
    }
  }
  for (int i = 0; i < nf; ++i) {
    double s = ws.rhs_f(i);
    for (int k = 0; k < i; ++k) s -= ws.Mff(i, k) * ws.rhs_f(k);
    ws.rhs_f(i) = s / ws.Mff(i, i);
  }
  for (int i = nf - 1; i >= 0; --i) {
    double s = ws.rhs_f(i);
    for (int k = i + 1; k < nf; ++k) s -= ws.Mff(k, i) * ws.rhs_f(k);
    ws.rhs_f(i) = s / ws.Mff(i, i);
  }
  ws.qdd = ws.qdd_tmp;
  for (int a = 0; a < nf; ++a) ws.qdd(ws.free_idx[static_cast<std::size_t>(a)]) = ws.rhs_f(a);
  return true;
}

void add_spring_forces(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> tau) {
  for (const auto& s : model.springs) tau(s.coordinate) += spring_torque(s, q(s.coordinate), qd(s.coordinate));
}

double spring_energy(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  double U = 0.0;
  for (const auto& s : model.springs) {
    const double dq = q(s.coordinate) - s.theta0;
    const double k = (dq < 0.0 && s.k_neg >= 0.0) ? s.k_neg : s.k;
    U += 0.5 * k * dq * dq;
  }
  return U;
}

}  // namespace gaitid::core
