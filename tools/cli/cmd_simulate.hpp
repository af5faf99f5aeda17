#pragma once
// `gaitid simulate CONFIG --out TRIAL.csv [--noise-deg X] [--seed N]`.
#include <string>

#include "config.hpp"

namespace gaitid::cli {
/// Simulates every truth before writing the first file; several stance windows (trial.strides) give
/// OUT_0.csv, OUT_1.csv, ... `cmdline` goes into each file's generated_by line.
int cmd_simulate(const config::Config& c, const std::string& out, double noise, bool noise_set, unsigned seed, bool seed_set,
                 const std::string& cmdline);
}  // namespace gaitid::cli
