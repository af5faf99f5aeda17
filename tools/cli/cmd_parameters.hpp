#pragma once
// `gaitid parameters`: the parameter table (identify/parameter_registry.hpp) as text.
#include <string>

namespace gaitid::cli {
/// One line per parameter: name (the model.<name> and parameters.<name> key), SI unit, default transform,
/// the source's hand-tuned value, the catalogue extension it is, and where it acts.
std::string parameters_text();
}  // namespace gaitid::cli
