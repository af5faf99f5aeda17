#include "gaitid/core/gait_model.hpp"

#include <cmath>
#include <stdexcept>

namespace gaitid::core {

namespace gait {
const std::array<const char*, kNumCoords> kCoordinateNames = {
    "pelvis_tx", "pelvis_ty", "pelvis_rot", "lumbar", "hip_r", "knee_r", "ankle_r", "mtp_r",
    "hip_l",     "knee_l",    "ankle_l",    "mtp_l"};
}

namespace {
Body make(const std::string& name, int parent, JointType j, const std::string& coord, Vec2 p_PJ, double mass,
          Vec2 com, double inertia) {
  Body b;
  b.name = name;
  b.parent = parent;
  b.joint = j;
  b.coordinate = coord;
  b.p_PJ = p_PJ;
  b.mass = mass;
  b.com = com;
  b.inertia = inertia;
  return b;
}
}  // namespace

Model build_gait_model(const Anthropometry& a, const ContactParams& heel, const ContactParams& forefoot,
                       double mtp_k) {
  if (!(a.mass > 0.0)) throw std::invalid_argument("anthropometry.mass must be > 0, found " + std::to_string(a.mass));
  const double H = a.height;
  const double Lhat = a.hat_length > 0 ? a.hat_length : 0.288 * H;
  const double Lth = a.thigh_length > 0 ? a.thigh_length : 0.245 * H;
  const double Lsh = a.shank_length > 0 ? a.shank_length : 0.246 * H;
  if (!(Lhat > a.lumbar_height))
    throw std::invalid_argument("anthropometry.hat_length must exceed lumbar_height");
  const double M = a.mass;
  Model m;
  using gait::kCoordinateNames;
  m.bodies.push_back(make("pelvis_tx_frame", -1, JointType::PrismaticX, kCoordinateNames[0], {0, 0}, 0, {0, 0}, 0));
  m.bodies.push_back(make("pelvis_ty_frame", 0, JointType::PrismaticY, kCoordinateNames[1], {0, 0}, 0, {0, 0}, 0));
  m.bodies.push_back(make("pelvis", 1, JointType::Revolute, kCoordinateNames[2], {0, 0}, a.pelvis_mass, {0, 0}, 0));
  {
    const double mh = a.hat.mass * M;
    // HAT centre of mass sits com*L above the hip line; the lumbar pin is lumbar_height above it.
    const double rho = a.hat.gyration * Lhat;
    m.bodies.push_back(make("hat", 2, JointType::Revolute, kCoordinateNames[3], {0, a.lumbar_height}, mh,
                            {0, a.hat.com * Lhat - a.lumbar_height}, mh * rho * rho));
  }
  for (int side = 0; side < 2; ++side) {
    const std::string s = side == 0 ? "_r" : "_l";
    const FootGeometry& f = side == 0 ? a.foot_r : a.foot_l;
    const int base = 4 + 4 * side;
    const double mt = a.thigh.mass * M, ms = a.shank.mass * M, mf = a.foot.mass * M, mo = a.toes.mass * M;
    const int thigh = static_cast<int>(m.bodies.size());
    m.bodies.push_back(make("thigh" + s, 2, JointType::Revolute, kCoordinateNames[base], {0, 0}, mt,
                            {0, -a.thigh.com * Lth}, mt * std::pow(a.thigh.gyration * Lth, 2)));
    const int shank = static_cast<int>(m.bodies.size());
    m.bodies.push_back(make("shank" + s, thigh, JointType::Revolute, kCoordinateNames[base + 1], {0, -Lth}, ms,
                            {0, -a.shank.com * Lsh}, ms * std::pow(a.shank.gyration * Lsh, 2)));
    // Foot: segment from the ankle to the metatarsal head; centre of mass halfway along it.
    const Vec2 met_joint = f.metatarsal + Vec2(0, f.metatarsal_radius);
    const double Lf = met_joint.norm();
    const int foot = static_cast<int>(m.bodies.size());
    m.bodies.push_back(make("foot" + s, shank, JointType::Revolute, kCoordinateNames[base + 2], {0, -Lsh}, mf,
                            a.foot.com * met_joint, mf * std::pow(a.foot.gyration * Lf, 2)));
    const int toes = static_cast<int>(m.bodies.size());
    m.bodies.push_back(make("toes" + s, foot, JointType::Revolute, kCoordinateNames[base + 3], met_joint, mo,
                            {a.toes.com * f.toe_length, 0.0}, mo * std::pow(a.toes.gyration * f.toe_length, 2)));
    ContactSphere h{"heel" + s, foot, f.heel + Vec2(0, f.heel_radius), f.heel_radius, heel};
    ContactSphere mt_s{"metatarsal" + s, foot, f.metatarsal + Vec2(0, f.metatarsal_radius), f.metatarsal_radius,
                       forefoot};
    // Toe tip: toe_length ahead of the metatarsal head, its sphere resting on the sole line.
    ContactSphere t{"toe" + s, toes, Vec2(f.toe_length, f.toe_radius - f.metatarsal_radius), f.toe_radius, forefoot};
    m.contacts.push_back(h);
    m.contacts.push_back(mt_s);
    m.contacts.push_back(t);
    JointSpring sp;
    sp.name = "mtp" + s;
    sp.coordinate = base + 3;
    sp.k = mtp_k;
    m.springs.push_back(sp);
    (void)shank;
  }
  m.validate();
  return m;
}

}  // namespace gaitid::core
