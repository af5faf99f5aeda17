#pragma once
#include <memory>
#include <vector>

#include "gaitid/core/model.hpp"
#include "gaitid/core/simulate.hpp"

namespace gaitid::test {
using namespace gaitid::core;

/// A chain of point-mass links hanging from the origin, each of length L and mass m.
inline Model pendulum_chain(int n, double L = 1.0, double m = 1.0, double inertia = 0.0) {
  Model model;
  for (int i = 0; i < n; ++i) {
    Body b;
    b.name = "link" + std::to_string(i);
    b.coordinate = "q" + std::to_string(i);
    b.parent = i - 1;
    b.joint = JointType::Revolute;
    b.p_PJ = i == 0 ? Vec2(0, 0) : Vec2(0, -L);
    b.mass = m;
    b.com = Vec2(0, -L);
    b.inertia = inertia;
    model.bodies.push_back(b);
  }
  return model;
}

/// A free point mass on x/y sliders carrying one contact sphere at its centre.
inline Model sphere_on_floor(double mass, double radius, const ContactParams& p) {
  Model model;
  Body bx;
  bx.name = "x_frame"; bx.coordinate = "x"; bx.joint = JointType::PrismaticX; bx.parent = -1;
  Body by;
  by.name = "ball"; by.coordinate = "y"; by.joint = JointType::PrismaticY; by.parent = 0; by.mass = mass;
  by.inertia = 0.4 * mass * radius * radius;
  model.bodies = {bx, by};
  ContactSphere s;
  s.name = "ball"; s.body = 1; s.center = Vec2::Zero(); s.radius = radius; s.params = p;
  model.contacts.push_back(s);
  return model;
}

inline std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = a + (b - a) * i / (n - 1);
  return t;
}

inline SimulationInputs free_inputs(const Model& m) {
  SimulationInputs in;
  in.driven.assign(static_cast<std::size_t>(m.nq()), nullptr);
  in.q0 = Eigen::VectorXd::Zero(m.nq());
  in.qd0 = Eigen::VectorXd::Zero(m.nq());
  return in;
}
}  // namespace gaitid::test
