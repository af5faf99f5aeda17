#include "gaitid/lab/gatk2d_data.hpp"

#include <cmath>
#include <limits>

namespace gaitid::lab {

bool add_gatk2d_marker(const io::Table& raw, const std::string& label, double floor_y, SagittalMarkers& m) {
  if (!raw.has(label + ".PosX") || !raw.has(label + ".PosY")) return false;
  const auto& x = raw[label + ".PosX"];
  const auto& y = raw[label + ".PosY"];
  auto& p = m.points[label];
  p.clear();
  for (std::size_t i = 0; i < x.size(); ++i) p.emplace_back(x[i], y[i] - floor_y);
  return true;
}

std::string gatk2d_marker_names(const io::Table& raw) {
  std::string have;
  for (const auto& n : raw.names)
    if (n.size() > 5 && n.compare(n.size() - 5, 5, ".PosX") == 0) have += (have.empty() ? "" : ", ") + n.substr(0, n.size() - 5);
  return have;
}

Gatk2dPlate gatk2d_plate(const io::Table& raw, const std::string& plate, double floor_y) {
  Gatk2dPlate p;
  p.fx = raw[plate + ".ForX"];
  p.fy = raw[plate + ".ForY"];
  const auto& mz = raw[plate + ".MomZ"];
  p.cop_x.assign(p.fy.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < p.fy.size(); ++i)
    if (std::abs(p.fy[i]) > 1e-6) p.cop_x[i] = (mz[i] + floor_y * p.fx[i]) / p.fy[i];
  return p;
}

double height_from_leg(const SagittalMarkers& m, const std::string& hip, const std::string& knee, const std::string& ankle) {
  return 0.5 * (mean_distance(m, hip, knee) / 0.245 + mean_distance(m, knee, ankle) / 0.246);
}

}  // namespace gaitid::lab
