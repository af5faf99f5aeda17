// Inverse dynamics of the planar model from a trial: (a) statics by hand, (b) the motion of a forward
// simulation (CRBA + solve, independent of the RNEA) gives back its applied torques and GRF, and
// (c) the public lab trials against the labs' own inverse dynamics (gatk_2d/refresults.mat,
// OpenSim's subject01_walk_ID.sto).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/gait_model.hpp"
#include "gaitid/core/kinematics.hpp"
#include "gaitid/lab/inverse_dynamics.hpp"
#include "gaitid/lab/markers.hpp"
#include "gaitid/io/data_dir.hpp"
#include "gaitid/test/data.hpp"
#include "gaitid/lab/lab_compare.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using namespace gaitid::lab;

namespace {

Trial constant_trial(const std::map<std::string, double>& q, double fx, double fy, double cop) {
  Trial t;
  t.name = "static";
  for (int i = 0; i < 31; ++i) t.time.push_back(0.01 * i);
  for (const auto& [k, v] : q) t.coordinates[k].assign(t.time.size(), v);
  t.grf_x["r"].assign(t.time.size(), fx);
  t.grf_y["r"].assign(t.time.size(), fy);
  t.cop_x["r"].assign(t.time.size(), cop);
  return t;
}

}  // namespace

TEST(InverseDynamics, StaticPosesByHand) {
  const core::Anthropometry a = anthropometry_from_height(70.0, 1.75);
  const core::Model model = core::build_gait_model(a, core::ContactParams{}, core::ContactParams{});
  const double g = 9.81, M = a.mass;
  const double Lt = a.thigh_length, Ls = a.shank_length;
  const auto& f = a.foot_r;
  const double m_t = a.thigh.mass * M, m_s = a.shank.mass * M, m_f = a.foot.mass * M, m_o = a.toes.mass * M;
  // Thigh flexed by h, knee flexed by -h: the shank hangs vertically, the foot is level.
  const double h = 0.3, x0 = 0.4, y0 = 0.95;
  const double xk = x0 + Lt * std::sin(h), yk = y0 - Lt * std::cos(h);
  const double xa = xk, ya = yk - Ls;
  const double met_x = xa + f.metatarsal.x();                       // metatarsal joint (above the head)
  const double x_foot = xa + a.foot.com * f.metatarsal.x();         // foot CoM: halfway to the joint
  const double x_toes = met_x + a.toes.com * f.toe_length;
  const double x_thigh = x0 + a.thigh.com * Lt * std::sin(h), x_shank = xk;
  const double Fx = 60.0, Fy = 650.0, cop = xa + 0.07;  // COP behind the metatarsal joint, on y = 0
  const Trial tr = constant_trial({{"pelvis_tx", x0}, {"pelvis_ty", y0}, {"hip_r", h}, {"knee_r", -h}}, Fx, Fy, cop);
  InverseDynamicsOptions opt;
  const InverseDynamicsResult r = inverse_dynamics(model, tr, opt);
  // tau_j = -(sum of external moments about joint j on the bodies distal to it):
  // GRF (p - j) x F = (px - jx) Fy - (py - jy) Fx, gravity -(cx - jx) m g.
  auto grf_moment = [&](double jx, double jy) { return (cop - jx) * Fy - (0.0 - jy) * Fx; };
  const double ankle = -grf_moment(xa, ya) + g * (m_f * (x_foot - xa) + m_o * (x_toes - xa));
  const double knee = -grf_moment(xk, yk) + g * (m_s * (x_shank - xk) + m_f * (x_foot - xk) + m_o * (x_toes - xk));
  const double hip = -grf_moment(x0, y0) +
                     g * (m_t * (x_thigh - x0) + m_s * (x_shank - x0) + m_f * (x_foot - x0) + m_o * (x_toes - x0));
  const double mtp = g * m_o * (x_toes - met_x);
  for (std::size_t i : {0u, 15u, 30u}) {
    EXPECT_NEAR(r.tau.at("ankle_r")[i], ankle, 1e-8 * std::abs(ankle));
    EXPECT_NEAR(r.tau.at("knee_r")[i], knee, 1e-8 * std::abs(knee));
    EXPECT_NEAR(r.tau.at("hip_r")[i], hip, 1e-8 * std::abs(hip));
    EXPECT_NEAR(r.tau.at("mtp_r")[i], mtp, 1e-9);
    EXPECT_FALSE(r.grf_on_toes.at("r")[i]);
  }
  // Sanity of the signs: a force ahead of the ankle needs a plantarflexor (negative) moment.
  EXPECT_LT(ankle, -30.0);
  // The pelvis residual: the whole body's weight less the GRF.
  EXPECT_NEAR(r.tau.at("pelvis_ty")[10], model.total_mass() * g - Fy, 1e-8 * M * g);
  EXPECT_NEAR(r.tau.at("pelvis_tx")[10], -Fx, 1e-8);
  // Held coordinates are reported.
  EXPECT_NE(std::find(r.held_at_zero.begin(), r.held_at_zero.end(), "ankle_l"), r.held_at_zero.end());

  // COP ahead of the metatarsal joint: the force goes to the toes, the metatarsal joint carries it.
  const double cop2 = met_x + 0.03;
  const Trial tr2 = constant_trial({{"pelvis_tx", x0}, {"pelvis_ty", y0}, {"hip_r", h}, {"knee_r", -h}}, 0.0, Fy, cop2);
  const InverseDynamicsResult r2 = inverse_dynamics(model, tr2, opt);
  EXPECT_TRUE(r2.grf_on_toes.at("r")[5]);
  EXPECT_NEAR(r2.tau.at("mtp_r")[5], -(cop2 - met_x) * Fy + mtp, 1e-8 * Fy);

  // An unloaded foot (below the threshold) carries nothing.
  const Trial tr3 = constant_trial({{"pelvis_ty", y0}}, 5.0, 15.0, std::nan(""));
  const InverseDynamicsResult r3 = inverse_dynamics(model, tr3, opt);
  EXPECT_NEAR(r3.tau.at("pelvis_ty")[3], model.total_mass() * g, 1e-8 * M * g);
}

