#include "gaitid/identify/parameter_registry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "gaitid/core/gait_model.hpp"
#include "gaitid/identify/parameters.hpp"
#include "gaitid/core/gait_model.hpp"

namespace gaitid::identify {

namespace {
constexpr double kDeg = M_PI / 180.0;

using Field = double& (*)(ModelOptions&);

constexpr double kInf = std::numeric_limits<double>::infinity();
/// (0, inf): stiffnesses that carry a load, exponents, radii, velocities that divide.
const ValueRange kPositive{0.0, kInf, true, false};
/// [0, inf): springs, dampers, friction coefficients that may be off.
const ValueRange kNonNegative{0.0, kInf, false, false};
/// Any finite number: offsets, delays, rest angles.
const ValueRange kFinite{};
/// [0, 1]
const ValueRange kUnit{0.0, 1.0, false, false};

ParameterInfo row(const char* name, const char* acts_on, const char* unit, Field field, bool log_default = false) {
  ParameterInfo p;
  p.name = name;
  p.acts_on = acts_on;
  p.unit = unit;
  p.field = field;
  p.log_default = log_default;
  return p;
}
ParameterInfo& source(ParameterInfo& p, double v) {
  p.has_source_value = true;
  p.source_value = v;
  return p;
}
Extension extension(const char* name, const char* description, const char* key, double to_model, const char* unit, double lower,
                    double upper, bool log_scale, double probe, bool needs_afo) {
  Extension e;
  e.name = name;
  e.description = description;
  e.parameter.key = key;
  e.parameter.to_model = to_model;
  e.parameter.unit = unit;
  e.parameter.lower = lower;
  e.parameter.upper = upper;
  e.parameter.outer_lower = lower;
  e.parameter.outer_upper = upper;
  e.parameter.log_scale = log_scale;
  e.parameter.probe = probe;
  e.needs_afo = needs_afo;
  return e;
}

/// The profile may go on past the grid's bounds to these (user units).
Extension beyond(Extension e, double outer_lower, double outer_upper) {
  e.parameter.outer_lower = outer_lower;
  e.parameter.outer_upper = outer_upper;
  return e;
}

template <int C, int T>
double& kinematic_field(ModelOptions& o) {
  return o.kinematic_correction[C][T];
}
template <int C>
void kinematic_rows(std::vector<ParameterInfo>& t) {
  static const char* const what[3] = {": constant offset over the window", ": + sin(pi s) bump over the window (s 0 to 1)",
                                      ": + sin(2 pi s) wave over the window (s 0 to 1)"};
  const Field fields[3] = {&kinematic_field<C, 0>, &kinematic_field<C, 1>, &kinematic_field<C, 2>};
  for (int k = 0; k < 3; ++k) {
    ParameterInfo p = row("", "", "rad", fields[k]);
    p.name = std::string("kinematics.") + core::gait::kCoordinateNames[C] + ".c" + std::to_string(k);
    p.acts_on = std::string("driven ") + core::gait::kCoordinateNames[C] + what[k];
    t.push_back(p);
  }
}

/// One sphere group's contact parameters: heel ("heel sphere") or forefoot ("metatarsal and toe spheres",
/// which share theirs as in the source). The source's hand tuning: heel c_N = c_T 6.5e5, e 0.4, e_T 0.01,
/// mu_st 0.5; forefoot c_N = c_T 1e9, e 0.2, e_T 0.1, mu_st 0.9; n 1.5 for both.
void contact_rows(std::vector<ParameterInfo>& t, bool heel) {
  const std::string prefix = heel ? "contact.heel." : "contact.forefoot.", where = heel ? "heel sphere: " : "metatarsal and toe spheres: ";
  auto add = [&](const char* f, const char* what, const char* unit, Field hf, Field ff, bool log, double src_heel, double src_fore,
                 ValueRange range) {
    ParameterInfo p = row("", "", unit, heel ? hf : ff, log);
    p.range = range;
    p.name = prefix + f;
    p.acts_on = where + what;
    const double src = heel ? src_heel : src_fore;
    if (!std::isnan(src)) source(p, src);
    t.push_back(p);
  };
  const double none = std::nan("");
  add("cN", "normal stiffness c_N", "N/m^n", [](ModelOptions& o) -> double& { return o.heel.cN; },
      [](ModelOptions& o) -> double& { return o.forefoot.cN; }, true, 6.5e5, 1.0e9, kPositive);
  add("n", "normal force exponent", "1", [](ModelOptions& o) -> double& { return o.heel.n; },
      [](ModelOptions& o) -> double& { return o.forefoot.n; }, false, 1.5, 1.5, kPositive);
  add("e", "normal restitution", "1", [](ModelOptions& o) -> double& { return o.heel.e; },
      [](ModelOptions& o) -> double& { return o.forefoot.e; }, false, 0.4, 0.2, ValueRange{0.0, 1.0, true, false});
  add("cT", "tangential stiffness c_T", "N/m^nT", [](ModelOptions& o) -> double& { return o.heel.cT; },
      [](ModelOptions& o) -> double& { return o.forefoot.cT; }, true, 6.5e5, 1.0e9, kNonNegative);
  add("nT", "tangential force exponent", "1", [](ModelOptions& o) -> double& { return o.heel.nT; },
      [](ModelOptions& o) -> double& { return o.forefoot.nT; }, false, none, none, kPositive);
  add("eT", "tangential restitution", "1", [](ModelOptions& o) -> double& { return o.heel.eT; },
      [](ModelOptions& o) -> double& { return o.forefoot.eT; }, false, 0.01, 0.1, kUnit);
  add("mu_st", "static friction coefficient", "1", [](ModelOptions& o) -> double& { return o.heel.mu_st; },
      [](ModelOptions& o) -> double& { return o.forefoot.mu_st; }, false, 0.5, 0.9, kNonNegative);
  add("mu_sl", "sliding friction coefficient", "1", [](ModelOptions& o) -> double& { return o.heel.mu_sl; },
      [](ModelOptions& o) -> double& { return o.forefoot.mu_sl; }, false, none, none, kNonNegative);
  // friction: regularized (Simbody's and OpenSim's law): where the force peaks at mu_st F_N, and the viscous term.
  add("v_t", "regularized friction's transition velocity", "m/s", [](ModelOptions& o) -> double& { return o.heel.v_t; },
      [](ModelOptions& o) -> double& { return o.forefoot.v_t; }, false, none, none, kPositive);
  add("mu_v", "regularized friction's viscous coefficient", "s/m", [](ModelOptions& o) -> double& { return o.heel.mu_v; },
      [](ModelOptions& o) -> double& { return o.forefoot.mu_v; }, false, none, none, kNonNegative);
}

std::vector<ParameterInfo> make_table() {
  std::vector<ParameterInfo> t;
  contact_rows(t, true);
  contact_rows(t, false);

  // The AFO on the stance ankle (every afo.* parameter puts it on).
  ParameterInfo p = row("afo.k", "AFO spring on the stance ankle: stiffness (dorsiflexion side when bilinear)", "N m/rad",
                        [](ModelOptions& o) -> double& { return o.afo_k; }, true);
  p.range = kNonNegative;
  p.switches_on = &ModelOptions::afo;
  t.push_back(source(p, 50.0));
  p = row("afo.c", "AFO: viscous damping", "N m s/rad", [](ModelOptions& o) -> double& { return o.afo_c; });
  p.range = kNonNegative;
  p.switches_on = &ModelOptions::afo;
  p.extension = extension("afo_damping", "viscous damping of the AFO", "c", 1.0, "N m s/rad", 0.0, 10.0, false, 0.5, true);
  p.extension = beyond(p.extension, 0.0, 40.0);
  t.push_back(source(p, 0.0));
  p = row("afo.theta0", "AFO: rest angle of the spring (+ dorsiflexion)", "rad", [](ModelOptions& o) -> double& { return o.afo_theta0; });
  p.switches_on = &ModelOptions::afo;
  p.extension = extension("afo_neutral_angle", "the AFO's rest angle differs from 0", "theta0_deg", kDeg, "deg", -15.0, 15.0, false,
                          1.0, true);
  p.extension = beyond(p.extension, -30.0, 30.0);
  t.push_back(p);
  p = row("afo.k_pf", "AFO: stiffness in plantarflexion (< 0: afo.k on both sides)", "N m/rad",
          [](ModelOptions& o) -> double& { return o.afo_k_pf; }, true);
  p.switches_on = &ModelOptions::afo;
  p.extension = extension("afo_bilinear", "different AFO stiffness in plantarflexion (k_pf) and dorsiflexion (k)", "k_pf", 1.0,
                          "N m/rad", 1.0, 1000.0, true, 1.5, true);
  p.extension = beyond(p.extension, 1.0, 1.0e4);
  p.extension.off_value = [](const Extension&, const ModelOptions& o) { return o.afo_k_pf >= 0 ? o.afo_k_pf : o.afo_k; };
  p.extension.enabled = [](const ModelOptions& o) { return o.afo_k_pf >= 0.0; };
  p.extension.redefines = "afo.k";
  t.push_back(p);

  // Metatarsal joint spring of both feet.
  p = row("metatarsal.k", "metatarsal joint spring of both feet: stiffness", "N m/rad",
          [](ModelOptions& o) -> double& { return o.metatarsal_k; }, true);
  p.range = kNonNegative;
  t.push_back(source(p, 22.5));
  p = row("metatarsal.c", "metatarsal joint spring: viscous damping", "N m s/rad", [](ModelOptions& o) -> double& { return o.metatarsal_c; });
  p.range = kNonNegative;
  p.extension = extension("metatarsal_damping", "viscous damping of the metatarsal spring", "c", 1.0, "N m s/rad", 0.0, 60.0, false,
                          2.0, false);
  p.extension = beyond(p.extension, 0.0, 240.0);
  t.push_back(p);

  // A fourth sphere under the stance midfoot (every midfoot.* parameter puts it on).
  p = row("midfoot.cN", "midfoot sphere (halfway between heel and metatarsal): normal stiffness", "N/m^n",
          [](ModelOptions& o) -> double& { return o.midfoot_cN; }, true);
  p.range = kPositive;
  p.switches_on = &ModelOptions::midfoot;
  p.extension = extension("midfoot_contact", "a fourth contact sphere under the midfoot", "cN", 1.0, "N/m^n", 1e3, 1e9, true, 100.0,
                          false);
  p.extension.extra_keys = {{"radius_mm", "midfoot.radius", 1e-3, "mm"}};
  p.extension.off_value = [](const Extension& e, const ModelOptions&) { return e.parameter.lower; };  // the softest sphere: carries next to nothing
  // No profile past 1e9 N/m^n: a midfoot sphere stiffer than the heel's and forefoot's by orders of magnitude.
  p.extension.enabled = [](const ModelOptions& o) { return o.midfoot; };
  t.push_back(p);
  p = row("midfoot.radius", "midfoot sphere: radius", "m", [](ModelOptions& o) -> double& { return o.midfoot_radius; });
  p.range = kPositive;
  p.switches_on = &ModelOptions::midfoot;
  t.push_back(p);

  // Inputs and environment.
  p = row("moment_delay", "time shift of the measured ankle moment (+: it acts later)", "s",
          [](ModelOptions& o) -> double& { return o.moment_delay; });
  p.extension = extension("moment_delay", "a time shift between the measured moment and the kinematics (+: the moment acts later)",
                          "delay_ms", 1e-3, "ms", -50.0, 50.0, false, 5.0, false);
  p.extension = beyond(p.extension, -100.0, 100.0);
  t.push_back(p);
  p = row("ground_offset", "floor height relative to the assumed one (+: higher)", "m", [](ModelOptions& o) -> double& { return o.ground_offset; });
  p.extension = extension("ground_offset", "the floor sits higher (+) or lower than assumed", "offset_mm", 1e-3, "mm", -15.0, 15.0, false,
                          1.0, false);
  p.extension = beyond(p.extension, -30.0, 30.0);
  t.push_back(p);
  p = row("activation_tau", "first-order lag of the applied ankle moment (activation dynamics): time constant; 0 = none", "s",
          [](ModelOptions& o) -> double& { return o.activation_tau; });
  p.range = ValueRange{0.0, 0.5, false, false};
  p.extension = extension("activation_lag", "the applied moment lags the measured one by a first-order activation lag (time constant tau)",
                          "tau_ms", 1e-3, "ms", 0.0, 150.0, false, 5.0, false);
  p.extension = beyond(p.extension, 0.0, 500.0);  // p.range: 0.5 s
  t.push_back(p);
  p = row("contact.heel.pad_n", "heel spheres: normal force exponent, the force at model.contact.heel.pad_depth (3 mm) kept; 0 = contact.heel.n",
          "1", [](ModelOptions& o) -> double& { return o.heel_pad_n; });
  p.range = ValueRange{0.0, 3.0, false, false};  // and not in (0, 1): model_option_problems
  p.extension = extension("heel_pad_exponent", "the heel pad's force-penetration curve has another exponent (the same force at contact.heel.pad_depth)", "n",
                          1.0, "1", 1.0, 3.0, false, 0.1, false);
  // No profile past [1, 3]: the model takes no exponent above 3 (p.range) nor in (0, 1).
  p.extension.off_value = [](const Extension&, const ModelOptions& o) { return o.heel_pad_n != 0.0 ? o.heel_pad_n : o.heel.n; };
  t.push_back(p);
  p = row("foot.heel_drop", "stance foot: heel sphere lowered relative to the forefoot (a shoe's heel-to-forefoot drop, + heel thicker)",
          "m", [](ModelOptions& o) -> double& { return o.foot_heel_drop; });
  p.range = ValueRange{-0.03, 0.05, false, false};
  p.extension = extension("heel_drop", "the heel sits lower than the forefoot by more than assumed (a shoe's drop, + heel thicker)",
                          "drop_mm", 1e-3, "mm", -20.0, 20.0, false, 1.0, false);
  p.extension = beyond(p.extension, -30.0, 30.0);  // p.range: -30 to 50 mm
  t.push_back(p);
  p = row("alpha", "scale of the measured ankle moment", "1", [](ModelOptions& o) -> double& { return o.alpha; });
  p.range = kNonNegative;
  t.push_back(source(p, 0.85));

  // Nuisance parameters: the stance ankle's heel-strike state and the stance foot's geometry.
  t.push_back(row("initial.ankle", "stance ankle's initial angle: offset from the measured", "rad",
                  [](ModelOptions& o) -> double& { return o.initial_ankle_offset; }));
  t.push_back(row("initial.ankle_velocity", "stance ankle's initial angular velocity: offset from the measured", "rad/s",
                  [](ModelOptions& o) -> double& { return o.initial_ankle_velocity_offset; }));
  t.push_back(row("foot.heel.dx", "stance foot: heel sphere moved along the sole (+ forward)", "m",
                  [](ModelOptions& o) -> double& { return o.foot_heel_dx; }));
  t.push_back(row("foot.metatarsal.dx", "stance foot: metatarsal sphere and joint moved along the sole (+ forward)", "m",
                  [](ModelOptions& o) -> double& { return o.foot_metatarsal_dx; }));
  t.push_back(row("foot.toe.dlength", "stance foot: toe length change (+ longer)", "m",
                  [](ModelOptions& o) -> double& { return o.foot_toe_dlength; }));
  t.push_back(row("segment.thigh.dlength", "both thighs: length change from the trial's (+ longer)", "m",
                  [](ModelOptions& o) -> double& { return o.thigh_dlength; }));
  t.push_back(row("segment.shank.dlength", "both shanks: length change from the trial's (+ longer)", "m",
                  [](ModelOptions& o) -> double& { return o.shank_dlength; }));

  // Smooth corrections of driven angles (ModelOptions::kinematic_correction), for the coordinates a lab
  // measures least well relative to the ground: the pelvis tilt, the trunk, the hips and knees.
  kinematic_rows<core::gait::kPelvisRot>(t);
  kinematic_rows<core::gait::kLumbar>(t);
  kinematic_rows<core::gait::kHipR>(t);
  kinematic_rows<core::gait::kKneeR>(t);
  kinematic_rows<core::gait::kHipL>(t);
  kinematic_rows<core::gait::kKneeL>(t);

  for (auto& r : t)
    if (r.is_extension()) r.extension.parameter.parameter = r.name;
  return t;
}
}  // namespace

bool ValueRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lower_open ? !(v > lower) : !(v >= lower)) return false;
  if (upper_open ? !(v < upper) : !(v <= upper)) return false;
  return true;
}

