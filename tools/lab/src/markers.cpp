#include "gaitid/lab/markers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gaitid::lab {

namespace {

using Eigen::Vector2d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> split_role(const std::string& role) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : role) {
    if (c == '+') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool finite(const Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

double wrap(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

// Absolute segment angles (see the header).
double down_angle(const Vector2d& from, const Vector2d& to) {
  const Vector2d d = to - from;
  return std::atan2(d.x(), -d.y());
}
double up_angle(const Vector2d& from, const Vector2d& to) {
  const Vector2d d = to - from;
  return std::atan2(-d.x(), d.y());
}
double line_angle(const Vector2d& from, const Vector2d& to) {
  const Vector2d d = to - from;
  return std::atan2(d.y(), d.x());
}

}  // namespace

void SagittalMarkers::validate() const {
  for (std::size_t i = 1; i < time.size(); ++i)
    if (!(time[i] > time[i - 1]))
      throw std::invalid_argument("markers: time must increase strictly, t[" + std::to_string(i) + "] = " +
                                  std::to_string(time[i]) + " after " + std::to_string(time[i - 1]));
  for (const auto& [name, v] : points)
    if (v.size() != time.size())
      throw std::invalid_argument("markers: '" + name + "' has " + std::to_string(v.size()) + " samples, time has " +
                                  std::to_string(time.size()));
}

bool SagittalMarkers::has(const std::string& role) const {
  const auto names = split_role(role);
  if (names.empty()) return false;
  for (const auto& n : names)
    if (!points.count(n)) return false;
  return true;
}

std::vector<Vector2d> SagittalMarkers::trajectory(const std::string& role) const {
  const auto names = split_role(role);
  if (names.empty()) throw std::invalid_argument("markers: empty marker role");
  std::vector<Vector2d> out(time.size(), Vector2d::Zero());
  for (const auto& n : names) {
    auto it = points.find(n);
    if (it == points.end()) {
      std::string have;
      for (const auto& [k, v] : points) have += (have.empty() ? "" : ", ") + k;
      throw std::invalid_argument("markers: marker '" + n + "' is missing (the markers are: " + have + ")");
    }
    if (it->second.size() != time.size())
      throw std::invalid_argument("markers: '" + n + "' has " + std::to_string(it->second.size()) +
                                  " samples, time has " + std::to_string(time.size()));
    for (std::size_t i = 0; i < time.size(); ++i) out[i] += it->second[i];
  }
  for (auto& p : out) p /= static_cast<double>(names.size());
  return out;
}

const LegMarkerRoles& MarkerRoles::side(const std::string& s) const {
  if (s == "r") return right;
  if (s == "l") return left;
  throw std::invalid_argument("marker roles: side must be r or l, found '" + s + "'");
}

MarkerRoles MarkerRoles::gatk_2d() {
  MarkerRoles r;
  r.right = {"RGTRO", "RLEK", "RLM", "RHEE", "RMT5", ""};
  r.shoulders = "RSHO";
  return r;
}

MarkerRoles MarkerRoles::opensim_subject01() {
  MarkerRoles r;
  r.right = {"R.HJC", "R.KJC", "R.AJC", "R.Heel", "R.Toe.Lat+R.Toe.Med", "R.Toe.Tip"};
  r.left = {"L.HJC", "L.KJC", "L.AJC", "L.Heel", "L.Toe.Lat+L.Toe.Med", "L.Toe.Tip"};
  r.shoulders = "R.Acromium+L.Acromium";
  return r;
}

AngleOptions AngleOptions::for_model(const core::Anthropometry& a) {
  AngleOptions o;
  o.lumbar_height = a.lumbar_height;
  for (int side = 0; side < 2; ++side) {
    const core::FootGeometry& f = side == 0 ? a.foot_r : a.foot_l;
    Foot& out = side == 0 ? o.right : o.left;
    const Vector2d heel_c = f.heel + Vector2d(0, f.heel_radius), met_c = f.metatarsal + Vector2d(0, f.metatarsal_radius);
    out.foot_line_angle = line_angle(heel_c, met_c);
    out.toe_line_angle = std::atan2(f.toe_radius - f.metatarsal_radius, f.toe_length);
  }
  return o;
}

MarkerAngles joint_angles(const SagittalMarkers& m, const MarkerRoles& roles, const AngleOptions& opt) {
  m.validate();
  using namespace core::gait;
  const std::size_t n = m.time.size();
  MarkerAngles out;
  out.time = m.time;
  auto traj = [&](const std::string& role) { return m.trajectory(role); };
  auto set = [&](int coord, std::vector<double> v) { out.coordinates[kCoordinateNames[coord]] = std::move(v); };
  const bool hip_r = m.has(roles.right.hip), hip_l = m.has(roles.left.hip);
  // Pelvis position: the hip centre, or the mid-point of both (PELO).
  std::vector<Vector2d> pelo;
  if (hip_r && hip_l) {
    const auto a = traj(roles.right.hip), b = traj(roles.left.hip);
    pelo.resize(n);
    for (std::size_t i = 0; i < n; ++i) pelo[i] = 0.5 * (a[i] + b[i]);
  } else if (hip_r || hip_l) {
    pelo = traj(hip_r ? roles.right.hip : roles.left.hip);
  }
  if (!pelo.empty()) {
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = pelo[i].x(), y[i] = pelo[i].y();
    set(kPelvisTx, x);
    set(kPelvisTy, y);
    set(kPelvisRot, std::vector<double>(n, 0.0));
  } else {
    out.not_computed.push_back(kCoordinateNames[kPelvisTx]);
    out.not_computed.push_back(kCoordinateNames[kPelvisTy]);
    out.not_computed.push_back(kCoordinateNames[kPelvisRot]);
  }
  if (!pelo.empty() && m.has(roles.shoulders)) {
    const auto sh = traj(roles.shoulders);
    std::vector<double> v(n, kNaN);
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2d pin = pelo[i] + Vector2d(0.0, opt.lumbar_height);
      if (finite(pin) && finite(sh[i])) v[i] = up_angle(pin, sh[i]);
    }
    set(kLumbar, v);
  } else {
    out.not_computed.push_back(kCoordinateNames[kLumbar]);
  }
  for (int side = 0; side < 2; ++side) {
    const LegMarkerRoles& r = side == 0 ? roles.right : roles.left;
    const int base = side == 0 ? kHipR : kHipL;
    const AngleOptions::Foot& fo = side == 0 ? opt.right : opt.left;
    std::vector<double> th_thigh(n, kNaN), th_shank(n, kNaN), th_foot(n, kNaN), th_toes(n, kNaN);
    const bool has_thigh = m.has(r.hip) && m.has(r.knee);
    const bool has_shank = m.has(r.knee) && m.has(r.ankle);
    const bool has_foot = m.has(r.heel) && m.has(r.metatarsal);
    const bool has_toes = has_foot && m.has(r.toe_tip);
    if (has_thigh) {
      const auto a = traj(r.hip), b = traj(r.knee);
      for (std::size_t i = 0; i < n; ++i)
        if (finite(a[i]) && finite(b[i])) th_thigh[i] = down_angle(a[i], b[i]);
    }
    if (has_shank) {
      const auto a = traj(r.knee), b = traj(r.ankle);
      for (std::size_t i = 0; i < n; ++i)
        if (finite(a[i]) && finite(b[i])) th_shank[i] = down_angle(a[i], b[i]);
    }
    if (has_foot) {
      const auto a = traj(r.heel), b = traj(r.metatarsal);
      for (std::size_t i = 0; i < n; ++i)
        if (finite(a[i]) && finite(b[i])) th_foot[i] = line_angle(a[i], b[i]) - fo.foot_line_angle;
    }
    if (has_toes) {
      const auto a = traj(r.metatarsal), b = traj(r.toe_tip);
      for (std::size_t i = 0; i < n; ++i)
        if (finite(a[i]) && finite(b[i])) th_toes[i] = line_angle(a[i], b[i]) - fo.toe_line_angle;
    }
    auto diff = [&](const std::vector<double>& child, const std::vector<double>& parent) {
      std::vector<double> v(n, kNaN);
      for (std::size_t i = 0; i < n; ++i)
        if (std::isfinite(child[i]) && std::isfinite(parent[i])) v[i] = wrap(child[i] - parent[i]);
      return v;
    };
    // The pelvis rotation is held at zero (the source), so the hip angle is the thigh's absolute angle.
    if (has_thigh) set(base, th_thigh); else out.not_computed.push_back(kCoordinateNames[base]);
    if (has_thigh && has_shank) set(base + 1, diff(th_shank, th_thigh));
    else out.not_computed.push_back(kCoordinateNames[base + 1]);
    if (has_shank && has_foot) set(base + 2, diff(th_foot, th_shank));
    else out.not_computed.push_back(kCoordinateNames[base + 2]);
    if (has_toes) set(base + 3, diff(th_toes, th_foot));
    else out.not_computed.push_back(kCoordinateNames[base + 3]);
  }
  return out;
}

double mean_distance(const SagittalMarkers& m, const std::string& a, const std::string& b, std::size_t* count) {
  if (count) *count = 0;
  if (!m.has(a) || !m.has(b)) return kNaN;
  const auto pa = m.trajectory(a), pb = m.trajectory(b);
  double sum = 0.0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (finite(pa[i]) && finite(pb[i])) sum += (pb[i] - pa[i]).norm(), ++k;
  if (count) *count = k;
  return k ? sum / static_cast<double>(k) : kNaN;
}

FootFromMarkers foot_geometry(const SagittalMarkers& m, const LegMarkerRoles& r, const core::FootGeometry& fallback,
                              double floor_height) {
  FootFromMarkers out;
  out.foot = fallback;
  if (!(m.has(r.ankle) && m.has(r.heel) && m.has(r.metatarsal))) return out;
  const auto ankle = m.trajectory(r.ankle), heel = m.trajectory(r.heel), met = m.trajectory(r.metatarsal);
  Vector2d heel_f = Vector2d::Zero(), met_f = Vector2d::Zero();
  double heel_min = std::numeric_limits<double>::infinity(), met_min = heel_min;
  std::size_t k = 0;
  for (std::size_t i = 0; i < ankle.size(); ++i) {
    if (finite(heel[i])) heel_min = std::min(heel_min, heel[i].y() - floor_height);
    if (finite(met[i])) met_min = std::min(met_min, met[i].y() - floor_height);
    if (!(finite(ankle[i]) && finite(heel[i]) && finite(met[i]))) continue;
    const double g = line_angle(heel[i], met[i]);
    const double c = std::cos(g), s = std::sin(g);
    auto to_foot = [&](const Vector2d& p) {
      const Vector2d d = p - ankle[i];
      return Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    };
    heel_f += to_foot(heel[i]);
    met_f += to_foot(met[i]);
    ++k;
  }
  out.frames = k;
  if (k == 0 || !(heel_min > 0.0) || !(met_min > 0.0)) return out;
  heel_f /= static_cast<double>(k);
  met_f /= static_cast<double>(k);
  out.foot.heel_radius = heel_min;
  out.foot.metatarsal_radius = met_min;
  out.foot.heel = heel_f - Vector2d(0.0, heel_min);
  out.foot.metatarsal = met_f - Vector2d(0.0, met_min);
  out.heel = out.metatarsal = true;
  if (m.has(r.toe_tip)) {
    const auto toe = m.trajectory(r.toe_tip);
    double toe_min = std::numeric_limits<double>::infinity();
    for (const auto& p : toe)
      if (finite(p)) toe_min = std::min(toe_min, p.y() - floor_height);
    const double d = mean_distance(m, r.metatarsal, r.toe_tip);
    const double dy = toe_min - met_min;
    if (std::isfinite(d) && toe_min > 0.0 && d > std::abs(dy)) {
      out.foot.toe_radius = toe_min;
      // The model puts the toe sphere centre at (toe_length, r_toe - r_met) from the metatarsal centre.
      out.foot.toe_length = std::sqrt(d * d - dy * dy);
      out.toe = true;
    }
  }
  return out;
}

core::Anthropometry anthropometry_from_height(double mass, double H) {
  if (!(mass > 0.0) || !(H > 0.0))
    throw std::invalid_argument("anthropometry: expected mass > 0 and height > 0, found mass = " + std::to_string(mass) +
                                " kg, height = " + std::to_string(H) + " m");
  core::Anthropometry a;
  a.mass = mass;
  a.height = H;
  a.hat_length = 0.288 * H;
  a.thigh_length = 0.245 * H;
  a.shank_length = 0.246 * H;
  const double foot_len = 0.152 * H, span = 0.75 * foot_len;
  core::FootGeometry f;
  f.heel = Vector2d(-0.266 * span, -0.039 * H);
  f.metatarsal = Vector2d(0.734 * span, -0.039 * H);
  f.toe_length = 0.25 * foot_len;
  a.foot_r = a.foot_l = f;
  return a;
}

AnthropometryReport anthropometry_from_markers(const SagittalMarkers& m, const MarkerRoles& roles, double mass,
                                               double H, double floor_height) {
  m.validate();
  AnthropometryReport rep;
  rep.anthropometry = anthropometry_from_height(mass, H);
  core::Anthropometry& a = rep.anthropometry;
  auto length = [&](const char* key, double& field, const std::string& r_a, const std::string& r_b,
                    const std::string& l_a, const std::string& l_b, const char* ratio) {
    const double r = mean_distance(m, r_a, r_b), l = mean_distance(m, l_a, l_b);
    if (std::isfinite(r) && std::isfinite(l)) field = 0.5 * (r + l), rep.source[key] = "markers (mean of r, l)";
    else if (std::isfinite(r)) field = r, rep.source[key] = "markers (r)";
    else if (std::isfinite(l)) field = l, rep.source[key] = "markers (l)";
    else rep.source[key] = ratio;
  };
  length("thigh_length", a.thigh_length, roles.right.hip, roles.right.knee, roles.left.hip, roles.left.knee, "0.245 H");
  length("shank_length", a.shank_length, roles.right.knee, roles.right.ankle, roles.left.knee, roles.left.ankle,
         "0.246 H");
  // HAT: hip centre (PELO when both sides exist) to the gleno-humeral point.
  {
    double d = kNaN;
    if (m.has(roles.shoulders)) {
      if (m.has(roles.right.hip) && m.has(roles.left.hip)) d = mean_distance(m, roles.right.hip + "+" + roles.left.hip, roles.shoulders);
      else if (m.has(roles.right.hip)) d = mean_distance(m, roles.right.hip, roles.shoulders);
      else if (m.has(roles.left.hip)) d = mean_distance(m, roles.left.hip, roles.shoulders);
    }
    if (std::isfinite(d) && d > a.lumbar_height) a.hat_length = d, rep.source["hat_length"] = "markers";
    else rep.source["hat_length"] = "0.288 H";
  }
  const FootFromMarkers fr = foot_geometry(m, roles.right, a.foot_r, floor_height);
  const FootFromMarkers fl = foot_geometry(m, roles.left, a.foot_l, floor_height);
  auto describe = [](const FootFromMarkers& f) {
    if (!f.heel) return std::string("ratios (0.152 H foot, 0.039 H ankle height)");
    return std::string("markers") + (f.toe ? "" : "; toes from ratios (0.25 of 0.152 H)");
  };
  a.foot_r = fr.foot;
  a.foot_l = fl.foot;
  rep.source["foot_r"] = describe(fr);
  rep.source["foot_l"] = describe(fl);
  if (!fl.heel && fr.heel) a.foot_l = fr.foot, rep.source["foot_l"] = "right foot's markers";
  if (!fr.heel && fl.heel) a.foot_r = fl.foot, rep.source["foot_r"] = "left foot's markers";
  return rep;
}

}  // namespace gaitid::lab
