#pragma once
// gaitid's planar inverse dynamics on two public lab trials against the labs' own results:
//   gatk_2d:   rawdata.txt (markers, force plate 2) -> angles from markers, ID -> refresults.mat
//              (GaitAnalysisToolKit's own 2-D analysis of the same file, 6 Hz low-pass);
//   subject01: subject01_walk_IK.mot + _grf.mot + the joint locations of subject01.osim -> ID of the
//              right leg -> subject01_walk_ID.sto (OpenSim's inverse dynamics).
// One code path for the gaitid_compare_id tool and the tests (the references are the files).
#include <map>
#include <string>
#include <vector>

#include "gaitid/core/gait_model.hpp"
#include "gaitid/identify/trial.hpp"
#include "gaitid/io/osim.hpp"
#include "gaitid/lab/inverse_dynamics.hpp"
#include "gaitid/lab/markers.hpp"

namespace gaitid::lab {

/// One joint's agreement: gaitid vs the reference.
struct JointRow {
  std::string joint;       ///< hip, knee, ankle
  Agreement a;   ///< rmse in the row's unit, correlation, sample count
  double ref_peak = 0.0;   ///< largest |reference| in the window (same unit), for scale
};

struct Comparison {
  std::string trial, reference, unit;
  double t0 = 0, t1 = 0;   ///< the window compared (s)
  std::vector<JointRow> rows;
  const JointRow& row(const std::string& joint) const;
};

struct Gatk2dResult {
  std::vector<Comparison> angles;   ///< deg: whole trial less the filter's start/end transients; stance only
  std::vector<Comparison> moments;  ///< N m/kg: the same windows
  core::Anthropometry subject;      ///< what the model was built from
  std::map<std::string, std::string> subject_source;
  std::vector<std::pair<double, double>> stance;  ///< right stance windows from FP2's vertical force
  identify::Trial trial;            ///< the trial given to inverse dynamics (coordinates, GRF)
};

/// Options for both comparisons.
struct CompareOptions {
  double cutoff_hz = 6.0;       ///< coordinates (both trials; the labs used 6 Hz)
  double grf_cutoff_hz = 6.0;   ///< gatk_2d's GRF (its reference filters the plate at 6 Hz too)
  double opensim_grf_cutoff_hz = 0.0;  ///< subject01's GRF (OpenSim's ID tool filters only the coordinates)
  double edge_s = 0.3;          ///< gatk_2d: seconds left out at each end (the reference filter starts from 0)
};

/// gatk_2d/rawdata.txt + refresults.mat in `dir` (a gatk_2d folder). Throws io::ReadError on bad files.
Gatk2dResult compare_gatk2d(const std::string& dir, const CompareOptions& options = {});

struct Subject01Result {
  Comparison moments;               ///< N m/kg over right stance
  core::Anthropometry subject;
  io::OsimLeg leg;                  ///< right leg of subject01.osim (io::read_osim)
  double osim_mass = 0.0;           ///< sum of the .osim bodies' <mass> (kg)
  double stance_start = 0, stance_end = 0;  ///< right stance from the GRF (> 20 N)
  identify::Trial trial;
};

/// opensim_subject01 in `dir`. Right stance from the right vertical GRF; mass 72.6 kg and height
/// 1.803 m (Winter's fractions), thigh and shank from the .osim joint placements.
Subject01Result compare_subject01(const std::string& dir, const CompareOptions& options = {});

/// A plain-text table of a comparison (one line per joint).
std::string format_comparison(const Comparison& c);

}  // namespace gaitid::lab
