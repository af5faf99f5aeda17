#pragma once
// `gaitid fit CONFIG [--out DIR] [--fixed-from FIT.yaml]`.
#include <string>

#include "config.hpp"
#include "run_options.hpp"

namespace gaitid::cli {
/// --fixed-from FIT.yaml: every parameter of that fit, fixed at its fitted value (declared in the
/// config or not), so that `fit` evaluates the fitted model on the config's trials, e.g. held-out
/// strides. A parameter the config frees but the fit file lacks is an error.
void fix_from_fit(config::Config& c, const std::string& fit_path);
/// Fits, writes DIR/fit.yaml, report.txt and SVG plots atomically and prints the report; 130 when
/// interrupted (the best point so far is written).
int cmd_fit(const config::Config& c, const RunOptions& o);
}  // namespace gaitid::cli
