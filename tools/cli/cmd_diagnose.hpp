#pragma once
// `gaitid diagnose CONFIG [--out DIR]`: baseline fit, residual analysis, catalogue extensions
// refitted and compared (Delta BIC / AIC, likelihood-ratio test, held-out trials), verdict.
#include <atomic>
#include <string>

#include "config.hpp"
#include "run_options.hpp"

namespace gaitid::cli {
/// Writes DIR/diagnosis.yaml, DIR/diagnosis.txt and SVG plots atomically; prints the text.
int cmd_diagnose(const config::Config& c, const RunOptions& o, const std::atomic<bool>* cancel);
}  // namespace gaitid::cli