TEST(InverseDynamics, ForwardSimulationMotionGivesBackItsTorques) {
  // Pelvis held still (driven), every other joint free under known torques, and a known force on
  // the right foot through a moving point on the floor line. Forward dynamics (mass matrix + solve)
  // by RK4; inverse dynamics (RNEA) on 1 kHz samples of the motion must return the torques.
  const core::Anthropometry a = anthropometry_from_height(70.0, 1.75);
  const core::Model model = core::build_gait_model(a, core::ContactParams{}, core::ContactParams{});
  core::Workspace ws(model);
  const int n = model.nq();
  std::vector<bool> driven(n, false);
  driven[0] = driven[1] = driven[2] = true;
  // Joint torques: PD control towards sinusoids (any function of time and state will do; the
  // control keeps the light distal segments from spinning).
  const double k[4] = {300.0, 200.0, 30.0, 3.0};  // hip, knee, ankle, mtp (lumbar: 500)
  auto torques = [&](double t, const Eigen::VectorXd& x, const Eigen::VectorXd& xd, Eigen::VectorXd& tau) {
    tau.setZero();
    for (int j = 3; j < n; ++j) {
      const double kj = j == 3 ? 500.0 : k[(j - 4) % 4];
      const double ref = 0.25 * std::sin((3.0 + j) * t + 0.3 * j) - (j % 4 == 1 ? 0.2 : 0.0);
      tau(j) = kj * (ref - x(j)) - 0.05 * kj * xd(j);
    }
  };
  auto grf = [&](double t, const core::Workspace& w, core::Vec2& F, double& px) {
    F = core::Vec2(4.0 * std::sin(4.0 * t), 30.0 + 10.0 * std::cos(5.0 * t));
    px = w.p_WB[static_cast<std::size_t>(model.body("foot_r"))].x() - 0.03;  // behind the ankle: on the foot
  };
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), qd = Eigen::VectorXd::Zero(n), tau(n);
  q(1) = 0.93;  // the right foot just above the floor line the force acts through
  q(model.coordinate("knee_r")) = -0.2;
  q(model.coordinate("knee_l")) = -0.4;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  auto accel = [&](double t, const Eigen::VectorXd& x, const Eigen::VectorXd& xd, Eigen::VectorXd& xdd) {
    core::forward_kinematics(model, ws, x, xd);
    core::clear_external_forces(ws);
    core::Vec2 F;
    double px;
    grf(t, ws, F, px);
    core::add_point_force(ws, model.body("foot_r"), core::Vec2(px, 0.0), F);
    torques(t, x, xd, tau);
    EXPECT_TRUE(core::forward_dynamics(model, ws, tau, driven, zero));
    xdd = ws.qdd;
  };
  Trial tr;
  tr.name = "fd";
  std::vector<Eigen::VectorXd> tau_log;
  const double dt = 2e-4;
  Eigen::VectorXd k1v(n), k2v(n), k3v(n), k4v(n), a1(n), a2(n), a3(n), a4(n);
  for (int step = 0; step <= 2500; ++step) {
    const double t = step * dt;
    if (step % 5 == 0) {
      tr.time.push_back(t);
      for (int j = 0; j < n; ++j) tr.coordinates[model.bodies[j].coordinate].push_back(q(j));
      core::forward_kinematics(model, ws, q, qd);
      core::Vec2 F;
      double px;
      grf(t, ws, F, px);
      tr.grf_x["r"].push_back(F.x());
      tr.grf_y["r"].push_back(F.y());
      tr.cop_x["r"].push_back(px);
      torques(t, q, qd, tau);
      tau_log.push_back(tau);
    }
    accel(t, q, qd, a1);
    const Eigen::VectorXd q2 = q + 0.5 * dt * qd, qd2 = qd + 0.5 * dt * a1;
    accel(t + 0.5 * dt, q2, qd2, a2);
    const Eigen::VectorXd q3 = q + 0.5 * dt * qd2, qd3 = qd + 0.5 * dt * a2;
    accel(t + 0.5 * dt, q3, qd3, a3);
    const Eigen::VectorXd q4 = q + dt * qd3, qd4 = qd + dt * a3;
    accel(t + dt, q4, qd4, a4);
    q += dt / 6.0 * (qd + 2 * qd2 + 2 * qd3 + qd4);
    qd += dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
  }
  InverseDynamicsOptions opt;
  opt.cutoff_hz = 0.0;      // interpolating splines: the samples are exact
  opt.grf_cutoff_hz = 0.0;
  opt.load_threshold = 1.0;  // the test's force (20-40 N) is always "loaded"
  const InverseDynamicsResult r = inverse_dynamics(model, tr, opt);
  double motion = 0.0;
  for (int j = 3; j < n; ++j) {
    const auto& v = tr.coordinates.at(model.bodies[j].coordinate);
    motion = std::max(motion, std::abs(v.back() - v.front()));
  }
  EXPECT_GT(motion, 0.15);  // the joints really moved
  for (int j = 3; j < n; ++j) {
    const std::string& name = model.bodies[j].coordinate;
    double err = 0.0, peak = 0.0;
    for (std::size_t i = 20; i + 20 < tr.time.size(); ++i) {  // the splines' end conditions aside
      err = std::max(err, std::abs(r.tau.at(name)[i] - tau_log[i](j)));
      peak = std::max(peak, std::abs(tau_log[i](j)));
      ASSERT_FALSE(r.grf_on_toes.at("r")[i]);
    }
    std::cout << name << ": max |ID - applied| " << err << " N m of peak " << peak << " N m\n";
    EXPECT_LT(err, 5e-4 * peak + 1e-3) << name << " (peak " << peak << " N m)";
  }
}

