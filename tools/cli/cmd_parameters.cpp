#include "cmd_parameters.hpp"

#include <cstdio>
#include <sstream>

#include "gaitid/identify/parameter_registry.hpp"

namespace gaitid::cli {

std::string parameters_text() {
  std::ostringstream o;
  o << "Fit parameters: write them as model.<name> (a fixed value) or parameters.<name> (fitted), in SI.\n";
  char b[400];
  std::snprintf(b, sizeof b, "  %-24s %-10s %-6s %-8s %-19s %s\n", "name", "unit", "log", "source", "extension", "acts on");
  o << b;
  for (const auto& p : identify::parameter_table()) {
    char src[32] = "-";
    if (p.has_source_value) std::snprintf(src, sizeof src, "%g", p.source_value);
    std::snprintf(b, sizeof b, "  %-24s %-10s %-6s %-8s %-19s %s\n", p.name.c_str(), p.unit.c_str(), p.log_default ? "log" : "linear",
                  src, p.is_extension() ? p.extension.name.c_str() : "-", p.acts_on.c_str());
    o << b;
  }
  return o.str();
}

}  // namespace gaitid::cli
