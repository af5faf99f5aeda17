#pragma once
#include <array>
/// \file forward_model.hpp
/// The stance simulation of a trial as a function of named parameters: the source's split by
/// default (pelvis, stance ankle and both metatarsal joints free; the rest driven by the measured
/// angles; measured ankle moment x alpha plus the AFO spring on the stance ankle).
#include <memory>
#include <string>
#include <vector>

#include "gaitid/core/simulate.hpp"
#include "gaitid/identify/trial.hpp"

namespace gaitid::identify {

/// Everything that defines the model of one fit besides the trial. Fit parameters map onto fields
/// through the table of parameter_registry.hpp.
struct ModelOptions {
  /// Free coordinates; the side letter of stance-leg names may be written as "*" (e.g. "ankle_*").
  std::vector<std::string> free_coordinates{"pelvis_tx", "pelvis_ty", "pelvis_rot", "ankle_*", "mtp_r", "mtp_l"};
  core::ContactParams heel, forefoot;   ///< forefoot = metatarsal and toe-tip spheres (shared, as in the source)
  double metatarsal_k = 22.5;           ///< N m/rad
  double metatarsal_c = 0.0;            ///< N m s/rad (extension metatarsal_damping)
  bool afo = false;                     ///< AFO spring on the stance ankle
  double afo_k = 0.0;                   ///< N m/rad (dorsiflexion side when bilinear)
  double afo_k_pf = -1.0;               ///< N m/rad in plantarflexion; < 0 = same as afo_k (extension afo_bilinear)
  double afo_c = 0.0;                   ///< N m s/rad (extension afo_damping)
  double afo_theta0 = 0.0;              ///< rad (extension afo_neutral_angle)
  double alpha = 1.0;                   ///< scale of the measured ankle moment
  double moment_delay = 0.0;            ///< s: the moment applied at t is the measured one at t - delay
  double ground_offset = 0.0;           ///< m: floor height relative to the assumed one
  /// s: a first-order lag of the applied moment standing for activation dynamics (extension
  /// activation_lag): tau dM_a/dt = alpha M(t - moment_delay) - M_a, M_a(t0) = alpha M(t0 - moment_delay)
  /// at the simulation's start t0; solved exactly on the measured moment's spline pieces once per
  /// simulation (core::FirstOrderLag), not as a state. 0 = no lag.
  double activation_tau = 0.0;
  /// The heel spheres' normal force exponent n with their force at heel_pad_depth kept (extension
  /// heel_pad_exponent): the law's c_N delta^n_heel becomes c_N d_ref^(n_heel - n) delta^n, so that
  /// contact.heel.cN keeps its unit (N/m^n_heel, n_heel = contact.heel.n) and, near d_ref, its meaning:
  /// the exponent changes the shape of the force-penetration curve, not the force where the heel works.
  /// 0 = contact.heel.n as given.
  double heel_pad_n = 0.0;
  /// m: that reference penetration d_ref (config model.contact.heel.pad_depth; not a fit parameter). 3 mm:
  /// the synthetic orthosis trial's heel works at 2.1 mm on average while loaded, 4.6 mm at most (745 N);
  /// where the baseline fits contact.heel.cN the refit absorbs any other choice.
  double heel_pad_depth = 0.003;
  /// m: the stance foot's heel sphere lowered relative to the metatarsal and toe spheres (extension
  /// heel_drop): a shoe's heel-to-forefoot drop. A uniform sole under the whole stance foot moves every
  /// sphere's lowest point as a higher floor does (ground_offset) and is not told apart from it.
  double foot_heel_drop = 0.0;
  bool midfoot = false;                 ///< a fourth sphere under the midfoot (extension midfoot_contact; midfoot.* put it on)
  double midfoot_cN = 1e6;              ///< N/m^n
  double midfoot_radius = 0.015;        ///< m
  /// Offsets (m) to the stance foot's geometry taken from the trial (parameters `foot.heel.dx`,
  /// `foot.metatarsal.dx`: + forward along the sole; `foot.toe.dlength`: + longer toes). Where the
  /// foot comes from anthropometric ratios rather than markers, its spheres are a few centimetres
  /// uncertain, and the heel and forefoot rockers set the ankle angle in loading response and push-off.
  /// The metatarsal joint moves with the metatarsal sphere.
  double foot_heel_dx = 0.0;
  double foot_metatarsal_dx = 0.0;
  double foot_toe_dlength = 0.0;
  /// Changes (m) to the thigh and shank lengths of both legs taken from the trial (parameters
  /// `segment.thigh.dlength`, `segment.shank.dlength`), for trials whose segments come from ratios of
  /// the height (Moore 2015): with the pelvis translations free, the chain from the stance foot to the
  /// pelvis sets where the body is, and its lengths set that chain.
  double thigh_dlength = 0.0;
  double shank_dlength = 0.0;
  /// Smooth corrections (rad) to driven coordinates over the simulated window, per coordinate index
  /// (core::gait): q(t) + c0 + c1 sin(pi s) + c2 sin(2 pi s), s = (t - t_first) / (t_last - t_first) of the
  /// compared samples (parameters `kinematics.<coordinate>.c0|c1|c2`). For trials whose driven angles miss
  /// a segment's motion (Moore 2015 gives no pelvis tilt: the hips' angles are against a pelvis held at a
  /// constant tilt), as the NMSM Pipeline's ground-contact personalisation adjusts the kinematics. Both
  /// sine terms vanish at the window's ends, so the heel-strike state changes only by c0.
  std::array<std::array<double, 3>, 12> kinematic_correction{};
  double output_dt = 0.01;              ///< s between compared samples (the source: 0.01)
  core::IntegratorOptions integrator;
  double smoothing_deg = 0.0;           ///< RMS of the smoothing spline fitted to measured angles (deg); 0 = interpolate
  /// Initial angle and velocity of each free coordinate: a least-squares quadratic through the
  /// measured samples in [start - initial_window, start] (s): the end of swing, before the heel-strike
  /// impact that the simulation computes itself; 0 = the interpolating spline, whose slope at the
  /// window start mixes swing and stance samples.
  double initial_window = 0.0;
  /// Added to the stance ankle's initial angle (rad) and angular velocity (rad/s) taken from the
  /// measured samples (parameters `initial.ankle`, `initial.ankle_velocity`). The measured state at
  /// heel strike carries the measurement noise of one or a few samples, and the whole stance
  /// depends on it; fitted as nuisance parameters, they keep that noise out of the physical ones.
  double initial_ankle_offset = 0.0;
  double initial_ankle_velocity_offset = 0.0;
  /// Simulate and compare up to this long before the trial's toe off (s). At toe off the stance
  /// foot carries next to nothing: a simulated foot that unloads one sample early is spun by the
  /// measured moment, which puts cliffs into the cost. 0 = up to toe off (the source).
  double end_trim = 0.0;
  /// How the other (swing-side) foot acts on the body. "contact": its three spheres against the floor,
  /// like the stance foot's. "measured": its spheres are removed and the trial's measured ground
  /// reaction force of that foot (grf_x, grf_y) is applied to the pelvis translations as generalized
  /// forces. With the pelvis translations free, the stance foot then carries what the body's
  /// dynamics ask of it minus what the other foot was measured to carry, so that in double support the
  /// load shares are not set by millimetres of kinematic-chain error between the two legs. The point
  /// of application does not matter while the pelvis rotation and the other leg are driven (the
  /// Jacobian of any point's position on the pelvis translations is the identity).
  std::string other_foot = "contact";
  /// Initial height of a free pelvis_ty. "measured": the trial's value at the stance start. "stance_contact":
  /// shifted so that the stance foot's lowest sphere just touches the floor at the stance start (heel
  /// strike is the contact onset; a measured height a few millimetres off would drop the body onto the
  /// foot, or start it in the floor). Ignored when pelvis_ty is driven.
  std::string initial_height = "measured";
};

class ParameterBinding;  // parameter_registry.hpp

/// Set a named parameter in the options (its parameter_registry row: the field, and the switch it turns
/// on). Throws std::invalid_argument for an unknown name.
void apply_parameter(ModelOptions& options, const std::string& name, double value);
/// Read a named parameter from the options (for reports: the value a fixed parameter has).
double get_parameter(const ModelOptions& options, const std::string& name);

/// What a contact sphere does at an output time.
enum class SphereContact {
  Free,   ///< off the floor (no normal force)
  Stick,  ///< on the floor inside the friction cone: stick-slip's elastic stick, or regularized friction
          ///< creeping below its transition velocity v_t
  Slide,  ///< sliding: stick-slip's Coulomb branch, or regularized friction at or above v_t
};
const char* to_string(SphereContact c);

struct StanceSimulation {
  core::SimStatus status = core::SimStatus::BadInput;
  std::string message;
  std::vector<double> t;           ///< output times reached
  std::vector<double> ankle;       ///< simulated stance ankle angle (rad)
  std::vector<double> mtp;         ///< simulated stance metatarsal angle (rad)
  std::vector<double> grf_y;       ///< vertical contact force on the stance foot (N)
  std::vector<double> grf_x;       ///< fore-aft (+x) contact force on the stance foot (N)
  std::vector<double> cop_x;       ///< centre of pressure of the stance foot along x (m, world); NaN where unloaded
  std::vector<double> pelvis_ty;   ///< simulated pelvis height (m)
  std::vector<double> pelvis_tx;   ///< simulated pelvis position along x (m)
  std::vector<double> applied_moment;  ///< alpha * measured moment at the stance ankle (N m)
  std::vector<double> afo_moment;  ///< AFO spring-damper moment (N m)
  std::vector<double> ankle_velocity;  ///< rad/s
  /// Stance-foot contact spheres (heel, metatarsal, toe, then midfoot when on): names and, per sphere
  /// and output time, the normal force (N) and the contact point's tangential velocity relative to the belt (m/s).
  std::vector<std::string> sphere_names;
  std::vector<std::vector<double>> sphere_fn, sphere_slip;
  std::vector<std::vector<double>> sphere_depth;  ///< per sphere and output time: penetration (m), <= 0 out of contact
  std::vector<double> sphere_radius;              ///< m
  /// Per sphere and output time: free, stick or slide (stick-slip: the integrator's discrete state from
  /// its contact events; regularized: |slip velocity| against the sphere's v_t).
  std::vector<std::vector<SphereContact>> sphere_contact;
  double toe_off = -1.0;           ///< s: when the stance foot's force last fell below 20 N; -1 if never
  core::SimulationStats stats;
  bool ok() const { return status == core::SimStatus::Success; }
};

/// Builds the driven time functions once; `simulate` is const and safe to call from many threads.
/// Derivatives of a stance simulation's fitted outputs along some directions in the options (see
/// StanceModel::simulate_sensitivities), at the output times the simulation reached.
struct StanceDerivatives {
  std::vector<std::vector<double>> ankle, grf_y, grf_x;  ///< per direction: rad, N per unit of the direction
};

class StanceModel {
 public:
  StanceModel(const Trial& trial, ModelOptions base);
  /// Simulate with the named parameters set on a copy of the base options.
  StanceSimulation simulate(const std::vector<std::string>& names, const std::vector<double>& values) const;
  StanceSimulation simulate(const ModelOptions& options) const;
  /// The simulation at `options` and, from the same integration (forward sensitivities, core::
  /// simulate_sensitivities), the derivatives of its ankle angle and stance-foot forces along each
  /// direction: `directions[i]` are the options with one parameter moved so that its unit coordinate
  /// moves by eps[i] (a step of about 1e-7 relative: a forward difference of one right-hand side). The
  /// nominal trajectory agrees with simulate()'s within the integrator's tolerance, not bit for bit.
  StanceSimulation simulate_sensitivities(const ModelOptions& options, const std::vector<ModelOptions>& directions,
                                          const std::vector<double>& eps, StanceDerivatives& derivatives) const;
  /// The base options with the named parameters set (each name looked up in the registry).
  ModelOptions options_with(const std::vector<std::string>& names, const std::vector<double>& values) const;
  /// The same with the names resolved once (Objective: per trial, at construction).
  ModelOptions options_with(const ParameterBinding& parameters, const std::vector<double>& values) const;
  const std::vector<double>& output_times() const { return t_out_; }
  /// Measured stance ankle angle at the output times (rad).
  const std::vector<double>& measured_ankle() const { return measured_ankle_; }
  const std::vector<double>& measured_moment() const { return measured_moment_; }
  /// Measured vertical force on the stance foot at the output times (N); empty when not measured.
  const std::vector<double>& measured_grf() const { return measured_grf_; }
  /// Measured fore-aft force on the stance foot at the output times (N); empty when not measured.
  const std::vector<double>& measured_grf_x() const { return measured_grf_x_; }
  /// Measured centre of pressure of the stance foot along x at the output times (m); empty when not measured, NaN unloaded.
  const std::vector<double>& measured_cop_x() const { return measured_cop_x_; }
  const ModelOptions& base() const { return base_; }
  const Trial& trial() const { return trial_; }
  /// Build the core model for a set of options (public for replay and diagnosis).
  core::Model build_model(const ModelOptions& options) const;
 private:
  void local_quadratic(int coordinate, double t0, double w, double& q, double& qd) const;
  /// The core model and inputs for `options` (false: out's status and message say why).
  bool prepare(const ModelOptions& options, core::Model& model, core::SimulationInputs& in,
               std::shared_ptr<const core::TimeFunction>& moment, StanceSimulation& out) const;
  void convert(const core::SimulationResult& r, const core::Model& model, const ModelOptions& options,
               const core::TimeFunction& moment, StanceSimulation& out) const;
  std::vector<int> stance_spheres(const core::Model& model, const ModelOptions& options) const;
  Trial trial_;
  ModelOptions base_;
  std::vector<double> t_out_, measured_ankle_, measured_moment_, measured_grf_, measured_grf_x_, measured_cop_x_;
  std::vector<std::shared_ptr<const core::TimeFunction>> coordinate_fn_;  // per model coordinate (may be null)
  std::shared_ptr<const core::TimeFunction> moment_fn_, belt_fn_;
  std::shared_ptr<const core::TimeFunction> other_fx_fn_, other_fy_fn_;  // the other foot's measured GRF (other_foot: measured)
  int ankle_index_ = -1, mtp_index_ = -1;
};

}  // namespace gaitid::identify
