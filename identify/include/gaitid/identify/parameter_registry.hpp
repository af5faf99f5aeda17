#pragma once
/// \file parameter_registry.hpp
/// The one table of fit parameters (src/parameter_registry.cpp), in the style of MuJoCo's model
/// fields: per parameter its name, where it acts, its unit (SI), its default transform, the source
/// study's hand-tuned value, the model switch it turns on and, for a catalogue extension, how the
/// diagnosis refits it. Everything else is derived from it: the known names, validation and
/// did-you-mean, apply/get on ModelOptions, the report's hand-tuned column, the config's `model.<name>`
/// keys and the diagnosis catalogue. A name is resolved to its row once (ParameterBinding, per
/// Objective and trial) and applied through the row's field accessor on every evaluation.
///
/// To add a parameter: a ModelOptions field (forward_model.hpp), its effect (forward_model.cpp), and a
/// row here. To make it a catalogue extension: fill the row's `extension`.
#include <limits>
#include <string>
#include <vector>

#include "gaitid/identify/forward_model.hpp"

namespace gaitid::identify {

/// A catalogue extension's one fitted parameter, in the unit the diagnosis reports (deg, ms, mm, ...).
struct ExtensionParameter {
  std::string key;          ///< the reported key, e.g. "delay_ms" (and the deprecated extensions.<name>.<key>)
  std::string parameter;    ///< the registry parameter, e.g. "moment_delay"
  double to_model = 1.0;    ///< model value = user value * to_model
  std::string unit;         ///< the user unit
  double lower = 0, upper = 0;  ///< the profile's coarse grid spans these (user units)
  /// How far the profile may go past lower/upper where it has not crossed its interval's line there
  /// (user units; the grid's own bounds where the model allows nothing beyond): a truth above the grid
  /// (AFO damping 12 against a grid to 10) gets its interval instead of one cut at the grid's end.
  double outer_lower = 0, outer_upper = 0;
  bool log_scale = false;
  double probe = 0.0;       ///< step for the sensitivity (score test), user units: added (linear) or a factor (log)
};

/// A further key of an extension (user units), e.g. midfoot_contact's radius_mm.
struct ExtensionKey {
  std::string key, parameter;
  double to_model = 1.0;
  std::string unit;
};

/// A named model element that the baseline lacks. Every entry has one fitted parameter, so the
/// likelihood-ratio test has one degree of freedom and Delta BIC pays ln(n) for it.
struct Extension {
  std::string name, description;
  ExtensionParameter parameter;
  bool needs_afo = false;   ///< only meaningful when the AFO is worn
  std::vector<ExtensionKey> extra_keys;
  /// The user value that leaves the baseline unchanged; null: the parameter's current value.
  double (*off_value)(const Extension& e, const ModelOptions& o) = nullptr;
  /// Whether these options already have it; null: the parameter's value is not 0.
  bool (*enabled)(const ModelOptions& o) = nullptr;
  /// A baseline parameter whose meaning it changes (afo_bilinear: afo.k becomes the dorsiflexion side
  /// only); the diagnosis' range of that parameter over the candidates (RobustRange) leaves it out.
  std::string redefines;
};

/// The values a quantity may physically take, checked before the first simulation (identify::
/// model_option_problems, identify::validate): every bound optional, each end open or closed; a value
/// outside, NaN or infinite is an error that names the key, this range and what was found.
struct ValueRange {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false, upper_open = false;
  bool contains(double v) const;
  /// "a finite number", "a number > 0", "a number in (0, 1]", ...
  std::string text() const;
};

/// One row of the table.
struct ParameterInfo {
  std::string name;               ///< e.g. contact.heel.cN, afo.k, moment_delay
  std::string acts_on;            ///< where it acts, one line
  std::string unit;               ///< SI unit of the value
  double& (*field)(ModelOptions& o) = nullptr;  ///< the ModelOptions field it sets
  bool ModelOptions::*switches_on = nullptr;    ///< set true when the parameter is applied (afo, midfoot); may be null
  bool log_default = false;       ///< `parameters.<name>.log` when a config does not say (stiffnesses: true)
  bool has_source_value = false;  ///< the source study tuned it by hand
  double source_value = 0.0;      ///< that value
  Extension extension;            ///< name empty: not a catalogue extension
  ValueRange range;               ///< physically meaningful values (e in (0, 1], cN > 0, k >= 0, ...)

  void set(ModelOptions& o, double value) const;
  double get(const ModelOptions& o) const;
  bool is_extension() const { return !extension.name.empty(); }
};

/// Every parameter, in table order (the order the catalogue and the known names follow).
const std::vector<ParameterInfo>& parameter_table();
/// The row of a name without a trial suffix, or nullptr.
const ParameterInfo* find_parameter(const std::string& name);

/// Names resolved to their rows once; applies values by field, in the given order.
class ParameterBinding {
 public:
  ParameterBinding() = default;
  /// Throws std::invalid_argument("unknown parameter 'x'") for a name not in the table.
  explicit ParameterBinding(const std::vector<std::string>& names);
  void apply(ModelOptions& options, const std::vector<double>& values) const;
  std::size_t size() const { return rows_.size(); }
  const std::vector<const ParameterInfo*>& rows() const { return rows_; }

 private:
  std::vector<const ParameterInfo*> rows_;
};

/// One value out of range: the key (model.<name>, model.integrator.rtol, ...), what was expected and
/// what was found.
struct ValueProblem {
  std::string key, expected, found;
  std::string text() const { return key + ": expected " + expected + ", found " + found; }
};

/// Every model value that is not physically meaningful or cannot be integrated: the parameters'
/// values against their rows' ranges, the contact floors, the integrator's tolerances and budgets,
/// output_dt, the trims and windows, and the free-coordinate list (known names, the stance ankle free:
/// ankle_<stance_side>, or either ankle while the side is not known yet). Empty when the options can be
/// simulated. The config reader reports them with its file; StanceModel throws the first as
/// std::invalid_argument.
std::vector<ValueProblem> model_option_problems(const ModelOptions& options, const std::string& stance_side = "");

/// "1.5", "nan", "-inf": a number as a message shows it (shortest round-trip form).
std::string value_text(double v);

/// afo_damping, afo_neutral_angle, afo_bilinear, metatarsal_damping, midfoot_contact, moment_delay,
/// ground_offset, activation_lag, heel_pad_exponent, heel_drop: the rows with an extension, in table order.
const std::vector<Extension>& extension_catalogue();
/// The entry of that name; throws std::invalid_argument naming the closest valid one.
const Extension& find_extension(const std::string& name);
/// The user value that leaves the baseline model unchanged (the start of a warm refit).
double extension_off_value(const Extension& e, const ModelOptions& base);
/// Switch an extension on with a value in user units (e.g. delay_ms = 20).
void enable_extension(ModelOptions& options, const Extension& e, double user_value);
/// Whether an extension is already part of these options (then it is not a candidate).
bool extension_enabled(const ModelOptions& options, const Extension& e);

}  // namespace gaitid::identify
