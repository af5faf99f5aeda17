#pragma once
// A C3D reader written from scratch (https://www.c3d.org/ user guide).
//
// Supports: header block, the parameter section (all types, multi-dimensional, char arrays,
// LABELS2.. continuation), 3D points as float or scaled int16, analog data with per-channel
// SCALE/OFFSET and GEN_SCALE (signed and unsigned int16 or float), processor types Intel (84),
// DEC (85, VAX F-floats) and MIPS (86, big-endian), POINT:UNITS (converted to metres),
// FORCE_PLATFORM types 1, 2, 3 (Kistler, with the FPCOPPOLY correction) and 4 (CAL_MATRIX), ZERO
// baseline removal (force, free moment and centre of pressure in the lab frame per analog sample),
// the EVENT group, and files whose data section ends before the frames the header promises (read up
// to the last complete frame, with a warning; C3DOptions::strict refuses them).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gaitid/io/table.hpp"

namespace gaitid::io {

struct C3DParameter {
  std::string group;        ///< upper-case group name
  std::string name;         ///< upper-case parameter name
  std::string description;
  int type = 0;             ///< -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;    ///< as stored (for char: dims[0] is the string length)
  std::vector<double> values;        ///< numbers (int16 signed, byte unsigned), column-major
  std::vector<std::string> strings;  ///< char arrays: one string per element, right-trimmed
  bool locked = false;
  std::size_t offset = 0;   ///< byte offset of the entry in the file

  /// Numeric value i (throws std::out_of_range).
  double number(std::size_t i = 0) const { return values.at(i); }
  /// int16 value read as unsigned (for counts such as POINT:FRAMES, DATA_START).
  long unsigned_int(std::size_t i = 0) const;
  std::string text(std::size_t i = 0) const { return i < strings.size() ? strings[i] : ""; }
};

struct C3DGroup {
  int id = 0;
  std::string name, description;
  bool locked = false;
};

struct C3DEvent {
  std::string context;  ///< e.g. "Left"
  std::string label;    ///< e.g. "Foot Strike" or "LHS"
  std::string description;
  double time = 0;      ///< seconds (TIMES minutes*60 + seconds)
};

struct C3DForcePlate {
  int type = 0;
  /// 0-based analog channel indices in FORCE_PLATFORM:CHANNEL order: type 1 Fx Fy Fz COPx COPy Tz,
  /// types 2 and 4 Fx Fy Fz Mx My Mz, type 3 fx12 fx34 fy14 fy23 fz1 fz2 fz3 fz4.
  std::vector<int> channels;
  std::array<Eigen::Vector3d, 4> corners;  ///< lab frame, metres
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< as stored in ORIGIN, metres
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< centre of the surface, lab, metres
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< plate x,y,z axes (columns) in the lab
  double moment_scale = 1e-3;  ///< moment channel unit to N·m
  bool supported = false;      ///< false when the plate cannot be converted (note says why; no series then)
  std::string note;            ///< why not supported: type, CAL_MATRIX, CHANNEL rows or implausible CORNERS
  std::array<int, 2> zero_frames{0, 0};  ///< FORCE_PLATFORM:ZERO frames removed as baseline (1-based; 0 0: none)
  int up_axis = 2;             ///< lab axis along the plate normal (taken as pointing up)
  double sign = 1.0;           ///< -1 when the channels carried the action (force on the plate)
  /// Per analog sample, in the lab frame: ground reaction force acting on the subject (N),
  /// free moment about the centre of pressure (N·m, along the plate normal) and the centre of
  /// pressure on the plate surface (m; NaN while the plate carries less than cop_threshold).
  std::vector<Eigen::Vector3d> force, moment, cop;
};

struct C3DOptions {
  double cop_threshold = 10.0;  ///< N of normal force below which the COP is NaN
  /// Refuse (ReadError) a file whose data section ends before the frames its header and POINT:FRAMES
  /// declare; false: read the complete frames there are and say so in C3DFile::warnings.
  bool strict = false;
};

struct C3DFile {
  std::string source;
  int processor = 84;  ///< 84 Intel, 85 DEC, 86 MIPS
  // header
  int first_frame = 1, last_frame = 0;
  std::size_t frames = 0;          ///< frames read
  std::size_t declared_frames = 0; ///< frames the header / POINT:FRAMES / TRIAL promise (> frames: truncated file)
  std::vector<std::string> warnings;  ///< what was read other than declared (a truncated data section)
  double point_rate = 0;    ///< Hz
  double point_scale = 0;   ///< header scale (negative: float data)
  bool float_data = false;
  std::size_t data_offset = 0;  ///< byte offset of the data section
  // points
  std::string point_units;      ///< as stored (e.g. "mm")
  double point_unit_to_m = 1e-3;
  std::vector<std::string> point_labels, point_descriptions;
  std::vector<double> points;   ///< [frame][point][xyz] in metres, NaN for invalid samples
  std::vector<float> residuals; ///< [frame][point], negative for invalid samples
  // analog
  std::size_t analog_per_frame = 0;  ///< samples of each channel per point frame
  double analog_rate = 0;
  std::vector<std::string> analog_labels, analog_units;
  std::vector<std::vector<double>> analog;  ///< per channel, scaled (raw-offset)*scale*gen_scale
  // parameters
  std::vector<C3DGroup> groups;
  std::vector<C3DParameter> parameters;
  std::vector<C3DForcePlate> plates;
  std::vector<C3DEvent> events;  ///< sorted by time

  std::size_t point_count() const { return point_labels.size(); }
  std::size_t analog_count() const { return analog.size(); }
  std::size_t analog_samples() const { return analog.empty() ? 0 : analog[0].size(); }
  /// Case-insensitive lookup; nullptr when absent.
  const C3DParameter* find(const std::string& group, const std::string& name) const;
  /// Throws ReadError naming the parameter when absent.
  const C3DParameter& get(const std::string& group, const std::string& name) const;
  /// Index of a point label (throws ReadError listing the labels).
  int point_index(const std::string& label) const;
  Eigen::Vector3d point(std::size_t frame, std::size_t index) const;
  /// Time of frame k of this file: (first_frame - 1 + k) / point_rate, the clock EVENT:TIMES use.
  double frame_time(std::size_t frame) const {
    return (static_cast<double>(first_frame > 0 ? first_frame - 1 : 0) + static_cast<double>(frame)) / point_rate;
  }
  /// Time of analog sample k (same clock as frame_time).
  double analog_time(std::size_t k) const {
    return frame_time(0) + static_cast<double>(k) / analog_rate;
  }
  /// Markers as "<label>.x/.y/.z" in metres (time as frame_time).
  Table marker_table() const;
  /// Analog channels (labels, units) at analog_rate.
  Table analog_table() const;
};

C3DFile read_c3d(const std::string& path, const C3DOptions& options = {});
C3DFile parse_c3d(const std::uint8_t* data, std::size_t size, const std::string& source_name,
                  const C3DOptions& options = {});

/// VAX/DEC F-float (as the 4 bytes stored in a DEC C3D file) to IEEE.
float dec_to_float(const std::uint8_t bytes[4]);
/// IEEE to the 4 bytes of a DEC F-float (for writers and tests).
void float_to_dec(float value, std::uint8_t bytes[4]);

}  // namespace gaitid::io