TEST(InverseDynamics, BadTrialsNameTheField) {
  const core::Model model = core::build_gait_model(core::Anthropometry{}, core::ContactParams{}, core::ContactParams{});
  Trial t = constant_trial({{"hip_r", 0.1}}, 0, 500, 0.1);
  t.grf_x.clear();
  try {
    inverse_dynamics(model, t);
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("grf_x.r is missing"), std::string::npos) << e.what();
  }
  t = constant_trial({{"hip_r", 0.1}}, 0, 500, 0.1);
  t.cop_x["r"].pop_back();
  EXPECT_THROW(inverse_dynamics(model, t), std::invalid_argument);
  t = constant_trial({{"hip_flexion_r", 0.1}}, 0, 500, 0.1);
  EXPECT_THROW(inverse_dynamics(model, t), std::invalid_argument);  // not a model coordinate
  t.cop_x["r"].push_back(0);
  EXPECT_THROW(t.validate(), std::invalid_argument);  // Trial::validate checks the new fields' lengths
}

TEST(InverseDynamics, Gatk2dAgainstTheToolkitsOwn) {
  GAITID_REQUIRE_DATA_DIR(dir, "gatk_2d");
  const lab::Gatk2dResult g = lab::compare_gatk2d(dir);
  for (const auto& c : g.moments) std::cout << lab::format_comparison(c);
  // Measured (right stance, N m/kg): hip RMSE 0.065 r 0.961, knee 0.027 r 0.995, ankle 0.027 r 0.9993;
  // the hip is the least certain because gaitid's rigid thigh places the knee a few mm off the
  // epicondyle marker that the toolkit uses. A sign error makes r negative, forgetting the per-kg
  // normalisation makes the RMSE ~67 times larger.
  const lab::Comparison& s = g.moments[1];
  EXPECT_LT(s.row("hip").a.rmse, 0.10);
  EXPECT_GT(s.row("hip").a.correlation, 0.90);
  EXPECT_LT(s.row("knee").a.rmse, 0.05);
  EXPECT_GT(s.row("knee").a.correlation, 0.98);
  EXPECT_LT(s.row("ankle").a.rmse, 0.05);
  EXPECT_GT(s.row("ankle").a.correlation, 0.995);
  EXPECT_GT(s.row("ankle").ref_peak, 1.0);  // a real push-off moment, N m/kg
  for (const auto& r : s.rows) EXPECT_GT(r.a.samples, 140u);
}

