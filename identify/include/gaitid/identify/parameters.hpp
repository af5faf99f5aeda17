#pragma once
/// \file parameters.hpp
/// Declared parameters and the transformation to the optimizer's space (log for stiffnesses).
#include <cstddef>
#include <string>
#include <vector>

namespace gaitid::identify {

struct ParameterSpec {
  std::string name;     ///< e.g. contact.heel.cN, afo.k, alpha
  double initial = 0.0;
  double lower = 0.0, upper = 0.0;
  bool fixed = false;
  bool log_scale = false;
};

/// The known parameter names, for validation and "did you mean" suggestions.
const std::vector<std::string>& known_parameter_names();
/// A parameter name may end in "@j" (j = 0, 1, ...): it then applies to the j-th trial of a fit only,
/// e.g. initial.ankle@2, the heel-strike offset of one stride of several. Returns the name without the
/// suffix and sets *trial to j (-1 without one); throws std::invalid_argument for a malformed suffix.
std::string split_trial_suffix(const std::string& name, int* trial = nullptr);
/// What is wrong with a parameter name, with or without a trial suffix: "" for a known one, else
/// "unknown parameter (did you mean '...'?)" or the malformed suffix. Callers prefix where it came from.
std::string parameter_name_error(const std::string& name);
/// Closest known name by edit distance.
std::string closest_name(const std::string& name, const std::vector<std::string>& candidates);
/// Throws std::invalid_argument naming the parameter and the problem (bounds, initial, log <= 0, unknown name).
void validate(const std::vector<ParameterSpec>& specs);

/// The parameters of a multi-trial fit that act on a subset of its trials, each per-trial one
/// (name@j) renumbered to its trial's place in the subset; kept[k] is the index in the full list of
/// specs[k]. values() picks the subset's entries of a full value vector.
struct TrialSubset {
  std::vector<ParameterSpec> specs;
  std::vector<std::size_t> kept;
  std::vector<double> values(const std::vector<double>& full) const;
};
/// The fit without its trial `left_out`: the shared parameters and the per-trial ones of the other
/// trials, those of later trials renumbered (name@i, i > left_out, becomes name@(i-1)).
TrialSubset leave_trial_out(const std::vector<ParameterSpec>& specs, std::size_t left_out);
/// The shared parameters alone (no name@j): what applies to trials outside the fit (held-out trials
/// take the model's own value of every per-trial parameter).
TrialSubset shared_parameters(const std::vector<ParameterSpec>& specs);

/// Maps the free parameters to and from the unit box the optimizer searches: u in [0,1] per
/// free parameter, linear or logarithmic between the bounds.
class ParameterTransform {
 public:
  explicit ParameterTransform(std::vector<ParameterSpec> specs);
  int n_free() const { return static_cast<int>(free_.size()); }
  const std::vector<ParameterSpec>& specs() const { return specs_; }
  const std::vector<int>& free_indices() const { return free_; }
  /// Full parameter vector (all specs, fixed at their initial value) from unit coordinates.
  std::vector<double> to_values(const std::vector<double>& u) const;
  std::vector<double> to_unit(const std::vector<double>& values) const;
  std::vector<double> initial_unit() const;
  /// Value of free parameter k at unit coordinate u (not clamped: intervals may reach past a bound).
  double value_at(int k, double u) const;
  /// d value / d u of free parameter k at u_k (for the delta method).
  double dvalue_du(int k, double u) const;
 private:
  std::vector<ParameterSpec> specs_;
  std::vector<int> free_;
};

}  // namespace gaitid::identify
