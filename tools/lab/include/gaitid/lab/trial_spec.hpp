#pragma once
/// \file trial_spec.hpp
/// What a lab trial is made of, as plain data: the `trial:` section of a config once read (the CLI's
/// config reader, tools/config, parses the YAML into a TrialSpec; nothing here knows YAML), and what
/// the loader read and derived (TrialSummary, for `gaitid inspect`).
///
///   trial:
///     format: opensim | moore2015 | gatk2d | c3d | gaitid_csv      (trial_formats.hpp: one loader per format)
///     name: subject01
///     files: {coordinates: ${data}/opensim_subject01/subject01_walk_IK.mot, moments: ..., grf: ...,
///             markers: ..., model: ...}          # gaitid_csv: file: X or files: [X, Y]; gatk2d: {data: rawdata.txt}
///     subject: {mass: 72.6, height: 1.803, thigh_length: ..., shank_length: ..., hat_length: ...}
///     stance_side: r
///     stance: 0 | strides: [2, 3, 4] | window: [t0, t1]
///     pad_s: 0.3                                  # kept around each stance window; "all" keeps everything
///     belt_speed: auto | -1.13 | {column: RightBeltSpeed, sign: -1}
///     floor_y: -0.0075                            # floor height in the files' frame (m)
///     pelvis_reference: origin | hip | com        # what the pelvis_tx/ty columns measure
///     pelvis_origin_to_hip: [x, y]                # m, pelvis frame (default: from files.model)
///     pelvis_height: measured | stance_foot | stance_side  # the loaded foot touches the floor (stance_side: inside
///                                                 # the stance side's windows that foot alone, double support included)
///     pelvis_tilt: measured | double_support      # moore2015: constant pelvis tilt that lets both feet touch
///     foot_flat: measured | mid_stance            # moore2015: ankle zero so the sole is flat at mid-stance
///     columns: {hip_r: {column: hip_flexion_r, sign: 1, offset_deg: 0, unit: deg}, mtp_r: {constant: 0} | {from: markers} | {from: floor}, ...}
///              (gatk2d: every coordinate {from: markers} (the source's eqs. 4.1-4.6) or {constant: X})
///     moments: {r: {column: ankle_angle_r_moment, sign: 1}, l: ...}   (gatk2d: {r: {from: inverse_dynamics}})
///     grf:     {r: {column: ground_force_vy}, l: {column: 1_ground_force_vy}}
///     markers: {heel_r: R.Heel, toe_r: R.Toe.Tip, heel_l: L.Heel, toe_l: L.Toe.Tip}
///              (gatk2d: {hip_r: RGTRO, knee_r: RLEK, ankle_r: RLM, heel_r: RHEE, met_r: RMT5, shoulders: RSHO})
///     foot:    {from: markers | anthropometric} or explicit {heel: [x, y], metatarsal: [x, y], toe_length, *_radius}
///     events:  {on_threshold: 20, off_threshold: 10} | markers | {from: markers, heel_height: 0.015, toe_height: 0.015, speed_tolerance: 0.5}
///     max_gap_s: 0.1
///     strict: false                               # true: refuse a truncated C3D instead of reading it with a warning
///   c3d only (format_c3d.cpp):
///     files: {c3d: Qualisys.c3d}
///     subject: {mass: 75 (or from standing), height: 1.78 (or from the leg markers)}
///     markers: {hip_r: R_FTC, knee_r: R_FLE+R_FME, ankle_r: R_FAL+R_TAM, heel_r: R_FCC, met_r: R_FM1+R_FM5, toe_r: ..., (_l), shoulders: L_SAJ+R_SAJ}
///     lab_frame: {forward: auto | +x | -y ..., up: auto | +z ...}   # auto: pelvis travel / heel->metatarsal; the plates' normal
///     plates: auto | {r: [2], l: [1]}             # auto: each contact to the foot whose markers lie nearest its COP
///     standing: [t0, t1]                          # quiet standing on the plates: body mass from the vertical force
///     smoothing_hz: 6                             # marker angles and GRF for inverse dynamics
///
/// `${data}` expands to gaitid::io::data_dir(); relative paths resolve from the config's folder.
/// Every column, sign and offset is explicit (each format has documented defaults); a wrong or missing
/// column is an error naming it and listing what the file has.
#include <array>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gaitid/io/events.hpp"

