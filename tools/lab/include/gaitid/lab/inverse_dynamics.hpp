#pragma once
/// \file inverse_dynamics.hpp
/// Planar inverse dynamics of the whole gait model from a trial's kinematics and measured ground
/// reaction forces: q, qd, qdd from smoothing splines of the trial's coordinates, the GRF of each foot
/// applied as a spatial force, core's recursive Newton-Euler (core::inverse_dynamics) for the
/// generalized forces. The joint moment of a leg joint is what the joint must supply to move the
/// bodies distal to it, so a leg's moments depend only on that leg's and the pelvis's kinematics and
/// on that foot's GRF (the "bottom-up" analysis of a lab); the pelvis entries are the residual forces
/// that the measurements leave unbalanced.
#include <map>
#include <string>
#include <vector>

#include "gaitid/core/model.hpp"
#include "gaitid/identify/trial.hpp"

namespace gaitid::lab {

struct InverseDynamicsOptions {
  /// Smoothing-spline cutoff for the coordinates (Hz; see smoothing.hpp); <= 0: interpolating spline.
  double cutoff_hz = 6.0;
  /// The same for the GRF (force and moment about the world origin); <= 0: used as measured.
  double grf_cutoff_hz = 6.0;
  /// Vertical force (N) below which a foot is unloaded: its GRF is set to zero before smoothing.
  double load_threshold = 20.0;
};

struct InverseDynamicsResult {
  std::vector<double> time;
  /// The kinematics used, by model coordinate name (rad, m; per s, per s^2), time.size() each.
  std::map<std::string, std::vector<double>> q, qd, qdd;
  /// Generalized force of each coordinate (N m for revolute, N for the pelvis translations): the net
  /// moment that the parent applies to the child across the joint, counter-clockwise + (so the ankle
  /// is + dorsiflexing, the knee + extending, the hip + flexing; the model's sign conventions).
  /// NaN where a coordinate is NaN after smoothing (outside its first..last finite sample), or, without
  /// GRF smoothing, where a loaded foot's COP is NaN (the smoothing spline bridges such samples).
  std::map<std::string, std::vector<double>> tau;
  /// GRF applied per side ("r", "l"): world force (N) and its moment about the world origin (N m),
  /// after thresholding and smoothing.
  std::map<std::string, std::vector<double>> grf_fx, grf_fy, grf_mz;
  /// Per time and side: the GRF went to the toes body (COP ahead of the metatarsal joint), else the foot.
  std::map<std::string, std::vector<bool>> grf_on_toes;
  /// Model coordinates the trial does not have: held at zero (their moments are still computed).
  std::vector<std::string> held_at_zero;
};

/// Inverse dynamics over the trial's whole time base. A side's GRF is applied when the trial has
/// grf_y for it; that side then also needs grf_x and cop_x (cop_y optional, default the floor).
/// Throws std::invalid_argument naming the field for missing GRF parts, wrong lengths, too few samples,
/// or a coordinate name the model lacks. Does not need the trial's ankle moments or stance window.
InverseDynamicsResult inverse_dynamics(const core::Model& model, const identify::Trial& trial,
                                       const InverseDynamicsOptions& options = {});

/// Root-mean-square difference and Pearson correlation of two series over the samples where both are
/// finite (and, when given, t0 <= time <= t1).
struct Agreement {
  double rmse = 0.0, correlation = 0.0;
  double mean_a = 0.0, mean_b = 0.0;
  std::size_t samples = 0;
};
Agreement agreement(const std::vector<double>& a, const std::vector<double>& b);
Agreement agreement(const std::vector<double>& time, const std::vector<double>& a, const std::vector<double>& b,
                    double t0, double t1);

}  // namespace gaitid::lab
