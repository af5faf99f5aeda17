#include "gaitid/core/kinematics.hpp"

#include <cmath>

namespace gaitid::core {

namespace {
inline Vec2 rotate(double th, const Vec2& v) {
  const double c = std::cos(th), s = std::sin(th);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
}  // namespace

void forward_kinematics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = model.nq();
  for (int i = 0; i < n; ++i) {
    const Body& b = model.bodies[static_cast<std::size_t>(i)];
    const double th_p = b.parent < 0 ? 0.0 : ws.theta[static_cast<std::size_t>(b.parent)];
    const Vec2 o_p = b.parent < 0 ? Vec2::Zero() : ws.p_WB[static_cast<std::size_t>(b.parent)];
    const double c = std::cos(th_p), s = std::sin(th_p);
    const Vec2 o{o_p.x() + c * b.p_PJ.x() - s * b.p_PJ.y(), o_p.y() + s * b.p_PJ.x() + c * b.p_PJ.y()};
    auto& S = ws.S[static_cast<std::size_t>(i)];
    switch (b.joint) {
      case JointType::Revolute:
        ws.theta[static_cast<std::size_t>(i)] = th_p + q(i);
        ws.p_WB[static_cast<std::size_t>(i)] = o;
        S << 1.0, o.y(), -o.x();
        break;
      case JointType::PrismaticX:
        ws.theta[static_cast<std::size_t>(i)] = th_p;
        ws.p_WB[static_cast<std::size_t>(i)] = o + q(i) * Vec2(c, s);
        S << 0.0, c, s;
        break;
      case JointType::PrismaticY:
        ws.theta[static_cast<std::size_t>(i)] = th_p;
        ws.p_WB[static_cast<std::size_t>(i)] = o + q(i) * Vec2(-s, c);
        S << 0.0, -s, c;
        break;
    }
  }
}

void forward_kinematics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qd) {
  forward_kinematics(model, ws, q);
  const int n = model.nq();
  for (int i = 0; i < n; ++i) {
    const int p = model.bodies[static_cast<std::size_t>(i)].parent;
    ws.V[static_cast<std::size_t>(i)] = (p < 0 ? Vec3::Zero() : ws.V[static_cast<std::size_t>(p)]) +
                                        ws.S[static_cast<std::size_t>(i)] * qd(i);
  }
}

Vec2 point_position(const Workspace& ws, int body, const Vec2& p_B) {
  return ws.p_WB[static_cast<std::size_t>(body)] + rotate(ws.theta[static_cast<std::size_t>(body)], p_B);
}

Vec2 point_velocity(const Workspace& ws, int body, const Vec2& p_B) {
  return twist_at(ws.V[static_cast<std::size_t>(body)], point_position(ws, body, p_B));
}

bool is_ancestor(const Model& model, int j, int b) {
  for (int k = b; k >= 0; k = model.bodies[static_cast<std::size_t>(k)].parent)
    if (k == j) return true;
  return false;
}

void point_jacobian(const Model& model, const Workspace& ws, int body, const Vec2& p_B,
                    Eigen::Ref<Eigen::MatrixXd> J) {
  J.setZero();
  const Vec2 p = point_position(ws, body, p_B);
  for (int k = body; k >= 0; k = model.bodies[static_cast<std::size_t>(k)].parent) {
    const Vec2 v = twist_at(ws.S[static_cast<std::size_t>(k)], p);
    J(0, k) = v.x();
    J(1, k) = v.y();
  }
}

void angle_jacobian(const Model& model, int body, Eigen::Ref<Eigen::RowVectorXd> J) {
  J.setZero();
  for (int k = body; k >= 0; k = model.bodies[static_cast<std::size_t>(k)].parent)
    if (model.bodies[static_cast<std::size_t>(k)].joint == JointType::Revolute) J(k) = 1.0;
}

double kinetic_energy(const Model& model, const Workspace& ws) {
  double T = 0.0;
  for (int i = 0; i < model.nq(); ++i) {
    const Body& b = model.bodies[static_cast<std::size_t>(i)];
    if (b.mass == 0.0 && b.inertia == 0.0) continue;
    const Vec2 c = point_position(ws, i, b.com);
    const Vec2 v = twist_at(ws.V[static_cast<std::size_t>(i)], c);
    const double w = ws.V[static_cast<std::size_t>(i)](0);
    T += 0.5 * (b.mass * v.squaredNorm() + b.inertia * w * w);
  }
  return T;
}

double potential_energy(const Model& model, const Workspace& ws) {
  double U = 0.0;
  for (int i = 0; i < model.nq(); ++i) {
    const Body& b = model.bodies[static_cast<std::size_t>(i)];
    if (b.mass == 0.0) continue;
    U -= b.mass * model.gravity.dot(point_position(ws, i, b.com));
  }
  return U;
}

Vec2 center_of_mass(const Model& model, const Workspace& ws) {
  Vec2 acc = Vec2::Zero();
  double m = 0.0;
  for (int i = 0; i < model.nq(); ++i) {
    const Body& b = model.bodies[static_cast<std::size_t>(i)];
    acc += b.mass * point_position(ws, i, b.com);
    m += b.mass;
  }
  return m > 0.0 ? Vec2(acc / m) : Vec2::Zero();
}

}  // namespace gaitid::core
