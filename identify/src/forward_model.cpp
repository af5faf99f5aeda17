#include "gaitid/identify/forward_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/workspace.hpp"
#include "gaitid/identify/parameter_registry.hpp"

namespace gaitid::identify {

using core::gait::kNumCoords;

void apply_parameter(ModelOptions& o, const std::string& name, double value) {
  const ParameterInfo* p = find_parameter(name);
  if (!p) throw std::invalid_argument("unknown parameter '" + name + "'");
  p->set(o, value);
}

double get_parameter(const ModelOptions& o, const std::string& name) {
  const ParameterInfo* p = find_parameter(name);
  if (!p) throw std::invalid_argument("unknown parameter '" + name + "'");
  return p->get(o);
}

StanceModel::StanceModel(const Trial& trial, ModelOptions base) : trial_(trial), base_(std::move(base)) {
  trial_.validate();
  const std::string side = trial_.stance_side;
  ankle_index_ = side == "r" ? core::gait::kAnkleR : core::gait::kAnkleL;
  mtp_index_ = side == "r" ? core::gait::kMtpR : core::gait::kMtpL;
  coordinate_fn_.assign(kNumCoords, nullptr);
  for (int i = 0; i < kNumCoords; ++i) {
    auto it = trial_.coordinates.find(core::gait::kCoordinateNames[static_cast<std::size_t>(i)]);
    if (it == trial_.coordinates.end()) continue;
    const bool angle = i >= core::gait::kPelvisRot;
    if (base_.smoothing_deg > 0.0 && angle)
      coordinate_fn_[static_cast<std::size_t>(i)] =
          core::make_smoothing_spline(trial_.time, it->second, base_.smoothing_deg * M_PI / 180.0);
    else
      coordinate_fn_[static_cast<std::size_t>(i)] = std::make_shared<core::CubicSpline>(trial_.time, it->second);
  }
  moment_fn_ = std::make_shared<core::CubicSpline>(trial_.time, trial_.ankle_moment.at(side));
  if (!trial_.belt_speed.empty()) belt_fn_ = std::make_shared<core::CubicSpline>(trial_.time, trial_.belt_speed);
  if (!(base_.end_trim >= 0.0)) throw std::invalid_argument("end_trim must be >= 0");
  const int n = static_cast<int>(std::floor((trial_.stance_end - base_.end_trim - trial_.stance_start) / base_.output_dt + 1e-9));
  for (int k = 0; k <= n; ++k) t_out_.push_back(trial_.stance_start + k * base_.output_dt);
  if (t_out_.size() < 2)
    throw std::invalid_argument("trial '" + trial_.name + "': stance window [" + std::to_string(trial_.stance_start) + ", " +
                                std::to_string(trial_.stance_end) + "] s less model.end_trim " + std::to_string(base_.end_trim) +
                                " s: expected at least two samples at model.output_dt = " + std::to_string(base_.output_dt) + " s, found " +
                                std::to_string(t_out_.size()));
  const auto& meas = trial_.coordinate(core::gait::kCoordinateNames[static_cast<std::size_t>(ankle_index_)]);
  core::CubicSpline ankle_spline(trial_.time, meas);
  for (double t : t_out_) {
    measured_ankle_.push_back(ankle_spline.value(t));
    measured_moment_.push_back(moment_fn_->value(t));
  }
  auto grf = trial_.grf_y.find(side);
  if (grf != trial_.grf_y.end()) {
    core::CubicSpline grf_spline(trial_.time, grf->second);
    for (double t : t_out_) measured_grf_.push_back(grf_spline.value(t));
  }
  auto grf_x = trial_.grf_x.find(side);
  if (grf_x != trial_.grf_x.end()) {
    core::CubicSpline spline(trial_.time, grf_x->second);
    for (double t : t_out_) measured_grf_x_.push_back(spline.value(t));
  }
  auto cop = trial_.cop_x.find(side);
  if (cop != trial_.cop_x.end()) {
    // Linear between samples, NaN where either neighbour is (the unloaded foot has no COP).
    for (double t : t_out_) {
      const auto it = std::upper_bound(trial_.time.begin(), trial_.time.end(), t);
      const std::size_t i = it == trial_.time.begin() ? 0 : std::min<std::size_t>(static_cast<std::size_t>(it - trial_.time.begin()) - 1, trial_.time.size() - 2);
      const double w = (t - trial_.time[i]) / (trial_.time[i + 1] - trial_.time[i]);
      measured_cop_x_.push_back((1 - w) * cop->second[i] + w * cop->second[i + 1]);
    }
  }
  if (base_.initial_height != "measured" && base_.initial_height != "stance_contact")
    throw std::invalid_argument("model.initial_height: expected measured or stance_contact, found '" + base_.initial_height + "'");
  if (base_.other_foot != "contact" && base_.other_foot != "measured")
    throw std::invalid_argument("model.other_foot: expected contact or measured, found '" + base_.other_foot + "'");
  if (base_.other_foot == "measured") {
    const std::string other = side == "r" ? "l" : "r";
    if (!trial_.grf_y.count(other) || !trial_.grf_x.count(other))
      throw std::invalid_argument("model.other_foot: measured needs the other foot's measured grf_y and grf_x (side " + other +
                                  "), which trial '" + trial_.name + "' lacks");
    other_fx_fn_ = std::make_shared<core::CubicSpline>(trial_.time, trial_.grf_x.at(other));
    other_fy_fn_ = std::make_shared<core::CubicSpline>(trial_.time, trial_.grf_y.at(other));
  }
}

core::Model StanceModel::build_model(const ModelOptions& o) const {
  core::Anthropometry subject = trial_.subject;
  if (o.thigh_dlength != 0.0 || o.shank_dlength != 0.0) {
    const double H = subject.height;
    subject.thigh_length = (subject.thigh_length > 0 ? subject.thigh_length : 0.245 * H) + o.thigh_dlength;
    subject.shank_length = (subject.shank_length > 0 ? subject.shank_length : 0.246 * H) + o.shank_dlength;
    if (!(subject.thigh_length > 0.1) || !(subject.shank_length > 0.1))
      throw std::invalid_argument("segment length offsets leave a thigh or shank shorter than 0.1 m");
  }
  if (o.foot_heel_dx != 0.0 || o.foot_metatarsal_dx != 0.0 || o.foot_toe_dlength != 0.0) {
    core::FootGeometry& g = trial_.stance_side == "r" ? subject.foot_r : subject.foot_l;
    g.heel.x() += o.foot_heel_dx;
    g.metatarsal.x() += o.foot_metatarsal_dx;
    g.toe_length += o.foot_toe_dlength;
    if (!(g.metatarsal.x() > g.heel.x()) || !(g.toe_length > 0.0))
      throw std::invalid_argument("foot geometry offsets put the metatarsal sphere behind the heel or the toe length <= 0");
  }
  core::ContactParams heel = o.heel;
  if (o.heel_pad_n != 0.0) {
    heel.cN *= std::pow(o.heel_pad_depth, o.heel.n - o.heel_pad_n);
    heel.n = o.heel_pad_n;
  }
  core::Model m = core::build_gait_model(subject, heel, o.forefoot, o.metatarsal_k);
  for (auto& s : m.springs) s.c = o.metatarsal_c;
  m.floor_height = o.ground_offset;
  if (o.other_foot == "measured") {
    const int other_foot_body = m.body(std::string("foot_") + (trial_.stance_side == "r" ? "l" : "r"));
    const int other_toes_body = m.body(std::string("toes_") + (trial_.stance_side == "r" ? "l" : "r"));
    std::vector<core::ContactSphere> keep;
    for (const auto& c : m.contacts)
      if (c.body != other_foot_body && c.body != other_toes_body) keep.push_back(c);
    m.contacts = std::move(keep);
  }
  const int foot = m.body(std::string("foot_") + trial_.stance_side);
  if (o.midfoot) {
    const core::FootGeometry& g = trial_.stance_side == "r" ? subject.foot_r : subject.foot_l;  // with the foot.* offsets
    core::ContactSphere s;
    s.name = "midfoot_" + trial_.stance_side;
    s.body = foot;
    s.radius = o.midfoot_radius;
    s.center = core::Vec2(0.5 * (g.heel.x() + g.metatarsal.x()), g.heel.y() + o.midfoot_radius);
    s.params = o.forefoot;
    s.params.cN = o.midfoot_cN;
    m.contacts.push_back(s);
  }
  if (o.foot_heel_drop != 0.0)
    for (auto& c : m.contacts)
      if (c.body == foot && c.name == "heel_" + trial_.stance_side) c.center.y() -= o.foot_heel_drop;
  if (o.afo) {
    core::JointSpring afo;
    afo.name = "afo";
    afo.coordinate = ankle_index_;
    afo.k = o.afo_k;
    afo.k_neg = o.afo_k_pf;
    afo.c = o.afo_c;
    afo.theta0 = o.afo_theta0;
    m.springs.push_back(afo);
  }
  m.validate();
  return m;
}

void StanceModel::local_quadratic(int coordinate, double t0, double w, double& q, double& qd) const {
  auto it = trial_.coordinates.find(core::gait::kCoordinateNames[static_cast<std::size_t>(coordinate)]);
  if (it == trial_.coordinates.end()) return;
  // Least squares q(t) = a + b (t - t0) + c (t - t0)^2 over the samples in [t0 - w, t0]: the end of
  // swing, the state at contact onset. The motion has a kink at heel strike (the impact, which the
  // simulation computes itself) that a two-sided fit would blur into the initial velocity.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  int m = 0;
  for (std::size_t k = 0; k < trial_.time.size(); ++k) {
    const double dt = trial_.time[k] - t0;
    if (dt > 1e-12 || dt < -w - 1e-12 || !std::isfinite(it->second[k])) continue;
    const Eigen::Vector3d phi(1.0, dt, dt * dt);
    A += phi * phi.transpose();
    rhs += phi * it->second[k];
    ++m;
  }
  if (m < 4) return;  // too few samples (no data before the window): keep the spline's values
  const Eigen::Vector3d c = A.ldlt().solve(rhs);
  if (!c.allFinite()) return;
  q = c(0);
  qd = c(1);
}

namespace {
/// A driven coordinate plus c0 + c1 sin(pi s) + c2 sin(2 pi s), s = (t - a) / (b - a) clamped to [0, 1]
/// (ModelOptions::kinematic_correction), with its exact first and second derivatives.
class SineCorrected final : public core::TimeFunction {
 public:
  SineCorrected(std::shared_ptr<const core::TimeFunction> f, const std::array<double, 3>& c, double a, double b)
      : f_(std::move(f)), c_(c), a_(a), w_(b > a ? b - a : 1.0) {}
  core::TimeSample eval(double t) const override {
    core::TimeSample s = f_->eval(t);
    s.x += c_[0];
    const double u = (t - a_) / w_;
    if (u <= 0.0 || u >= 1.0) return s;
    const double k1 = M_PI / w_, k2 = 2.0 * M_PI / w_;
    const double s1 = std::sin(M_PI * u), s2 = std::sin(2.0 * M_PI * u);
    s.x += c_[1] * s1 + c_[2] * s2;
    s.xd += c_[1] * k1 * std::cos(M_PI * u) + c_[2] * k2 * std::cos(2.0 * M_PI * u);
    s.xdd -= c_[1] * k1 * k1 * s1 + c_[2] * k2 * k2 * s2;
    return s;
  }
 private:
  std::shared_ptr<const core::TimeFunction> f_;
  std::array<double, 3> c_;
  double a_, w_;
};
}  // namespace

ModelOptions StanceModel::options_with(const std::vector<std::string>& names, const std::vector<double>& values) const {
  ModelOptions o = base_;
  for (std::size_t i = 0; i < names.size(); ++i) apply_parameter(o, names[i], values[i]);
  return o;
}

ModelOptions StanceModel::options_with(const ParameterBinding& parameters, const std::vector<double>& values) const {
  ModelOptions o = base_;
  parameters.apply(o, values);
  return o;
}

StanceSimulation StanceModel::simulate(const std::vector<std::string>& names, const std::vector<double>& values) const {
  return simulate(options_with(names, values));
}

bool StanceModel::prepare(const ModelOptions& o, core::Model& model, core::SimulationInputs& in,
                          std::shared_ptr<const core::TimeFunction>& moment, StanceSimulation& out) const {
  try {
    model = build_model(o);
  } catch (const std::invalid_argument& e) {
    out.status = core::SimStatus::BadInput;
    out.message = e.what();
    return false;
  }
  in = core::SimulationInputs{};
  in.driven.assign(kNumCoords, nullptr);
  std::vector<bool> is_free(kNumCoords, false);
  for (std::string name : o.free_coordinates) {
    const auto star = name.find('*');
    if (star != std::string::npos) name.replace(star, 1, trial_.stance_side);
    is_free[static_cast<std::size_t>(model.coordinate(name))] = true;
  }
  in.q0 = Eigen::VectorXd::Zero(kNumCoords);
  in.qd0 = Eigen::VectorXd::Zero(kNumCoords);
  const double t0 = t_out_.front();
  for (int i = 0; i < kNumCoords; ++i) {
    const auto& f = coordinate_fn_[static_cast<std::size_t>(i)];
    if (!is_free[static_cast<std::size_t>(i)]) {
      if (!f) {
        out.status = core::SimStatus::BadInput;
        out.message = std::string("coordinate '") + core::gait::kCoordinateNames[static_cast<std::size_t>(i)] +
                      "' is driven but the trial does not measure it";
        return false;
      }
      const auto& c = o.kinematic_correction[static_cast<std::size_t>(i)];
      if (c[0] != 0.0 || c[1] != 0.0 || c[2] != 0.0)
        in.driven[static_cast<std::size_t>(i)] =
            std::make_shared<SineCorrected>(f, c, t_out_.front(), t_out_.back());
      else
        in.driven[static_cast<std::size_t>(i)] = f;
    } else if (f) {
      const core::TimeSample s = f->eval(t0);
      in.q0(i) = s.x;
      in.qd0(i) = s.xd;
      if (o.initial_window > 0.0) local_quadratic(i, t0, o.initial_window, in.q0(i), in.qd0(i));
      if (i == ankle_index_) {
        in.q0(i) += o.initial_ankle_offset;
        in.qd0(i) += o.initial_ankle_velocity_offset;
      }
    }
  }
  {
    // A sphere whose force moves no free coordinate (the other foot's, while the pelvis and that leg are
    // driven) changes nothing the simulation computes; only the stance foot's are read as outputs. Left
    // in, it would add its deflection state, its contact events and their restarts, and its kinematics
    // to every right-hand side (about 10 % of an orthosis fit's time).
    const int foot_b = model.body("foot_" + trial_.stance_side), toes_b = model.body("toes_" + trial_.stance_side);
    std::vector<core::ContactSphere> keep;
    for (const auto& c : model.contacts)
      if (c.body == foot_b || c.body == toes_b || core::force_moves_free_coordinate(model, c.body, is_free)) keep.push_back(c);
    model.contacts = std::move(keep);
  }
  if (o.initial_height == "stance_contact" && is_free[core::gait::kPelvisTy]) {
    core::Workspace ws(model);
    Eigen::VectorXd q = in.q0;
    for (int i = 0; i < kNumCoords; ++i)
      if (!is_free[static_cast<std::size_t>(i)]) q(i) = in.driven[static_cast<std::size_t>(i)]->value(t0);
    core::forward_kinematics(model, ws, q);
    const int foot_b = model.body("foot_" + trial_.stance_side), toes_b = model.body("toes_" + trial_.stance_side);
    double low = std::numeric_limits<double>::infinity();
    for (const auto& c : model.contacts)
      if (c.body == foot_b || c.body == toes_b) low = std::min(low, core::point_position(ws, c.body, c.center).y() - c.radius);
    if (std::isfinite(low)) in.q0(core::gait::kPelvisTy) -= low - model.floor_height;
  }
  moment = moment_fn_;
  if (o.moment_delay != 0.0) moment = std::make_shared<core::ShiftedFunction>(moment_fn_, o.moment_delay);
  if (o.activation_tau > 0.0) {
    // The lag's pieces: the (shifted) spline's knots after the start, up to the first past the last output.
    std::vector<double> breaks{t0};
    for (double tk : trial_.time) {
      const double b = tk + o.moment_delay;
      if (b <= t0) continue;
      breaks.push_back(b);
      if (b > t_out_.back()) break;
    }
    moment = std::make_shared<core::FirstOrderLag>(moment, o.activation_tau, std::move(breaks));
  }
  in.moments.push_back({ankle_index_, moment, o.alpha});
  if (o.other_foot == "measured" && other_fx_fn_) {
    in.moments.push_back({core::gait::kPelvisTx, other_fx_fn_, 1.0});
    in.moments.push_back({core::gait::kPelvisTy, other_fy_fn_, 1.0});
  }
  in.belt_speed = belt_fn_;
  return true;
}

StanceSimulation StanceModel::simulate(const ModelOptions& o) const {
  StanceSimulation out;
  core::Model model;
  core::SimulationInputs in;
  std::shared_ptr<const core::TimeFunction> moment;
  if (!prepare(o, model, in, moment, out)) return out;
  const core::SimulationResult r = core::simulate(model, in, t_out_, o.integrator);
  convert(r, model, o, *moment, out);
  return out;
}

std::vector<int> StanceModel::stance_spheres(const core::Model& model, const ModelOptions& o) const {
  // The stance foot's spheres, heel, metatarsal, toe (and the midfoot extension's), by name: the other
  // foot's may be gone (other_foot: measured, or driven so that they move no free coordinate).
  std::vector<std::string> names{"heel_", "metatarsal_", "toe_"};
  if (o.midfoot) names.push_back("midfoot_");
  std::vector<int> spheres;
  for (const std::string& n : names) {
    const std::string name = n + trial_.stance_side;
    const auto it = std::find_if(model.contacts.begin(), model.contacts.end(), [&](const core::ContactSphere& c) { return c.name == name; });
    if (it == model.contacts.end()) throw std::logic_error("StanceModel: the model has no contact sphere '" + name + "'");
    spheres.push_back(static_cast<int>(it - model.contacts.begin()));
  }
  return spheres;
}

StanceSimulation StanceModel::simulate_sensitivities(const ModelOptions& o, const std::vector<ModelOptions>& directions,
                                                     const std::vector<double>& eps, StanceDerivatives& d) const {
  if (directions.size() != eps.size()) throw std::invalid_argument("StanceModel::simulate_sensitivities: one step per direction expected");
  StanceSimulation out;
  core::Model model;
  core::SimulationInputs in;
  std::shared_ptr<const core::TimeFunction> moment;
  d = StanceDerivatives{};
  if (!prepare(o, model, in, moment, out)) return out;
  const std::size_t m = directions.size();
  std::vector<core::Model> pm(m);
  std::vector<core::SimulationInputs> pin(m);
  std::vector<core::Perturbation> pert(m);
  for (std::size_t i = 0; i < m; ++i) {
    StanceSimulation bad;
    std::shared_ptr<const core::TimeFunction> pmoment;
    if (!prepare(directions[i], pm[i], pin[i], pmoment, bad)) {
      out.status = bad.status;
      out.message = "a perturbed model: " + bad.message;
      return out;
    }
    pert[i] = {&pm[i], &pin[i], eps[i]};
  }
  const core::SensitivityResult r = core::simulate_sensitivities(model, in, pert, t_out_, o.integrator);
  convert(r.nominal, model, o, *moment, out);
  const std::vector<int> spheres = stance_spheres(model, o);
  d.ankle.assign(m, {});
  d.grf_y.assign(m, {});
  d.grf_x.assign(m, {});
  for (std::size_t i = 0; i < m; ++i) {
    const core::SimulationResult& di = r.derivative[i];
    for (Eigen::Index k = 0; k < di.q.rows(); ++k) {
      d.ankle[i].push_back(di.q(k, ankle_index_));
      double fy = 0.0, fx = 0.0;
      for (int c : spheres) {
        fy += di.contact_fn(k, c);
        fx += di.contact_ft(k, c);
      }
      d.grf_y[i].push_back(fy);
      d.grf_x[i].push_back(fx);
    }
  }
  return out;
}

void StanceModel::convert(const core::SimulationResult& r, const core::Model& model, const ModelOptions& o,
                          const core::TimeFunction& moment_fn, StanceSimulation& out) const {
  const core::TimeFunction* moment = &moment_fn;
  out.status = r.status;
  out.message = r.message;
  out.t = r.t;
  out.stats = r.stats;
  const double half = 0.5 * (t_out_.front() + t_out_.back());
  const std::vector<int> spheres = stance_spheres(model, o);
  for (int c : spheres) out.sphere_names.push_back(model.contacts[static_cast<std::size_t>(c)].name);
  out.sphere_fn.assign(spheres.size(), {});
  out.sphere_slip.assign(spheres.size(), {});
  out.sphere_depth.assign(spheres.size(), {});
  for (int c : spheres) out.sphere_radius.push_back(model.contacts[static_cast<std::size_t>(c)].radius);
  out.sphere_contact.assign(spheres.size(), {});
  // Stick-slip's discrete state at each output time, replayed from the contact events (chronological).
  std::vector<bool> sliding(spheres.size(), false);
  std::size_t next_event = 0;
  double last_loaded = -1.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    out.ankle.push_back(r.q(row, ankle_index_));
    out.ankle_velocity.push_back(r.qd(row, ankle_index_));
    out.mtp.push_back(r.q(row, mtp_index_));
    double fy = 0.0, fx = 0.0, mz = 0.0;  // mz: moment of the vertical forces about x = 0
    for (int c : spheres) {
      const double fn = r.contact_fn(row, c);
      fy += fn;
      fx += r.contact_ft(row, c);
      mz += fn * r.contact_px(row, c);
    }
    out.grf_y.push_back(fy);
    out.grf_x.push_back(fx);
    out.cop_x.push_back(fy > 20.0 ? mz / fy : std::numeric_limits<double>::quiet_NaN());
    out.pelvis_tx.push_back(r.q(row, core::gait::kPelvisTx));
    out.pelvis_ty.push_back(r.q(row, core::gait::kPelvisTy));
    for (; next_event < r.events.size() && r.events[next_event].t <= r.t[k]; ++next_event) {
      const core::ContactEvent& e = r.events[next_event];
      for (std::size_t j = 0; j < spheres.size(); ++j)
        if (spheres[j] == e.contact) sliding[j] = e.kind == core::ContactEventKind::StickToSlide;
    }
    for (std::size_t j = 0; j < spheres.size(); ++j) {
      out.sphere_fn[j].push_back(r.contact_fn(row, spheres[j]));
      out.sphere_slip[j].push_back(r.contact_slip(row, spheres[j]));
      out.sphere_depth[j].push_back(r.contact_depth(row, spheres[j]));
      const core::ContactParams& cp = model.contacts[static_cast<std::size_t>(spheres[j])].params;
      const bool slide = cp.friction == core::FrictionLaw::Regularized ? std::abs(out.sphere_slip[j].back()) >= cp.v_t : sliding[j];
      out.sphere_contact[j].push_back(!(out.sphere_fn[j].back() > 0.0) ? SphereContact::Free
                                                                          : (slide ? SphereContact::Slide : SphereContact::Stick));
    }
    out.applied_moment.push_back(o.alpha * moment->value(r.t[k]));
    // build_model appends the AFO spring last.
    out.afo_moment.push_back(o.afo ? core::spring_torque(model.springs.back(), r.q(row, ankle_index_),
                                                         r.qd(row, ankle_index_))
                                   : 0.0);
    if (fy >= 20.0) last_loaded = r.t[k];
    if (out.toe_off < 0.0 && r.t[k] > half && last_loaded > 0.0 && fy < 20.0) out.toe_off = r.t[k];
  }
}

const char* to_string(SphereContact c) {
  switch (c) {
    case SphereContact::Free: return "free";
    case SphereContact::Stick: return "stick";
    case SphereContact::Slide: return "slide";
  }
  return "free";
}

}  // namespace gaitid::identify
