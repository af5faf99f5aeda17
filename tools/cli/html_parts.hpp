#pragma once
// What the fit page and the diagnosis page share (internal to tools/cli): the page frame, tables,
// and the fit's sections, each a string of HTML.
#include <string>
#include <vector>

#include "gaitid/identify/report.hpp"
#include "html_report.hpp"
#include "plot.hpp"

namespace gaitid::cli::html {

/// A trial as the page shows it: fitted, or held out (evaluated at the fitted parameters only).
struct TrialView {
  const identify::TrialFit* fit = nullptr;
  int index = 0;
  bool held_out = false;
  std::string id() const { return (held_out ? "heldout-" : "trial-") + std::to_string(index); }
  std::string title() const;
  const char* color() const { return held_out ? plot::color::kHeldOut : plot::color::kSimulated; }
};

/// The stance time axis: seconds since heel strike, or percent of stance.
struct TimeAxis {
  bool percent = false;
  explicit TimeAxis(const std::string& s) : percent(s == "percent") {}
  plot::Axis axis() const;
  double at(const identify::TrialFit& t, double time) const;
  std::vector<double> of(const identify::TrialFit& t) const;
  std::vector<plot::Span> phases(const identify::TrialFit& t) const;
};

std::string head(const std::string& title);
std::string foot(const std::string& note);
std::string badge(const std::string& text, const std::string& cls);
std::string num(double v, int digits = 4);
/// A table cell with a number, right-aligned.
std::string td(double v, int digits = 4);
std::string td(const std::string& text, const std::string& cls = "");
std::string figure(const std::string& svg, const std::string& caption);
std::string unit_of(const std::string& parameter);

std::string trials_table(const std::vector<TrialView>& trials);
std::string summary_section(const identify::FitReport& r, const std::string& title);
std::string parameters_section(const identify::FitReport& r, const std::string& id, const std::string& title);
std::string correlation_section(const identify::FitReport& r, const std::string& id);
std::string trial_section(const TrialView& v, const TimeAxis& ta);
std::string energy_section(const std::vector<TrialView>& trials);
std::string settings_section(const identify::FitReport& r);

}  // namespace gaitid::cli::html