std::string ValueRange::text() const {
  const bool lo = std::isfinite(lower), hi = std::isfinite(upper);
  if (!lo && !hi) return "a finite number";
  if (lo && !hi) return std::string("a number ") + (lower_open ? "> " : ">= ") + value_text(lower);
  if (!lo) return std::string("a number ") + (upper_open ? "< " : "<= ") + value_text(upper);
  return std::string("a number in ") + (lower_open ? "(" : "[") + value_text(lower) + ", " + value_text(upper) + (upper_open ? ")" : "]");
}

std::string value_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.15g", v);
  if (std::strtod(b, nullptr) != v) std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::vector<ValueProblem> model_option_problems(const ModelOptions& o, const std::string& stance_side) {
  std::vector<ValueProblem> out;
  auto check = [&](const std::string& key, double v, const ValueRange& r) {
    if (!r.contains(v)) out.push_back({key, r.text(), value_text(v)});
  };
  for (const auto& p : parameter_table()) check("model." + p.name, p.get(o), p.range);
  // The model's options that are not fit parameters.
  // Between off and the law's smallest exponent: a force law whose stiffness grows without bound at contact.
  if (o.heel_pad_n > 0.0 && o.heel_pad_n < 1.0)
    out.push_back({"model.contact.heel.pad_n", "0 (off: contact.heel.n) or a number in [1, 3]", value_text(o.heel_pad_n)});
  check("model.output_dt", o.output_dt, ValueRange{0.0, 1.0, true, false});
  check("model.smoothing_deg", o.smoothing_deg, kNonNegative);
  check("model.contact.heel.pad_depth", o.heel_pad_depth, ValueRange{0.0, 0.05, true, false});
  check("model.end_trim", o.end_trim, kNonNegative);
  check("model.initial_window", o.initial_window, kNonNegative);
  for (const auto& [group, c] : {std::pair<const char*, const core::ContactParams*>{"heel", &o.heel}, {"forefoot", &o.forefoot}}) {
    // Floors on the impact and tangential reference velocities: they divide.
    check(std::string("model.contact.") + group + ".v_impact_min", c->v_impact_min, kPositive);
    check(std::string("model.contact.") + group + ".vT_ref_min", c->vT_ref_min, kPositive);
  }
  const core::IntegratorOptions& in = o.integrator;
  check("model.integrator.rtol", in.rtol, ValueRange{0.0, 1.0, true, true});
  check("model.integrator.atol", in.atol, kPositive);
  check("model.integrator.atol_tangential", in.atol_tangential, kPositive);
  check("model.integrator.max_step", in.max_step, kNonNegative);
  if (in.max_steps < 100) out.push_back({"model.integrator.max_steps", "a whole number >= 100", std::to_string(in.max_steps)});
  if (in.max_events < 1) out.push_back({"model.integrator.max_events", "a whole number >= 1", std::to_string(in.max_events)});
  // Free coordinates: known names (the stance side may be written as *), and a stance ankle among them:
  // a driven stance ankle follows the measured angle, and the fit would report a perfect 0 deg.
  bool ankle = false;
  for (const auto& f : o.free_coordinates) {
    std::string r = f, l = f;
    if (const auto star = f.find('*'); star != std::string::npos) {
      r.replace(star, 1, "r");
      l.replace(star, 1, "l");
    }
    const auto& names = core::gait::kCoordinateNames;
    const bool known = std::find(names.begin(), names.end(), r) != names.end() && std::find(names.begin(), names.end(), l) != names.end();
    if (!known) {
      std::vector<std::string> all(names.begin(), names.end());
      all.push_back("ankle_*");
      all.push_back("mtp_*");
      out.push_back({"model.free", "coordinate names (did you mean '" + closest_name(f, all) + "'?)", "'" + f + "'"});
    }
    if (stance_side.empty() ? (r == "ankle_r" || l == "ankle_l") : (stance_side == "r" ? r == "ankle_r" : l == "ankle_l")) ankle = true;
  }
  if (!ankle) {
    std::string list;
    for (const auto& f : o.free_coordinates) list += (list.empty() ? "" : ", ") + f;
    const std::string which = stance_side.empty() ? "the stance ankle (ankle_*, ankle_r or ankle_l)"
                                                  : "the stance ankle (ankle_* or ankle_" + stance_side + ": the trial's stance side is " + stance_side + ")";
    out.push_back({"model.free", "a list with " + which + ": a driven stance ankle follows the measured angle and fits nothing",
                   "[" + list + "]"});
  }
  return out;
}

