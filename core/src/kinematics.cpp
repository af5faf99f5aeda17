#include "gaitid/core/kinematics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gaitid::core {

namespace {
// The position stage for the bodies `keep` flags (all of them, or a set closed under parents).
template <class Keep>
void position_stage(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q, Keep keep) {
  const int n = model.nq();
  for (int i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (!keep(si)) continue;
    const Body& b = model.bodies[si];
    double th_p = 0.0, c_p = 1.0, s_p = 0.0;
    Vec2 o_p = Vec2::Zero();
    if (b.parent >= 0) {
      const auto sp = static_cast<std::size_t>(b.parent);
      th_p = ws.theta[sp];
      c_p = ws.cos_theta[sp];
      s_p = ws.sin_theta[sp];
      o_p = ws.p_WB[sp];
    }
    const Vec2 o{o_p.x() + c_p * b.p_PJ.x() - s_p * b.p_PJ.y(), o_p.y() + s_p * b.p_PJ.x() + c_p * b.p_PJ.y()};
    Vec3& S = ws.S[si];
    double c = c_p, s = s_p;
    switch (b.joint) {
      case JointType::Revolute: {
        const double qi = q(i);
        ws.theta[si] = th_p + qi;
        // The joint angle's sine and cosine, computed only when q(i) changed since the last call
        // (a driven coordinate at the same time, or every coordinate but one in a finite-difference
        // column), composed with the parent's rotation.
        if (!(ws.q_trig[si] == qi)) {
          ws.cos_q[si] = std::cos(qi);
          ws.sin_q[si] = std::sin(qi);
          ws.q_trig[si] = qi;
        }
        const double cq = ws.cos_q[si], sq = ws.sin_q[si];
        c = c_p * cq - s_p * sq;
        s = s_p * cq + c_p * sq;
        ws.p_WB[si] = o;
        S << 1.0, o.y(), -o.x();
        break;
      }
      case JointType::PrismaticX:
        ws.theta[si] = th_p;
        ws.p_WB[si] = o + q(i) * Vec2(c_p, s_p);
        S << 0.0, c_p, s_p;
        break;
      case JointType::PrismaticY:
        ws.theta[si] = th_p;
        ws.p_WB[si] = o + q(i) * Vec2(-s_p, c_p);
        S << 0.0, -s_p, c_p;
        break;
    }
    ws.cos_theta[si] = c;
    ws.sin_theta[si] = s;
  }
  ws.inertias_current = false;  // body_inertias() computes them when dynamics asks
  ws.force_inertias_current = false;
}

template <class Keep>
void velocity_stage(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& qd, Keep keep) {
  const int n = model.nq();
  for (int i = 0; i < n; ++i) {
    if (!keep(static_cast<std::size_t>(i))) continue;
    const int p = model.bodies[static_cast<std::size_t>(i)].parent;
    ws.V[static_cast<std::size_t>(i)] = (p < 0 ? Vec3::Zero() : ws.V[static_cast<std::size_t>(p)]) +
                                        ws.S[static_cast<std::size_t>(i)] * qd(i);
  }
}

void check_flags(const Model& model, const std::vector<char>& bodies) {
  if (static_cast<int>(bodies.size()) != model.nq())
    throw std::invalid_argument("kinematics: " + std::to_string(model.nq()) + " body flags expected, found " + std::to_string(bodies.size()));
}
}  // namespace

void forward_kinematics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q) {
  position_stage(model, ws, q, [](std::size_t) { return true; });
}

void forward_kinematics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const std::vector<char>& bodies) {
  check_flags(model, bodies);
  position_stage(model, ws, q, [&bodies](std::size_t i) { return bodies[i] != 0; });
}

namespace {
void body_inertia(const Model& model, Workspace& ws, std::size_t si) {
  const Body& b = model.bodies[si];
  const double c = ws.cos_theta[si], s = ws.sin_theta[si];
  const Vec2& p = ws.p_WB[si];
  const double cx = p.x() + c * b.com.x() - s * b.com.y(), cy = p.y() + s * b.com.x() + c * b.com.y();
  SpatialInertia& I = ws.I_WB[si];
  I.m = b.mass;
  I.hx = b.mass * cx;
  I.hy = b.mass * cy;
  I.Io = b.inertia + b.mass * (cx * cx + cy * cy);
}
}  // namespace

void body_inertias(const Model& model, Workspace& ws) {
  if (ws.inertias_current) return;
  for (int i = 0; i < model.nq(); ++i) body_inertia(model, ws, static_cast<std::size_t>(i));
  ws.inertias_current = ws.force_inertias_current = true;
}

void force_body_inertias(const Model& model, Workspace& ws) {
  if (ws.inertias_current || ws.force_inertias_current) return;
  for (int i = 0; i < model.nq(); ++i)
    if (ws.force_body[static_cast<std::size_t>(i)]) body_inertia(model, ws, static_cast<std::size_t>(i));
  ws.force_inertias_current = true;
}

void body_velocities(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& qd) {
  velocity_stage(model, ws, qd, [](std::size_t) { return true; });
}

void body_velocities(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& qd,
                     const std::vector<char>& bodies) {
  check_flags(model, bodies);
  velocity_stage(model, ws, qd, [&bodies](std::size_t i) { return bodies[i] != 0; });
}

void forward_kinematics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qd) {
  forward_kinematics(model, ws, q);
  body_velocities(model, ws, qd);
}

Vec2 point_position(const Workspace& ws, int body, const Vec2& p_B) {
  const auto b = static_cast<std::size_t>(body);
  const double c = ws.cos_theta[b], s = ws.sin_theta[b];
  return ws.p_WB[b] + Vec2(c * p_B.x() - s * p_B.y(), s * p_B.x() + c * p_B.y());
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
