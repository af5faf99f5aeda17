#include "gaitid/io/data_dir.hpp"

#include <cstdlib>
#include <filesystem>

#ifndef GAITID_SOURCE_DIR
#define GAITID_SOURCE_DIR "."
#endif

namespace gaitid::io {

std::string data_dir() {
  const char* env = std::getenv("GAITID_DATA_DIR");
  if (env && *env) return std::string(env);
  std::filesystem::path p = std::filesystem::path(GAITID_SOURCE_DIR) / ".." / "shared" / "datasets";
  return p.lexically_normal().string();
}

std::string data_path(const std::string& relative) {
  return (std::filesystem::path(data_dir()) / relative).string();
}

bool running_in_ci() {
  const char* ci = std::getenv("CI");
  if (!ci) return false;
  std::string v(ci);
  for (auto& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return v == "true" || v == "1";
}

}  // namespace gaitid::io
