#pragma once
/// \file html_report.hpp
/// The report a person reads: one self-contained HTML page per fit (DIR/report.html) and per diagnosis
/// (DIR/diagnosis.html). Inline SVG (plot.hpp) and CSS, no script, no request leaves the page; it
/// prints on A4. The fit page is built from the FitReport alone, so `gaitid report DIR/fit.yaml --html`
/// rebuilds the same bytes from fit.yaml.
#include <string>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/report.hpp"

namespace gaitid::cli {

struct HtmlOptions {
  /// Time axis of the stance plots: "s" (time since heel strike) or "percent" (percent of stance, heel
  /// strike 0, toe off 100: the trials are stance windows, so a whole gait cycle's percent is not known).
  std::string time_axis = "s";
  std::string config_path;  ///< shown in the header
};

/// The fit's page: trials and provenance, the parameters against their bounds and hand-tuned values,
/// correlations, per trial the angle fit with its residual, GRF, each sphere's contact over stance,
/// the moment-angle loop and ankle power, the energies, warnings and settings. A fit with no free
/// parameter (`--fixed-from`) shows its trials as held out.
std::string fit_html(const identify::FitReport& r, const HtmlOptions& o);

/// The diagnosis' page: the verdict and its gain, the residual evidence, each candidate's profile
/// with its threshold lines and how it shifts the headline parameters, and the baseline fit.
/// `heldout` (may be null) is the baseline evaluated on the held-out trials.
std::string diagnosis_html(const identify::Diagnosis& d, const identify::FitReport* heldout, const identify::DiagnoseOptions& options,
                           const HtmlOptions& o);

/// Throws std::invalid_argument unless `s` is "s" or "percent".
void check_time_axis(const std::string& s);

}  // namespace gaitid::cli
