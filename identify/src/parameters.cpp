#include "gaitid/identify/parameters.hpp"

#include "gaitid/identify/parameter_registry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gaitid::identify {

const std::vector<std::string>& known_parameter_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& p : parameter_table()) v.push_back(p.name);
    return v;
  }();
  return names;
}

namespace {
/// The malformed-suffix message for `name`, or "" (a name without '@', or with '@' and an index).
std::string suffix_error(const std::string& name) {
  const auto at = name.rfind('@');
  if (at == std::string::npos) return "";
  const std::string digits = name.substr(at + 1);
  if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
    return "expected a trial index after '@' (e.g. initial.ankle@0), found '" + digits + "'";
  return "";
}
}  // namespace

std::string split_trial_suffix(const std::string& name, int* trial) {
  if (trial) *trial = -1;
  const std::string bad = suffix_error(name);
  if (!bad.empty()) throw std::invalid_argument("parameters." + name + ": " + bad);
  const auto at = name.rfind('@');
  if (at == std::string::npos) return name;
  if (trial) *trial = std::stoi(name.substr(at + 1));
  return name.substr(0, at);
}

std::string parameter_name_error(const std::string& name) {
  const std::string bad = suffix_error(name);
  if (!bad.empty()) return bad;
  const auto& known = known_parameter_names();
  const std::string base = split_trial_suffix(name);
  if (std::find(known.begin(), known.end(), base) != known.end()) return "";
  return "unknown parameter (did you mean '" + closest_name(base, known) + "'?)";
}

std::string closest_name(const std::string& name, const std::vector<std::string>& candidates) {
  auto dist = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t bd = static_cast<std::size_t>(-1);
  for (const auto& c : candidates) {
    const std::size_t d = dist(name, c);
    if (d < bd) { bd = d; best = c; }
  }
  return best;
}

std::vector<double> TrialSubset::values(const std::vector<double>& full) const {
  std::vector<double> v;
  v.reserve(kept.size());
  for (std::size_t i : kept) v.push_back(full.at(i));
  return v;
}

TrialSubset leave_trial_out(const std::vector<ParameterSpec>& specs, std::size_t left_out) {
  TrialSubset out;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    int trial = -1;
    const std::string base = split_trial_suffix(specs[i].name, &trial);
    if (trial >= 0 && static_cast<std::size_t>(trial) == left_out) continue;
    ParameterSpec s = specs[i];
    if (trial >= 0 && static_cast<std::size_t>(trial) > left_out) s.name = base + "@" + std::to_string(trial - 1);
    out.specs.push_back(std::move(s));
    out.kept.push_back(i);
  }
  return out;
}

TrialSubset shared_parameters(const std::vector<ParameterSpec>& specs) {
  TrialSubset out;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    int trial = -1;
    split_trial_suffix(specs[i].name, &trial);
    if (trial >= 0) continue;
    out.specs.push_back(specs[i]);
    out.kept.push_back(i);
  }
  return out;
}

void validate(const std::vector<ParameterSpec>& specs) {
  for (const auto& s : specs) {
    const std::string who = "parameters." + s.name;
    if (const std::string e = parameter_name_error(s.name); !e.empty()) throw std::invalid_argument(who + ": " + e);
    if (!std::isfinite(s.lower) || !std::isfinite(s.upper) || !std::isfinite(s.initial))
      throw std::invalid_argument(who + ": bounds and initial value must be finite numbers");
    if (s.lower > s.upper)
      throw std::invalid_argument(who + ": lower bound " + std::to_string(s.lower) + " is above the upper bound " +
                                  std::to_string(s.upper));
    if (s.initial < s.lower || s.initial > s.upper)
      throw std::invalid_argument(who + ": initial value " + std::to_string(s.initial) + " lies outside its bounds [" +
                                  std::to_string(s.lower) + ", " + std::to_string(s.upper) + "]");
    if (s.log_scale && !(s.lower > 0.0))
      throw std::invalid_argument(who + ": log scale needs a lower bound > 0, found " + std::to_string(s.lower));
    if (!s.fixed && !(s.upper > s.lower))
      throw std::invalid_argument(who + ": a free parameter needs lower < upper, found both " + std::to_string(s.lower));
  }
  for (std::size_t i = 0; i < specs.size(); ++i)
    for (std::size_t j = i + 1; j < specs.size(); ++j)
      if (specs[i].name == specs[j].name) throw std::invalid_argument("parameters." + specs[i].name + ": declared twice");
}

ParameterTransform::ParameterTransform(std::vector<ParameterSpec> specs) : specs_(std::move(specs)) {
  validate(specs_);
  for (std::size_t i = 0; i < specs_.size(); ++i)
    if (!specs_[i].fixed) free_.push_back(static_cast<int>(i));
}

std::vector<double> ParameterTransform::to_values(const std::vector<double>& u) const {
  std::vector<double> v(specs_.size());
  for (std::size_t i = 0; i < specs_.size(); ++i) v[i] = specs_[i].initial;
  for (std::size_t k = 0; k < free_.size(); ++k)
    v[static_cast<std::size_t>(free_[k])] = value_at(static_cast<int>(k), std::clamp(u[k], 0.0, 1.0));
  return v;
}

double ParameterTransform::value_at(int k, double u) const {
  const ParameterSpec& s = specs_[static_cast<std::size_t>(free_[static_cast<std::size_t>(k)])];
  const double v = s.log_scale ? std::exp(std::log(s.lower) + u * (std::log(s.upper) - std::log(s.lower)))
                               : s.lower + u * (s.upper - s.lower);
  // Inside the box the value stays inside the bounds: exp(log) round-off at u = 1 gave 1e8 (1 + eps)
  // for an upper bound of 1e8, which a new transform started there refused as outside its bounds.
  if (u >= 0.0 && u <= 1.0) return std::clamp(v, s.lower, s.upper);
  return v;
}

std::vector<double> ParameterTransform::to_unit(const std::vector<double>& values) const {
  std::vector<double> u(free_.size());
  for (std::size_t k = 0; k < free_.size(); ++k) {
    const ParameterSpec& s = specs_[static_cast<std::size_t>(free_[k])];
    const double x = values[static_cast<std::size_t>(free_[k])];
    u[k] = s.log_scale ? (std::log(x) - std::log(s.lower)) / (std::log(s.upper) - std::log(s.lower))
                       : (x - s.lower) / (s.upper - s.lower);
  }
  return u;
}

std::vector<double> ParameterTransform::initial_unit() const {
  std::vector<double> v(specs_.size());
  for (std::size_t i = 0; i < specs_.size(); ++i) v[i] = specs_[i].initial;
  return to_unit(v);
}

double ParameterTransform::dvalue_du(int k, double u) const {
  const ParameterSpec& s = specs_[static_cast<std::size_t>(free_[static_cast<std::size_t>(k)])];
  if (!s.log_scale) return s.upper - s.lower;
  const double L = std::log(s.upper) - std::log(s.lower);
  return std::exp(std::log(s.lower) + u * L) * L;
}

}  // namespace gaitid::identify
