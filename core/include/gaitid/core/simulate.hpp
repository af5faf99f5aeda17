#pragma once
/// \file simulate.hpp
/// Forward simulation with SUNDIALS CVODES (BDF; the Newton systems solved through their block
/// structure, structured_newton.hpp; root finding for contact onset, release and stick/slip
/// changes). A failure is a status, never an exception.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "gaitid/core/contact.hpp"
#include "gaitid/core/model.hpp"
#include "gaitid/core/time_function.hpp"

namespace gaitid::core {

/// A joint moment from a time series, scaled (tau_j += scale * f(t)).
struct AppliedMoment {
  int coordinate = -1;
  std::shared_ptr<const TimeFunction> f;
  double scale = 1.0;
};

/// Time-dependent inputs of one simulation.
struct SimulationInputs {
  /// One entry per coordinate: a function drives it (q, qd, qdd prescribed) or nullptr = free.
  std::vector<std::shared_ptr<const TimeFunction>> driven;
  std::vector<AppliedMoment> moments;
  /// Treadmill belt velocity along x (m/s); nullptr = static floor.
  std::shared_ptr<const TimeFunction> belt_speed;
  /// Initial state (nq each). Entries of driven coordinates are ignored.
  Eigen::VectorXd q0, qd0;
};

struct IntegratorOptions {
  double rtol = 1e-5;             ///< relative tolerance (source: 1e-5)
  double atol = 1e-4;             ///< absolute tolerance of q and qd (source: 1e-4)
  double atol_tangential = 1e-8;  ///< absolute tolerance of the tangential deflections (m)
  long max_steps = 50000;         ///< total step budget over the whole simulation
  double max_step = 0.0;          ///< largest step (s); 0 = no limit
  int max_events = 5000;          ///< contact events before declaring chattering
  /// Own Jacobian and linear solver: exact kinematic and deflection blocks, forward differences for
  /// the rest (velocity columns at cached positions), the reduced nf x nf Newton system. false:
  /// CVODES' dense difference-quotient Jacobian and dense LU of the whole system.
  bool analytic_structure_jacobian = true;
};

enum class SimStatus { Success, StepFailure, NonFinite, SingularMassMatrix, TooManySteps, TooManyEvents, BadInput };
const char* to_string(SimStatus s);

enum class ContactEventKind { Onset, Release, StickToSlide, SlideToStick };
struct ContactEvent {
  double t;
  int contact;
  ContactEventKind kind;
};

struct SimulationStats {
  /// rhs_evals counts CVODES' own calls; rhs_evals_jacobian the extra calls of gaitid's
  /// Jacobian (per Jacobian: one at the base point and one per free coordinate and velocity, the
  /// velocity ones at cached positions).
  long rhs_evals_jacobian = 0;
  long steps = 0, rhs_evals = 0, jac_evals = 0, root_evals = 0, lin_setups = 0, err_test_fails = 0,
       nonlin_conv_fails = 0, reinits = 0;
};

/// Outputs at the requested times (rows) up to the point of failure.
struct SimulationResult {
  SimStatus status = SimStatus::BadInput;
  double t_stop = 0.0;      ///< time reached
  std::string message;      ///< reason when status != Success
  std::vector<double> t;    ///< output times reached
  Eigen::MatrixXd q, qd, qdd;            ///< (nt x nq)
  Eigen::MatrixXd contact_fn, contact_ft, contact_depth, contact_slip;  ///< (nt x nc)
  Eigen::MatrixXd contact_px;  ///< contact point on the floor along x, world (m), (nt x nc)
  Eigen::VectorXd energy;   ///< kinetic + gravity + springs + contact elastic (J), (nt)
  std::vector<ContactEvent> events;
  SimulationStats stats;
  bool ok() const { return status == SimStatus::Success; }
};

/// Simulate from t_out.front() to t_out.back(), output at every t_out (strictly increasing, >= 2).
/// Throws std::invalid_argument only for inputs of the wrong size; numerical trouble is a status.
SimulationResult simulate(const Model& model, const SimulationInputs& inputs, const std::vector<double>& t_out,
                          const IntegratorOptions& options = {});

/// A neighbouring system for forward sensitivities: the simulated system with one parameter moved by
/// `eps` (the caller's choice of parameter and step, small enough for a forward difference of one
/// right-hand side: about 1e-7 relative). It must have the nominal system's coordinates, free
/// coordinates and contacts; anything else may differ (springs, contact laws, initial state, driven
/// functions, applied moments, floor). Model and inputs must outlive the call.
struct Perturbation {
  const Model* model = nullptr;
  const SimulationInputs* inputs = nullptr;
  double eps = 1e-7;
};

/// A simulation and its outputs' derivatives along each Perturbation, from one integration: the
/// forward sensitivity equations (CVODES, staggered corrector, steps controlled by the state alone)
/// with each sensitivity's right-hand side a directional difference of the perturbed system,
/// (f_i(t, y + eps s_i) - f(t, y)) / eps, so that no parameter needs to be known to the kernel. At a
/// contact event the sensitivities jump (the event time moves with the parameter, and the events
/// reset the deflection states): s+ = (y_i+ - eps dtau f+ - y+) / eps, with the perturbed system's own
/// jump applied at its own event time tau + eps dtau, dtau = -(dg/dp) / (dg/dt) of the event's root
/// function. The outputs' derivatives come from the perturbed system's outputs at y + eps s.
/// The moved systems follow the nominal sequence of events. Where an event grazes (the moved
/// system's event time would shift by more than 1e-4 of the simulated span, its root function's rate
/// near zero) there is no derivative: every derivative output is NaN and grazing_events says so.
struct SensitivityResult {
  SimulationResult nominal;
  /// Per perturbation: d output / d parameter (q, qd, qdd, contact_*, energy; rows as nominal's); t
  /// and status are nominal's, events empty.
  std::vector<SimulationResult> derivative;
  long sensitivity_rhs_evals = 0;  ///< perturbed right-hand sides over all sensitivities
  int grazing_events = 0;          ///< (event, perturbation) pairs without a derivative (see above)
};

/// Simulate with forward sensitivities along `perturbations` (see SensitivityResult). Throws
/// std::invalid_argument where a perturbed system's sizes differ from the nominal's.
SensitivityResult simulate_sensitivities(const Model& model, const SimulationInputs& inputs,
                                         const std::vector<Perturbation>& perturbations, const std::vector<double>& t_out,
                                         const IntegratorOptions& options = {});

/// Right-hand side of the ODE as the integrator sees it, for benchmarks and tests: state layout
/// y = [q_free, qd_free, z (one per contact)]. Build once, evaluate many times without allocation.
/// Results of the last call's time, positions and velocities are reused while they repeat, so the
/// Model must not change while the system lives.
class OdeSystem {
 public:
  OdeSystem(const Model& model, const SimulationInputs& inputs);
  ~OdeSystem();
  OdeSystem(const OdeSystem&) = delete;
  OdeSystem& operator=(const OdeSystem&) = delete;
  int size() const;
  int n_free() const;
  const std::vector<int>& free_coordinates() const;
  /// Initial state vector from the inputs' q0, qd0 (z = 0).
  Eigen::VectorXd initial_state() const;
  /// Set contact discrete states from the geometry at (t, y): active where penetrating.
  void init_contacts(double t, const Eigen::Ref<const Eigen::VectorXd>& y);
  /// ydot = f(t, y). Returns 0, or 1 on a non-finite or singular evaluation.
  int rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::Ref<Eigen::VectorXd> ydot);
  /// The Jacobian d f / d y (size() x size()) that the integrator uses at (t, y): the kinematic block
  /// exact (d q_f/dt = qd_f), the deflection columns exact, the position and velocity columns by
  /// forward differences. Returns 0, or 1 when a right-hand side fails. For tests.
  int jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::Ref<Eigen::MatrixXd> J);
  std::vector<ContactState>& contact_states();
  /// Full-length q, qd, qdd of the last rhs call and its contact evaluations.
  const Eigen::VectorXd& q() const;
  const Eigen::VectorXd& qd() const;
  const Eigen::VectorXd& qdd() const;
  const std::vector<ContactEval>& contacts() const;
  struct Impl;
 private:
  std::unique_ptr<Impl> impl_;
  friend struct SimulationRun;
};

}  // namespace gaitid::core
