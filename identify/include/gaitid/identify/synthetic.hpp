#pragma once
/// \file synthetic.hpp
/// gaitid's own gait pattern and synthetic trials with a known truth. The pattern is a
/// least-squares fit of four Fourier harmonics per joint to normative sagittal knot values
/// (gait phase 0 = right heel strike); the pelvis path keeps the right foot's lowest sphere on the
/// belt; the ankle moment is a normative plantarflexor profile. None of it comes from measured files.
#include <random>

#include "gaitid/identify/forward_model.hpp"
#include "gaitid/identify/parameter_registry.hpp"
#include "gaitid/identify/parameters.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/trial.hpp"

namespace gaitid::identify {

struct GaitPatternSpec {
  double period = 1.1;            ///< stride time (s)
  double stance_fraction = 0.62;  ///< right toe off in the stride
  double belt_speed = -1.1;       ///< m/s (treadmill belt runs backwards)
  double mass = 72.6, height = 1.80;
  double rate = 100.0;            ///< samples per second
  double peak_moment_per_kg = 1.5;  ///< peak plantarflexor moment (N m/kg)
  double load_fraction = 1.0;     ///< peak vertical load on the stance foot / body weight used to place the pelvis
  core::ContactParams heel, forefoot;  ///< contact stiffnesses used to place the pelvis (penetration for the load)
  /// Dynamically consistent pattern for the source's split (pelvis free). false: the pattern above
  /// (driven-pelvis use). true: the stance foot rolls heel -> flat -> metatarsal head on the belt;
  /// the hip follows a linear inverted pendulum whose centre of pressure is corrected by inverse
  /// dynamics until the floor wrench that the pelvis rows need has its centre of pressure on the
  /// designed heel-to-toe path; the stance leg by inverse kinematics (knee from the normative
  /// leg length), the swing knee flexed further where its foot would come closer to the floor than
  /// `swing_clearance`; the stance ankle moment is the inverse-dynamics moment of that motion with
  /// that floor wrench, and the foot sits as deep as its spheres need to carry the vertical force.
  bool consistent = false;
  double swing_clearance = 0.015;  ///< m, consistent pattern only
};

/// The model of gaitid's synthetic orthosis and barefoot datasets (configs/orthosis.yaml): the
/// pelvis driven, the stance ankle and its toes free, the source's contact law with heel
/// cN 1e6 / e 0.4 and forefoot cN 2e6 / e 0.2, metatarsal spring 300 N m/rad, no AFO.
ModelOptions synthetic_reference_model();

/// Kinematics, moment and belt of one stride, right stance window [0, stance_fraction * period].
/// The stance ankle holds the pattern's angle (to be replaced by a simulation's).
Trial make_gait_pattern(const GaitPatternSpec& spec);

/// gaitid's gait pattern for `truth`'s contact: 60 % of the body weight on the stance foot, the pelvis
/// placed with truth's heel and forefoot contact (the synthetic trials of the tests and studies).
Trial gait_pattern_for(const ModelOptions& truth);

/// The hidden-effect protocol of the diagnosis, one definition for its tests (tests/identify/test_diagnose*.cpp)
/// and studies (gaitid_detection_limits, gaitid_lr_calibration), as configs/diagnose_orthosis.yaml fits:
/// the truth is the synthetic reference model with the AFO worn, k = 50, alpha = 0.85, integrated at
/// 1e-6 / 1e-5 (the diagnosis compares RMSEs a few thousandths of a degree apart), with `e` on at
/// `magnitude` (user units; without `e`: a null trial). Noise 0.3 deg on gait_pattern_for(truth).
ModelOptions hidden_effect_truth();
ModelOptions hidden_effect_truth(const Extension& e, double magnitude);
/// The model such a trial is fitted with: the AFO worn, integrated as the truth, trimmed 0.03 s before
/// toe off, the initial state from the last 0.05 s of swing.
ModelOptions hidden_effect_fit_model();
/// The baseline's parameters: afo.k (log) in [1, 300] and alpha in [0.4, 1.2], and with `initial_offsets`
/// the stance ankle's initial angle and rate offsets from the swing window as nuisances. With the
/// initial state taken from the noisy last 50 ms of swing and not refitted, 3 of 20 null trials named
/// an effect (heel_drop 2, heel_pad_exponent 1) that absorbed that error; with the offsets fitted, 0 of 20
/// (gaitid_detection_limits --null --seeds 20 --seed0 2000).
std::vector<ParameterSpec> hidden_effect_baseline(bool initial_offsets = true);
/// The same over `strides` strides with each stride's own offsets (initial.ankle@j, initial.ankle_velocity@j):
/// the nuisances of strides whose heel-strike states err independently.
std::vector<ParameterSpec> hidden_effect_baseline_per_stride(int strides);
/// The baseline's search: 4 LHS starts, 120 evaluations, polishes by `local` (Levenberg-Marquardt:
/// BOBYQA's stalled in other basins of (k, alpha) on some of these trials) of at most 60, seeded.
SearchOptions hidden_effect_search(unsigned seed, int threads = 2, const std::string& local = "lm");

/// Noise seed of stride j of a multi-stride synthetic trial (stride 0 keeps `seed`): gaitid simulate
/// and gaitid_coverage draw the same noise for the same seed.
inline unsigned stride_seed(unsigned seed, std::size_t j) { return seed + static_cast<unsigned>(100000 * j); }

/// Simulate `pattern` with `truth` and replace the stance ankle angle (and metatarsal angle) inside
/// the window by the simulated one plus Gaussian noise (deg, seeded): white, or with `noise_lag1` in
/// (0, 1) an AR(1) series e_i = rho e_{i-1} + sqrt(1 - rho^2) w_i of the same standard deviation (the
/// correlated model error of a real trial's residual; lag-1 autocorrelation 0.87-0.94 on Moore 2015 and
/// subject01). Throws std::runtime_error when the truth simulation fails. The result is labelled
/// synthetic with its provenance.
Trial synthesize_trial(const Trial& pattern, const ModelOptions& truth, double noise_deg, unsigned seed,
                       const std::string& provenance, double noise_lag1 = 0.0);

/// The noise-free base of a synthetic trial built from a MEASURED (barefoot) trial (the source's
/// recipe, thesis 4.4.2: its driven kinematics and measured ankle moment, the stance ankle and toes
/// replaced by the truth's simulation). Done naively the fit's initial state would not be the truth's:
/// the window starts between samples, and the spline's slope at the start mixes measured samples
/// before it with simulated ones after it. So the window start moves onto the next sample and the
/// truth simulation is repeated `passes` times from its own output until it reproduces itself
/// (subject01: 0.07, 0.03, 0.015, 0.007 deg after 1-4 passes). Fit such a trial with
/// output_dt = its sampling interval: at 0.01 s between 60 Hz samples the spline alone leaves 0.24 deg.
/// Throws std::runtime_error when the window has no sample or a truth simulation fails.
struct MeasuredTruthBase {
  Trial trial;                ///< noise-free, stance window starting on a sample; add noise with synthesize_trial
  double self_rmse_deg = 0.0;  ///< RMSE of the truth simulated on `trial` against its own ankle (the fit's floor besides noise)
};
MeasuredTruthBase measured_truth_base(const Trial& measured, const ModelOptions& truth, int passes = 6);

}  // namespace gaitid::identify
