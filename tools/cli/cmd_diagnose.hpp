#pragma once
// `gaitid diagnose CONFIG [--out DIR]`: baseline fit, residual analysis, catalogue extensions
// refitted and compared (Delta BIC / AIC, likelihood-ratio test, held-out trials), verdict.
#include <atomic>
#include <string>

#include "config.hpp"

namespace gaitid::cli {
/// Writes DIR/diagnosis.yaml, DIR/diagnosis.txt and SVG plots atomically; prints the text.
int cmd_diagnose(const config::Config& c, const std::string& out_dir, unsigned seed, bool seed_set, int threads, bool quiet,
                 const std::atomic<bool>* cancel);
}  // namespace gaitid::cli
