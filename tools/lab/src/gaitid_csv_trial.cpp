#include "gaitid/lab/gaitid_csv_trial.hpp"

#include <sstream>

#include <cstdio>
#include <stdexcept>

#include "gaitid/io/gaitid_csv.hpp"

namespace gaitid::lab {

namespace {
std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
double meta_num(const io::Trial& t, const std::string& path, const std::string& key, double fallback, bool required) {
  const std::string v = t.meta(key);
  if (v.empty()) {
    if (required) throw std::runtime_error(path + ": metadata '# " + key + ": ...' is missing");
    return fallback;
  }
  try {
    return std::stod(v);
  } catch (...) {
    throw std::runtime_error(path + ": metadata '" + key + "': expected a number, found '" + v + "'");
  }
}
}  // namespace

identify::Trial read_trial_csv(const std::string& path) {
  io::Trial in = io::read_gaitid_csv(path);
  identify::Trial t;
  t.name = in.meta("name", path);
  t.synthetic = in.meta("synthetic") == "true";
  t.provenance = in.meta("provenance");
  t.orthosis = in.meta("orthosis") == "true";
  t.stance_side = in.meta("stance_side", "r");
  t.stance_start = meta_num(in, path, "stance_start", 0, true);
  t.stance_end = meta_num(in, path, "stance_end", 0, true);
  t.subject.mass = meta_num(in, path, "subject_mass", 72.6, true);
  t.subject.height = meta_num(in, path, "subject_height", 1.8, true);
  // Optional: the geometry a lab trial's loader derived (segment lengths, foot points and sphere
  // radii), so a synthetic trial made from a real one is fitted with the model it was simulated with.
  t.subject.thigh_length = meta_num(in, path, "subject_thigh_length", -1.0, false);
  t.subject.shank_length = meta_num(in, path, "subject_shank_length", -1.0, false);
  t.subject.hat_length = meta_num(in, path, "subject_hat_length", -1.0, false);
  for (const std::string side : {"r", "l"}) {
    const std::string key = "subject_foot_" + side, v = in.meta(key);
    if (v.empty()) continue;
    std::istringstream ss(v);
    double x[8];
    for (double& d : x)
      if (!(ss >> d)) throw std::runtime_error(path + ": metadata '" + key + "': expected 8 numbers (heel x y, metatarsal x y, "
                                               "toe length, heel/metatarsal/toe radius), found '" + v + "'");
    core::FootGeometry& g = side == "r" ? t.subject.foot_r : t.subject.foot_l;
    g.heel = core::Vec2(x[0], x[1]);
    g.metatarsal = core::Vec2(x[2], x[3]);
    g.toe_length = x[4];
    g.heel_radius = x[5];
    g.metatarsal_radius = x[6];
    g.toe_radius = x[7];
  }
  t.time = in.table.time;
  for (std::size_t c = 0; c < in.table.cols(); ++c) {
    const std::string& n = in.table.names[c];
    const auto& v = in.table.columns[c];
    if (n.rfind("ankle_moment_", 0) == 0) t.ankle_moment[n.substr(13)] = v;
    else if (n.rfind("grf_y_", 0) == 0) t.grf_y[n.substr(6)] = v;
    else if (n == "belt_speed") t.belt_speed = v;
    else {
      bool known = false;
      for (const char* cn : core::gait::kCoordinateNames) known = known || n == cn;
      if (!known) continue;  // extra columns are kept out of the model but allowed
      t.coordinates[n] = v;
    }
  }
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return t;
}

void write_trial_csv(const std::string& path, const identify::Trial& t, const std::string& command) {
  io::Trial out;
  out.metadata = {{"name", t.name},
                  {"synthetic", t.synthetic ? "true" : "false"},
                  {"provenance", t.provenance},
                  {"generated_by", command},
                  {"orthosis", t.orthosis ? "true" : "false"},
                  {"stance_side", t.stance_side},
                  {"stance_start", num(t.stance_start)},
                  {"stance_end", num(t.stance_end)},
                  {"subject_mass", num(t.subject.mass)},
                  {"subject_height", num(t.subject.height)},
                  {"subject_thigh_length", num(t.subject.thigh_length)},
                  {"subject_shank_length", num(t.subject.shank_length)},
                  {"subject_hat_length", num(t.subject.hat_length)}};
  for (const auto& [side, g] : {std::pair<std::string, const core::FootGeometry*>{"r", &t.subject.foot_r}, {"l", &t.subject.foot_l}})
    out.metadata.push_back({"subject_foot_" + side, num(g->heel.x()) + " " + num(g->heel.y()) + " " + num(g->metatarsal.x()) + " " +
                                                        num(g->metatarsal.y()) + " " + num(g->toe_length) + " " + num(g->heel_radius) +
                                                        " " + num(g->metatarsal_radius) + " " + num(g->toe_radius)});
  out.table.time = t.time;
  for (const char* cn : core::gait::kCoordinateNames) {
    auto it = t.coordinates.find(cn);
    if (it == t.coordinates.end()) continue;
    const std::string n = cn;
    out.table.add_column(n, n == "pelvis_tx" || n == "pelvis_ty" ? "m" : "rad", it->second);
  }
  for (const auto& [side, v] : t.ankle_moment) out.table.add_column("ankle_moment_" + side, "N*m", v);
  for (const auto& [side, v] : t.grf_y) out.table.add_column("grf_y_" + side, "N", v);
  if (!t.belt_speed.empty()) out.table.add_column("belt_speed", "m/s", t.belt_speed);
  io::write_gaitid_csv(path, out);
}

}  // namespace gaitid::lab
