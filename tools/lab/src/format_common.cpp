#include "format_common.hpp"

#include <filesystem>

#include "lab_util.hpp"

namespace gaitid::lab::detail {

namespace fs = std::filesystem;

std::string must_file(const SpecContext& cx, const TrialSpec& s, const std::string& role) {
  auto it = s.files.find(role);
  if (it == s.files.end()) cx.fail("trial.files." + role, "required for format " + s.format);
  if (!fs::exists(it->second)) cx.fail("trial.files." + role, "'" + it->second + "' does not exist");
  return it->second;
}

void apply_subject(const TrialSpec& s, core::Anthropometry& a) {
  a.mass = s.mass;
  a.height = s.height;
  if (s.thigh_length > 0) a.thigh_length = s.thigh_length;
  if (s.shank_length > 0) a.shank_length = s.shank_length;
  if (s.hat_length > 0) a.hat_length = s.hat_length;
}

void describe_subject(const core::Anthropometry& a, TrialSummary* sum) {
  if (!sum) return;
  const double H = a.height;
  sum->facts.push_back({"subject", "mass " + fmt(a.mass) + " kg, height " + fmt(H) + " m"});
  sum->facts.push_back({"segments", "thigh " + fixed3(a.thigh_length > 0 ? a.thigh_length : 0.245 * H) + " m, shank " +
                                        fixed3(a.shank_length > 0 ? a.shank_length : 0.246 * H) + " m, HAT " +
                                        fixed3(a.hat_length > 0 ? a.hat_length : 0.288 * H) + " m"});
  for (const auto& [side, f] : {std::pair<std::string, const core::FootGeometry*>{"r", &a.foot_r}, {"l", &a.foot_l}})
    sum->facts.push_back({"spheres_" + side, "heel (" + fixed3(f->heel.x()) + ", " + fixed3(f->heel.y()) + ") r " +
                                                 fixed3(f->heel_radius) + "; metatarsal (" + fixed3(f->metatarsal.x()) + ", " +
                                                 fixed3(f->metatarsal.y()) + ") r " + fixed3(f->metatarsal_radius) +
                                                 "; toe length " + fixed3(f->toe_length) + " r " + fixed3(f->toe_radius) + " m"});
}

}  // namespace gaitid::lab::detail