void ParameterInfo::set(ModelOptions& o, double value) const {
  field(o) = value;
  if (switches_on) o.*switches_on = true;
}

double ParameterInfo::get(const ModelOptions& o) const { return field(const_cast<ModelOptions&>(o)); }

const std::vector<ParameterInfo>& parameter_table() {
  static const std::vector<ParameterInfo> table = make_table();
  return table;
}

const ParameterInfo* find_parameter(const std::string& name) {
  for (const auto& p : parameter_table())
    if (p.name == name) return &p;
  return nullptr;
}

ParameterBinding::ParameterBinding(const std::vector<std::string>& names) {
  rows_.reserve(names.size());
  for (const auto& n : names) {
    const ParameterInfo* p = find_parameter(n);
    if (!p) throw std::invalid_argument("unknown parameter '" + n + "'");
    rows_.push_back(p);
  }
}

void ParameterBinding::apply(ModelOptions& o, const std::vector<double>& values) const {
  for (std::size_t i = 0; i < rows_.size(); ++i) rows_[i]->set(o, values[i]);
}

const std::vector<Extension>& extension_catalogue() {
  static const std::vector<Extension> cat = [] {
    std::vector<Extension> v;
    for (const auto& p : parameter_table())
      if (p.is_extension()) v.push_back(p.extension);
    return v;
  }();
  return cat;
}

const Extension& find_extension(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& e : extension_catalogue()) {
    if (e.name == name) return e;
    names.push_back(e.name);
  }
  throw std::invalid_argument("unknown extension '" + name + "' (did you mean '" + closest_name(name, names) + "'?)");
}

double extension_off_value(const Extension& e, const ModelOptions& base) {
  if (e.off_value) return e.off_value(e, base);
  return get_parameter(base, e.parameter.parameter) / e.parameter.to_model;
}

void enable_extension(ModelOptions& o, const Extension& e, double user_value) {
  apply_parameter(o, e.parameter.parameter, user_value * e.parameter.to_model);
}

bool extension_enabled(const ModelOptions& o, const Extension& e) {
  if (e.enabled) return e.enabled(o);
  return get_parameter(o, e.parameter.parameter) != 0.0;
}

}  // namespace gaitid::identify