TEST(InverseDynamics, Subject01AgainstOpenSim) {
  GAITID_REQUIRE_DATA_DIR(dir, "opensim_subject01");
  const lab::Subject01Result s = lab::compare_subject01(dir);
  std::cout << lab::format_comparison(s.moments);
  EXPECT_NEAR(s.stance_start, 0.618, 0.01);
  EXPECT_NEAR(s.stance_end, 1.410, 0.01);
  EXPECT_NEAR(s.osim_mass, 72.6, 0.05);  // the README's figure, summed from the .osim
  // Measured (N m/kg): hip RMSE 0.039 r 0.998, knee 0.051 r 0.999, ankle 0.014 r 0.9999.
  EXPECT_LT(s.moments.row("hip").a.rmse, 0.08);
  EXPECT_LT(s.moments.row("knee").a.rmse, 0.10);
  EXPECT_LT(s.moments.row("ankle").a.rmse, 0.04);
  for (const auto& r : s.moments.rows) {
    EXPECT_GT(r.a.correlation, 0.98) << r.joint;
    EXPECT_GT(r.a.samples, 40u) << r.joint;
  }
  EXPECT_GT(s.moments.row("ankle").a.correlation, 0.995);
  EXPECT_GT(s.moments.row("ankle").ref_peak, 1.5);  // README: minimum about -130 N m on the right
}
