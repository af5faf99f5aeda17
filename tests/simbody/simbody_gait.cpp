#include "simbody_gait.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <stdexcept>

namespace gaitid::simbody_ref {

using namespace SimTK;
namespace g = core::gait;

namespace {
// A planar body: mass m, centre of mass (cx, cy) in the body frame, inertia Izz about the centre
// of mass. The out-of-plane moments are set equal to Izz (any valid values give the same planar
// dynamics, since all mobilities are in the x-y plane and the products Ixz, Iyz are zero).
Body::Rigid planar_body(double m, double cx, double cy, double Izz) {
  const Vec3 com(cx, cy, 0);
  const Inertia central(Izz, Izz, Izz);
  return Body::Rigid(MassProperties(m, com, central.shiftFromMassCenter(com, m)));
}
}  // namespace

SimbodyGait::SimbodyGait(const core::Anthropometry& a)
    : matter(system), forces(system), gravity(forces, matter, Vec3(0, -9.81, 0)), discrete(forces, matter) {
  const double H = a.height, M = a.mass;
  const double Lhat = a.hat_length > 0 ? a.hat_length : 0.288 * H;
  const double Lth = a.thigh_length > 0 ? a.thigh_length : 0.245 * H;
  const double Lsh = a.shank_length > 0 ? a.shank_length : 0.246 * H;
  const Rotation Rz90(Pi / 2, ZAxis);

  // Pelvis: slider along ground x, slider along ground y (frames turned 90 deg about z so the
  // slider's x is ground y; the body orientation stays that of ground), then a pin about z at the
  // hip joint centre.
  mob[g::kPelvisTx] = MobilizedBody::Slider(matter.Ground(), Transform(), Body::Massless(), Transform());
  mob[g::kPelvisTy] =
      MobilizedBody::Slider(mob[g::kPelvisTx], Transform(Rz90), Body::Massless(), Transform(Rz90));
  const Body pelvis_body = a.pelvis_mass > 0 ? Body(planar_body(a.pelvis_mass, 0, 0, 0)) : Body(Body::Massless());
  mob[g::kPelvisRot] = MobilizedBody::Pin(mob[g::kPelvisTy], Transform(), pelvis_body, Transform());
  // HAT: pin lumbar_height above the hip centre; its centre of mass hat.com * Lhat above the hip line.
  {
    const double m = a.hat.mass * M, rho = a.hat.gyration * Lhat;
    mob[g::kLumbar] = MobilizedBody::Pin(mob[g::kPelvisRot], Transform(Vec3(0, a.lumbar_height, 0)),
                                         planar_body(m, 0, a.hat.com * Lhat - a.lumbar_height, m * rho * rho),
                                         Transform());
  }
  for (int side = 0; side < 2; ++side) {
    const core::FootGeometry& f = side == 0 ? a.foot_r : a.foot_l;
    const int hip = side == 0 ? g::kHipR : g::kHipL;
    const double mt = a.thigh.mass * M, ms = a.shank.mass * M, mf = a.foot.mass * M, mo = a.toes.mass * M;
    // Thigh and shank frames point down the segment (distal end at (0, -L)).
    mob[hip] = MobilizedBody::Pin(mob[g::kPelvisRot], Transform(),
                                  planar_body(mt, 0, -a.thigh.com * Lth, mt * std::pow(a.thigh.gyration * Lth, 2)),
                                  Transform());
    mob[hip + 1] = MobilizedBody::Pin(mob[hip], Transform(Vec3(0, -Lth, 0)),
                                      planar_body(ms, 0, -a.shank.com * Lsh, ms * std::pow(a.shank.gyration * Lsh, 2)),
                                      Transform());
    // Foot: origin at the ankle, x along the sole. Segment = ankle to the metatarsal joint, which
    // is the metatarsal sphere centre (one radius above the metatarsal sole point).
    const double jx = f.metatarsal.x(), jy = f.metatarsal.y() + f.metatarsal_radius;
    const double Lf = std::hypot(jx, jy);
    mob[hip + 2] = MobilizedBody::Pin(mob[hip + 1], Transform(Vec3(0, -Lsh, 0)),
                                      planar_body(mf, a.foot.com * jx, a.foot.com * jy,
                                                  mf * std::pow(a.foot.gyration * Lf, 2)),
                                      Transform());
    // Toes: frame at the metatarsal joint, x forward; centre of mass toes.com * toe_length ahead.
    mob[hip + 3] = MobilizedBody::Pin(mob[hip + 2], Transform(Vec3(jx, jy, 0)),
                                      planar_body(mo, a.toes.com * f.toe_length, 0,
                                                  mo * std::pow(a.toes.gyration * f.toe_length, 2)),
                                      Transform());
  }
  system.realizeTopology();
  state = system.getDefaultState();
  for (int i = 0; i < g::kNumCoords; ++i) {
    uidx[static_cast<std::size_t>(i)] = static_cast<int>(mob[static_cast<std::size_t>(i)].getFirstUIndex(state));
    if (mob[static_cast<std::size_t>(i)].getNumU(state) != 1 ||
        mob[static_cast<std::size_t>(i)].getFirstQIndex(state) != mob[static_cast<std::size_t>(i)].getFirstUIndex(state))
      throw std::logic_error("SimbodyGait: unexpected q/u layout");
  }
  tmp_u_.resize(g::kNumCoords);
  tmp_r_.resize(g::kNumCoords);
}

void SimbodyGait::set_state(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) {
  Vector& Q = state.updQ();
  Vector& U = state.updU();
  for (int i = 0; i < g::kNumCoords; ++i) {
    Q[uidx[static_cast<std::size_t>(i)]] = q(i);
    U[uidx[static_cast<std::size_t>(i)]] = qd(i);
  }
}

void SimbodyGait::set_mobility_forces(const Eigen::Ref<const Eigen::VectorXd>& tau) {
  for (int i = 0; i < g::kNumCoords; ++i) tmp_u_[uidx[static_cast<std::size_t>(i)]] = tau(i);
  discrete.setAllMobilityForces(state, tmp_u_);
}

void SimbodyGait::clear_body_forces() { discrete.clearAllBodyForces(state); }

void SimbodyGait::add_point_force(int coord, const Eigen::Vector2d& p_W, const Eigen::Vector2d& F_W) {
  system.realize(state, Stage::Position);
  const MobilizedBody& b = mob[static_cast<std::size_t>(coord)];
  const Vec3 station = b.findStationAtGroundPoint(state, Vec3(p_W.x(), p_W.y(), 0));
  discrete.addForceToBodyPoint(state, b, station, Vec3(F_W.x(), F_W.y(), 0));
}

Eigen::MatrixXd SimbodyGait::mass_matrix() {
  system.realize(state, Stage::Position);
  Matrix Ms;
  matter.calcM(state, Ms);
  Eigen::MatrixXd out(g::kNumCoords, g::kNumCoords);
  for (int i = 0; i < g::kNumCoords; ++i)
    for (int j = 0; j < g::kNumCoords; ++j) out(i, j) = Ms(uidx[static_cast<std::size_t>(i)], uidx[static_cast<std::size_t>(j)]);
  return out;
}

Eigen::VectorXd SimbodyGait::free_accelerations() {
  system.realize(state, Stage::Acceleration);
  const Vector& udot = state.getUDot();
  Eigen::VectorXd out(g::kNumCoords);
  for (int i = 0; i < g::kNumCoords; ++i) out(i) = udot[uidx[static_cast<std::size_t>(i)]];
  return out;
}

Eigen::VectorXd SimbodyGait::residual(const Eigen::Ref<const Eigen::VectorXd>& udot) {
  system.realize(state, Stage::Dynamics);
  // Everything the force elements apply (gravity + DiscreteForces), as Simbody collected it.
  const Vector& fm = system.getMobilityForces(state, Stage::Dynamics);
  const Vector_<SpatialVec>& fb = system.getRigidBodyForces(state, Stage::Dynamics);
  for (int i = 0; i < g::kNumCoords; ++i) tmp_u_[uidx[static_cast<std::size_t>(i)]] = udot(i);
  matter.calcResidualForceIgnoringConstraints(state, fm, fb, tmp_u_, tmp_r_);
  Eigen::VectorXd out(g::kNumCoords);
  for (int i = 0; i < g::kNumCoords; ++i) out(i) = tmp_r_[uidx[static_cast<std::size_t>(i)]];
  return out;
}

Eigen::VectorXd SimbodyGait::split_accelerations(const std::vector<bool>& driven,
                                                 const Eigen::Ref<const Eigen::VectorXd>& qdd_d) {
  Eigen::VectorXd udot = Eigen::VectorXd::Zero(g::kNumCoords);
  std::vector<int> fr;
  for (int i = 0; i < g::kNumCoords; ++i) {
    if (driven[static_cast<std::size_t>(i)]) udot(i) = qdd_d(i);
    else fr.push_back(i);
  }
  const Eigen::VectorXd r = residual(udot);
  const Eigen::MatrixXd Ms = mass_matrix();
  const int nf = static_cast<int>(fr.size());
  Eigen::MatrixXd Mff(nf, nf);
  Eigen::VectorXd b(nf);
  for (int a = 0; a < nf; ++a) {
    b(a) = -r(fr[static_cast<std::size_t>(a)]);
    for (int c = 0; c < nf; ++c) Mff(a, c) = Ms(fr[static_cast<std::size_t>(a)], fr[static_cast<std::size_t>(c)]);
  }
  const Eigen::VectorXd x = Mff.ldlt().solve(b);
  for (int a = 0; a < nf; ++a) udot(fr[static_cast<std::size_t>(a)]) = x(a);
  return udot;
}

}  // namespace gaitid::simbody_ref