namespace gaitid::lab {

/// A stance window [heel strike, toe off] (s).
using Window = std::array<double, 2>;
using Windows = std::vector<Window>;

/// One measured series mapped onto a model quantity: model = sign * (value in SI) + offset.
struct ColumnMap {
  std::string column;          ///< column in the source file ("" with constant)
  double sign = 1.0;
  double offset = 0.0;         ///< SI (rad or m), added after the sign
  std::string unit;            ///< deg, rad, m, mm, N, N.m, m/s; "" = the file's own
  bool constant = false;
  double value = 0.0;          ///< SI, with constant
  bool from_markers = false;   ///< mtp_r/mtp_l: {from: markers}, the metatarsal -> toe-tip marker line in the foot frame
  bool from_floor = false;     ///< mtp_r/mtp_l: {from: floor}, the toe extension that keeps the toe sphere out of the floor
  bool from_inverse_dynamics = false;  ///< moments (gatk2d): gaitid's own planar inverse dynamics
};

struct TrialSpec {
  std::string config_path, config_dir;
  std::string format = "gaitid_csv";
  std::string name;
  std::vector<std::string> csv_files;        ///< gaitid_csv: resolved paths
  std::map<std::string, std::string> files;  ///< lab formats: role -> resolved path
  double mass = -1, height = -1, thigh_length = -1, shank_length = -1, hat_length = -1;
  std::string stance_side = "r";
  std::vector<int> strides{0};                ///< indices of the stance side's complete stance windows
  bool has_window = false;
  std::array<double, 2> window{0, 0};         ///< search range for a heel strike (s)
  double pad_s = 0.3;                         ///< < 0: keep the whole recording
  std::string belt_mode = "none";             ///< none, auto, value, column
  double belt_value = 0.0;
  ColumnMap belt_column;
  double floor_y = 0.0;
  std::string pelvis_reference = "hip";       ///< origin, hip, com
  bool has_pelvis_offset = false;
  std::array<double, 2> pelvis_origin_to_hip{0, 0};
  std::string pelvis_height = "measured";     ///< measured, stance_foot, stance_side
  std::string pelvis_tilt = "measured";       ///< measured, double_support (moore2015: constant tilt from double support)
  std::string foot_flat = "measured";         ///< measured, mid_stance (moore2015: calibrate the ankle angle's zero)
  std::map<std::string, ColumnMap> columns;   ///< model coordinate -> source
  std::map<std::string, ColumnMap> moments;   ///< side -> source
  std::map<std::string, ColumnMap> grf;       ///< side -> vertical force source
  std::map<std::string, ColumnMap> grf_x;     ///< side -> fore-aft (+ forward) force source
  std::map<std::string, ColumnMap> cop_x;     ///< side -> centre of pressure along x (m, the files' frame)
  /// grf_x / cop_x given in the config: a missing column is then an error; the format's defaults are
  /// read only where the file has them (a lab's file without fore-aft force still loads).
  bool grf_x_given = false, cop_x_given = false;
  std::map<std::string, std::string> markers; ///< heel_r, toe_r, heel_l, toe_l -> label
  std::string foot_from = "";                 ///< markers, anthropometric, explicit ("" = by format)
  std::map<std::string, double> foot_values;  ///< explicit foot geometry keys
  io::StanceOptions events;
  std::string events_from = "force";          ///< force (vertical GRF) or markers (heel and toe marker kinematics)
  io::MarkerStanceOptions marker_events;      ///< events_from == markers (belt_speed NaN = estimated)
  double max_gap_s = 0.1;
  /// Refuse files as published that are otherwise read with a warning (a truncated C3D data section).
  bool strict = false;
  // ---- format c3d ----
  std::string c3d_forward = "auto";         ///< progression: auto (pelvis travel, else heel -> metatarsal) or +x, -x, +y, -y, +z, -z
  std::string c3d_up = "auto";              ///< vertical: auto (the plates' normal) or an axis as above
  bool has_floor_y = false;                 ///< floor_y given (c3d: else the plates' surface height)
  std::map<std::string, std::vector<int>> c3d_plates;  ///< side -> plate numbers (1-based); empty: by COP against the foot markers
  bool has_standing = false;
  std::array<double, 2> standing{0, 0};     ///< quiet standing on the plates (s): body weight from the vertical force
  double smoothing_hz = 6.0;                ///< c3d, gatk2d: cutoff of the marker angles and GRF for inverse dynamics (<= 0: interpolating)
};

/// What was read and derived, for `gaitid inspect`.
struct TrialSummary {
  std::string format;
  std::vector<std::pair<std::string, std::string>> files;  ///< role, path
  std::vector<std::pair<std::string, std::string>> facts;  ///< sampling, subject, ... (label, text)
  /// Complete stance windows found per side over the whole recording (s).
  std::map<std::string, Windows> stance;
  std::string stance_source;                  ///< "vertical force > 20 N", "event file", ...
  std::vector<std::string> gaps;              ///< filled gaps, one line each
  std::vector<std::string> notes;
  std::vector<std::string> warnings;          ///< read, but not as declared or not as configured (printed on stderr by load_trials without a summary)
};

/// Where a spec came from, so that every error names the config file and the dotted key:
/// "configs/x.yaml: trial.columns.hip_r: column 'hip_flex_r' is not in ...".
struct SpecContext {
  std::string path;
  /// Throws std::runtime_error("<path>: <key>: <what>").
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
};

/// `${data}` -> gaitid::io::data_dir(); a relative path resolves from `dir`.
std::string expand_path(const std::string& path, const std::string& dir);

}  // namespace gaitid::lab
