#include "cmd_inspect.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "config.hpp"
#include "fit_yaml.hpp"
#include "gaitid/io/c3d.hpp"
#include "gaitid/io/events.hpp"
#include "gaitid/io/moore2015.hpp"
#include "gaitid/io/opensim.hpp"
#include "gaitid/lab/gaitid_csv_trial.hpp"
#include "gaitid/lab/replay.hpp"
#include "gaitid/lab/stance_windows.hpp"
#include "gaitid/lab/trial_formats.hpp"

namespace gaitid::cli {

namespace fs = std::filesystem;

namespace {
using lab::Windows;

std::string f3(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
std::string f1(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
std::string side_word(const std::string& s) { return s == "r" ? "right" : s == "l" ? "left" : s; }

/// What inspect found; printed as text and, with --out, as YAML.
struct Inspection {
  std::string target, kind;
  std::vector<std::pair<std::string, std::string>> files, facts;
  std::string stance_source;
  std::map<std::string, Windows> stance;  // right, left, or a plate/column name
  std::vector<std::pair<std::string, double>> events;  // label, time
  std::vector<std::string> gaps, notes, warnings;
  struct TrialLine {
    std::string name, side;
    double t0, t1, start, end;
    lab::ReplayResult replay;
  };
  std::vector<TrialLine> trials;
  bool has_replay = false;
  double max_pen = 0, max_slide = 0;
};

void print(const Inspection& in, std::ostream& o) {
  o << "gaitid inspect " << in.target << " (" << in.kind << ")\n";
  for (const auto& [k, v] : in.files) o << "  file " << k << ": " << v << "\n";
  for (const auto& [k, v] : in.facts) o << "  " << k << ": " << v << "\n";
  o << "stance windows (" << (in.stance_source.empty() ? "none" : in.stance_source) << "):\n";
  if (in.stance.empty()) o << "  none found\n";
  for (const auto& [side, w] : in.stance) {
    o << "  " << side << ":";
    for (const auto& x : w) o << " [" << f3(x[0]) << ", " << f3(x[1]) << "]";
    if (w.empty()) o << " none";
    o << "\n";
  }
  if (!in.events.empty()) {
    o << "events in the file:";
    for (const auto& [l, t] : in.events) o << " " << l << " " << f3(t);
    o << "\n";
  }
  o << "missing-data gaps filled: " << (in.gaps.empty() ? "none" : std::to_string(in.gaps.size())) << "\n";
  for (const auto& g : in.gaps) o << "  " << g << "\n";
  for (const auto& n : in.notes) o << "note: " << n << "\n";
  for (const auto& w : in.warnings) o << "warning: " << w << "\n";
  for (const auto& t : in.trials) {
    o << "trial " << t.name << ": " << f3(t.t0) << "-" << f3(t.t1) << " s, " << side_word(t.side) << " stance "
      << f3(t.start) << "-" << f3(t.end) << " s\n";
    o << "  replay (every coordinate driven; penetration of the feet's spheres, slip against the belt):\n";
    for (const auto& w : t.replay.windows)
      o << "    " << side_word(w.window.side) << " stance " << f3(w.window.start) << "-" << f3(w.window.end)
        << " s: max penetration " << f1(w.max_penetration_mm) << " mm (" << w.deepest_sphere << "), max slide "
        << f1(w.max_slide_mm) << " mm (" << (w.sliding_sphere.empty() ? "no contact" : w.sliding_sphere) << "), in contact "
        << f1(100 * w.contact_fraction) << " % of the window\n";
    o << "    spheres over the whole trial:";
    for (const auto& s : t.replay.spheres) o << " " << s.name << " " << f1(s.max_penetration_mm);
    o << " mm\n";
  }
  if (in.has_replay)
    o << "replay: max penetration " << f1(in.max_pen) << " mm, max slide " << f1(in.max_slide) << " mm\n";
}

std::string to_yaml(const Inspection& in) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "target" << YAML::Value << in.target;
  e << YAML::Key << "kind" << YAML::Value << in.kind;
  e << YAML::Key << "files" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : in.files) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  e << YAML::Key << "facts" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : in.facts) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  e << YAML::Key << "stance_source" << YAML::Value << in.stance_source;
  e << YAML::Key << "stance" << YAML::Value << YAML::BeginMap;
  for (const auto& [side, w] : in.stance) {
    e << YAML::Key << side << YAML::Value << YAML::BeginSeq;
    for (const auto& x : w) e << YAML::Flow << YAML::BeginSeq << x[0] << x[1] << YAML::EndSeq;
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  if (!in.events.empty()) {
    e << YAML::Key << "events" << YAML::Value << YAML::BeginSeq;
    for (const auto& [l, t] : in.events) e << YAML::Flow << YAML::BeginMap << YAML::Key << "label" << YAML::Value << l
                                           << YAML::Key << "time" << YAML::Value << t << YAML::EndMap;
    e << YAML::EndSeq;
  }
  e << YAML::Key << "gaps_filled" << YAML::Value << YAML::BeginSeq;
  for (const auto& g : in.gaps) e << g;
  e << YAML::EndSeq;
  if (!in.notes.empty()) {
    e << YAML::Key << "notes" << YAML::Value << YAML::BeginSeq;
    for (const auto& n : in.notes) e << n;
    e << YAML::EndSeq;
  }
  if (!in.warnings.empty()) {
    e << YAML::Key << "warnings" << YAML::Value << YAML::BeginSeq;
    for (const auto& w : in.warnings) e << w;
    e << YAML::EndSeq;
  }
  if (!in.trials.empty()) {
    e << YAML::Key << "trials" << YAML::Value << YAML::BeginSeq;
    for (const auto& t : in.trials) {
      e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << t.name;
      e << YAML::Key << "time" << YAML::Value << YAML::Flow << YAML::BeginSeq << t.t0 << t.t1 << YAML::EndSeq;
      e << YAML::Key << "stance_side" << YAML::Value << side_word(t.side);
      e << YAML::Key << "stance" << YAML::Value << YAML::Flow << YAML::BeginSeq << t.start << t.end << YAML::EndSeq;
      e << YAML::Key << "replay" << YAML::Value << YAML::BeginMap;
      e << YAML::Key << "max_penetration_mm" << YAML::Value << t.replay.max_penetration_mm;
      e << YAML::Key << "max_slide_mm" << YAML::Value << t.replay.max_slide_mm;
      e << YAML::Key << "windows" << YAML::Value << YAML::BeginSeq;
      for (const auto& w : t.replay.windows)
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "side" << YAML::Value << side_word(w.window.side) << YAML::Key
          << "window" << YAML::Value << YAML::Flow << YAML::BeginSeq << w.window.start << w.window.end << YAML::EndSeq
          << YAML::Key << "max_penetration_mm" << YAML::Value << w.max_penetration_mm << YAML::Key << "deepest" << YAML::Value
          << w.deepest_sphere << YAML::Key << "max_slide_mm" << YAML::Value << w.max_slide_mm << YAML::Key << "sliding"
          << YAML::Value << w.sliding_sphere << YAML::Key << "contact_fraction" << YAML::Value << w.contact_fraction
          << YAML::EndMap;
      e << YAML::EndSeq;
      e << YAML::Key << "spheres_max_penetration_mm" << YAML::Value << YAML::BeginMap;
      for (const auto& s : t.replay.spheres) e << YAML::Key << s.name << YAML::Value << s.max_penetration_mm;
      e << YAML::EndMap << YAML::EndMap << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  if (in.has_replay) {
    e << YAML::Key << "replay" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "max_penetration_mm" << YAML::Value << in.max_pen;
    e << YAML::Key << "max_slide_mm" << YAML::Value << in.max_slide;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

/// Replay of each trial over every complete stance window (both feet) that lies inside it.
void add_replays(Inspection& in, const std::vector<identify::Trial>& trials, const std::map<std::string, Windows>& by_side) {
  in.has_replay = !trials.empty();
  in.max_pen = -1e300;
  in.max_slide = 0;
  for (const auto& t : trials) {
    lab::ReplayOptions o;
    for (const auto& [side, ws] : by_side)
      for (const auto& w : ws)
        if (w[0] >= t.time.front() - 1e-9 && w[1] <= t.time.back() + 1e-9) o.windows.push_back({side, w[0], w[1]});
    if (o.windows.empty()) o.windows.push_back({t.stance_side, t.stance_start, t.stance_end});
    std::sort(o.windows.begin(), o.windows.end(), [](const auto& a, const auto& b) { return a.start < b.start; });
    Inspection::TrialLine line{t.name, t.stance_side, t.time.front(), t.time.back(), t.stance_start, t.stance_end, lab::replay(t, o)};
    in.max_pen = std::max(in.max_pen, line.replay.max_penetration_mm);
    in.max_slide = std::max(in.max_slide, line.replay.max_slide_mm);
    in.trials.push_back(std::move(line));
  }
}

void inspect_config(Inspection& in, const std::string& path, const std::vector<std::string>& overrides) {
  config::Config c = config::load_config(path, overrides);
  lab::TrialSummary sum;
  const auto trials = lab::load_trials(c.trial_spec, &sum);
  in.kind = "config, trial format " + sum.format;
  in.files = sum.files;
  in.facts = sum.facts;
  in.stance_source = sum.stance_source;
  std::map<std::string, Windows> by_side;
  for (const auto& [side, w] : sum.stance) {
    in.stance[side_word(side)] = w;
    by_side[side] = w;
  }
  if (sum.stance.empty())
    for (const auto& t : trials) {
      in.stance[side_word(t.stance_side)].push_back({t.stance_start, t.stance_end});
      in.stance_source = "the trial files' own stance window";
    }
  in.gaps = sum.gaps;
  in.notes = sum.notes;
  for (const auto& w : sum.warnings) in.warnings.push_back(w);
  add_replays(in, trials, by_side);
}

std::string heel_side(const std::string& label) {
  const std::string l = lower(label);
  const bool heel = l.find("fcc") != std::string::npos || l.find("hee") != std::string::npos ||
                    l.find("cal") != std::string::npos;
  if (!heel || l.size() < 2) return "";
  if (l[0] == 'r') return "right";
  if (l[0] == 'l') return "left";
  return "";
}

std::string csv_name(std::string s) {
  for (auto& c : s)
    if (c == ',' || c == '"' || c == '\n' || c == '\r') c = '_';
  return s;
}
std::string csv_num(double v) {
  if (!std::isfinite(v)) return "";
  char b[48];
  std::snprintf(b, sizeof b, "%.9g", v + 0.0);  // + 0.0: no "-0"
  return b;
}

/// `--export DIR`: the file's markers (DIR/markers.csv, frame times) and its plates' forces (DIR/plates.csv,
/// analog times), lab frame, SI; empty fields where a marker is invalid or a plate unloaded (COP, Tz).
void export_c3d(const io::C3DFile& f, const std::string& dir, Inspection& in) {
  fs::create_directories(dir);
  std::ostringstream m;
  m << "time";
  for (const auto& l : f.point_labels) m << "," << csv_name(l) << "_x," << csv_name(l) << "_y," << csv_name(l) << "_z";
  m << "\n";
  for (std::size_t k = 0; k < f.frames; ++k) {
    m << csv_num(f.frame_time(k));
    for (std::size_t i = 0; i < f.point_count(); ++i) {
      const Eigen::Vector3d p = f.point(k, i);
      m << "," << csv_num(p.x()) << "," << csv_num(p.y()) << "," << csv_num(p.z());
    }
    m << "\n";
  }
  write_atomic((fs::path(dir) / "markers.csv").string(), m.str());
  std::ostringstream p;
  p << "time";
  std::vector<std::size_t> plates;
  for (std::size_t i = 0; i < f.plates.size(); ++i) {
    if (!f.plates[i].supported) continue;
    plates.push_back(i);
    const std::string n = "plate" + std::to_string(i + 1) + "_";
    p << "," << n << "Fx," << n << "Fy," << n << "Fz," << n << "COPx," << n << "COPy," << n << "COPz," << n << "Tz";
  }
  p << "\n";
  const std::size_t ns = plates.empty() ? 0 : f.analog_samples();
  for (std::size_t k = 0; k < ns; ++k) {
    p << csv_num(f.analog_time(k));
    for (std::size_t i : plates) {
      const auto& pl = f.plates[i];
      const Eigen::Vector3d F = pl.force[k], c = pl.cop[k];
      const double tz = pl.moment[k](pl.up_axis);  // the free moment lies along the plate normal
      p << "," << csv_num(F.x()) << "," << csv_num(F.y()) << "," << csv_num(F.z()) << "," << csv_num(c.x()) << "," << csv_num(c.y())
        << "," << csv_num(c.z()) << "," << csv_num(tz);
    }
    p << "\n";
  }
  write_atomic((fs::path(dir) / "plates.csv").string(), p.str());
  in.notes.push_back("exported " + std::to_string(f.frames) + " frames of " + std::to_string(f.point_count()) + " markers to " +
                     (fs::path(dir) / "markers.csv").string() + " and " + std::to_string(ns) + " samples of " +
                     std::to_string(plates.size()) + " plates to " + (fs::path(dir) / "plates.csv").string() +
                     " (lab frame, m, N, N.m; Tz about the up direction, + counter-clockwise seen from above)");
}

void inspect_c3d(Inspection& in, const std::string& path, const InspectOptions& opt) {
  io::C3DOptions copt;
  copt.strict = opt.strict;
  const io::C3DFile f = io::read_c3d(path, copt);
  for (const auto& w : f.warnings) in.warnings.push_back(w);
  if (!opt.export_dir.empty()) export_c3d(f, opt.export_dir, in);
  in.kind = "C3D file";
  in.files = {{"c3d", path}};
  in.facts.push_back({"markers", std::to_string(f.point_count()) + " at " + f1(f.point_rate) + " Hz, " +
                                     std::to_string(f.frames) + " frames (" + f3(f.frame_time(0)) + "-" +
                                     f3(f.frame_time(f.frames ? f.frames - 1 : 0)) + " s), units " + f.point_units});
  in.facts.push_back({"analog", std::to_string(f.analog_count()) + " channels at " + f1(f.analog_rate) + " Hz"});
  in.facts.push_back({"processor", f.processor == 84 ? "Intel" : f.processor == 85 ? "DEC" : "MIPS"});
  // Foot-side assignment: the heel marker nearest the centre of pressure just after the contact
  // begins (at heel strike the COP lies under the heel; in mid-stance it has moved to the forefoot).
  std::vector<std::pair<std::string, int>> heels;
  for (std::size_t i = 0; i < f.point_count(); ++i)
    if (!heel_side(f.point_labels[i]).empty()) heels.push_back({heel_side(f.point_labels[i]), static_cast<int>(i)});
  in.stance_source = "force plates' normal force (on 20 N, off 10 N)";
  for (std::size_t p = 0; p < f.plates.size(); ++p) {
    const auto& pl = f.plates[p];
    const std::string pname = "plate" + std::to_string(p + 1);
    if (pl.centre.allFinite())
      in.facts.push_back({pname, "type " + std::to_string(pl.type) + (pl.supported ? "" : " (unsupported)") + ", centre (" +
                                     f3(pl.centre.x()) + ", " + f3(pl.centre.y()) + ", " + f3(pl.centre.z()) + ") m"});
    else
      in.facts.push_back({pname, "type " + std::to_string(pl.type) + " (unsupported), no centre"});
    if (!pl.supported) {
      in.warnings.push_back(pname + ": " + pl.note + "; stance detection skipped this plate (it cannot be converted to lab-frame forces)");
      continue;
    }
    if (pl.force.empty()) continue;
    if (pl.zero_frames[0] > 0)
      in.facts.back().second += ", baseline (FORCE_PLATFORM:ZERO) frames " + std::to_string(pl.zero_frames[0]) + "-" + std::to_string(pl.zero_frames[1]) + " removed";
    std::vector<double> t(pl.force.size()), fz(pl.force.size());
    double peak = 0;
    for (std::size_t k = 0; k < pl.force.size(); ++k) {
      t[k] = f.analog_time(k);
      fz[k] = pl.force[k](pl.up_axis);
      peak = std::max(peak, fz[k]);
    }
    in.facts.back().second += ", peak normal force " + f1(peak) + " N";
    for (const auto& w : io::detect_stance(t, fz)) {
      std::string who = pname;
      if (!heels.empty()) {
        const double tm = std::min(w.start + 0.03, 0.5 * (w.start + w.end));
        const std::size_t k = std::min(pl.cop.size() - 1, static_cast<std::size_t>(std::lround((tm - f.analog_time(0)) * f.analog_rate)));
        const std::size_t fr = std::min(f.frames - 1, static_cast<std::size_t>(std::lround((tm - f.frame_time(0)) * f.point_rate)));
        double best = 1e300;
        for (const auto& [side, idx] : heels) {
          Eigen::Vector3d d = f.point(fr, static_cast<std::size_t>(idx)) - pl.cop[k];
          d(pl.up_axis) = 0;
          if (d.allFinite() && d.norm() < best) { best = d.norm(); who = side; }
        }
      }
      if (!w.complete()) {
        in.notes.push_back(pname + ": contact " + f3(w.start) + "-" + f3(w.end) + " s touches the start or end of the recording");
        continue;
      }
      in.stance[who].push_back({w.start, w.end});
      in.notes.push_back(pname + ": " + who + " foot " + f3(w.start) + "-" + f3(w.end) + " s");
    }
  }
  for (auto& [k, w] : in.stance) std::sort(w.begin(), w.end());
  for (const auto& e : f.events) in.events.push_back({(e.context.empty() ? "" : e.context + " ") + e.label, e.time});
}

void storage_stance(Inspection& in, const io::Table& t, const std::vector<std::pair<std::string, std::string>>& columns) {
  for (const auto& [col, side] : columns) {
    if (!t.has(col)) continue;
    in.stance[side] = lab::complete_windows(io::detect_stance(t.time, t[col]));
    in.stance_source += (in.stance_source.empty() ? "vertical force (on 20 N, off 10 N): " : ", ") + col + " -> " + side;
  }
}

void inspect_file(Inspection& in, const std::string& path, const InspectOptions& opt) {
  if (!fs::exists(path)) throw std::runtime_error(path + ": file does not exist");
  const std::string ext = lower(fs::path(path).extension().string());
  if (ext == ".c3d") return inspect_c3d(in, path, opt);
  if (!opt.export_dir.empty()) throw std::runtime_error(path + ": --export writes the tables of a .c3d file only");
  if (ext == ".trc") {
    io::TrcData d = io::read_trc(path);
    in.kind = "OpenSim marker file";
    in.files = {{"markers", path}};
    in.facts.push_back({"markers", std::to_string(d.markers.size()) + " at " + f1(d.data_rate) + " Hz, " +
                                       std::to_string(d.table.rows()) + " frames, file units " + d.file_units});
    std::string names;
    for (const auto& m : d.markers) names += (names.empty() ? "" : " ") + m;
    in.facts.push_back({"labels", names});
    for (const auto& g : io::fill_gaps(d.table, 0.1))
      in.gaps.push_back(g.column + ": " + std::to_string(g.count) + " samples " + f3(g.t_start) + "-" + f3(g.t_end) + " s");
    in.notes.push_back("no forces in a marker file: no stance windows");
    return;
  }
  if (ext == ".mot" || ext == ".sto") {
    io::StorageData d = io::read_storage(path);
    in.kind = "OpenSim storage file";
    in.files = {{"storage", path}};
    in.facts.push_back({"title", d.title});
    in.facts.push_back({"rows", std::to_string(d.table.rows()) + " at " + f1(1.0 / d.table.mean_dt()) + " Hz, " +
                                    f3(d.table.time.front()) + "-" + f3(d.table.time.back()) + " s, inDegrees " +
                                    (d.in_degrees ? "yes" : "no")});
    std::string names;
    for (const auto& m : d.table.names) names += (names.empty() ? "" : " ") + m;
    in.facts.push_back({"columns", names});
    // OpenSim's convention for two plates: unprefixed ground_force_* and 1_ground_force_* (subject01: right, left).
    storage_stance(in, d.table, {{"ground_force_vy", "ground_force_vy"}, {"1_ground_force_vy", "1_ground_force_vy"}});
    return;
  }
  if (ext == ".csv") {
    std::ifstream f(path);
    std::string first;
    std::getline(f, first);
    if (first.rfind("# gaitid trial", 0) == 0) {
      identify::Trial t = lab::read_trial_csv(path);
      in.kind = "gaitid trial CSV";
      in.files = {{"trial", path}};
      in.facts.push_back({"trial", t.name + (t.synthetic ? " (SYNTHETIC)" : "") + ", " + std::to_string(t.time.size()) + " samples"});
      in.facts.push_back({"subject", "mass " + f1(t.subject.mass) + " kg, height " + f3(t.subject.height) + " m"});
      in.stance[side_word(t.stance_side)].push_back({t.stance_start, t.stance_end});
      in.stance_source = "the file's stance_start/stance_end";
      add_replays(in, {t}, {});
      return;
    }
    io::Table t = io::read_moore2015_raw(path);
    in.kind = "Moore 2015 data file";
    in.files = {{"data", path}};
    in.facts.push_back({"rows", std::to_string(t.rows()) + ", mean rate " + f1(1.0 / t.mean_dt()) + " Hz (irregular stamps), " +
                                    f3(t.time.front()) + "-" + f3(t.time.back()) + " s"});
    storage_stance(in, t, {{"RightGRF_y", "right"}, {"LeftGRF_y", "left"}});
    return;
  }
  throw std::runtime_error(path + ": cannot inspect a '" + ext + "' file (expected .yaml config, .c3d, .trc, .mot, .sto or .csv)");
}
}  // namespace

int cmd_inspect(const std::string& target, const std::string& out, const std::vector<std::string>& overrides,
                const InspectOptions& opt) {
  Inspection in;
  in.target = target;
  const std::string ext = lower(fs::path(target).extension().string());
  if (ext == ".yaml" || ext == ".yml") {
    if (!opt.export_dir.empty()) throw std::runtime_error(target + ": --export writes the tables of a .c3d file: give the .c3d file");
    std::vector<std::string> ov = overrides;
    if (opt.strict) ov.push_back("trial.strict=true");
    inspect_config(in, target, ov);
  } else {
    inspect_file(in, target, opt);
  }
  std::ostringstream o;
  print(in, o);
  std::cout << o.str();
  if (!out.empty()) write_atomic(out, to_yaml(in));
  return 0;
}

}  // namespace gaitid::cli
