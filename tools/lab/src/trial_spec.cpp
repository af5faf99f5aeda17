#include "gaitid/lab/trial_spec.hpp"

#include <filesystem>
#include <stdexcept>

#include "gaitid/io/data_dir.hpp"

namespace gaitid::lab {

namespace fs = std::filesystem;

void SpecContext::fail(const std::string& key, const std::string& what) const {
  throw std::runtime_error(path + ": " + key + ": " + what);
}

std::string expand_path(const std::string& p, const std::string& dir) {
  std::string out = p;
  const std::string tok = "${data}";
  for (std::size_t k; (k = out.find(tok)) != std::string::npos;) out.replace(k, tok.size(), io::data_dir());
  if (fs::path(out).is_absolute()) return out;
  return (fs::path(dir) / out).lexically_normal().string();
}

}  // namespace gaitid::lab
