#include "run_options.hpp"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace gaitid::cli {

namespace fs = std::filesystem;

std::atomic<bool> g_cancel{false};
namespace {
extern "C" void on_sigint(int) { g_cancel.store(true); }
}  // namespace

void install_sigint() { std::signal(SIGINT, on_sigint); }

void ensure_writable_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(dir + ": output folder cannot be created (" + ec.message() + ")");
  const std::string probe = (fs::path(dir) / ".gaitid_write_test").string();
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (!f) throw std::runtime_error(dir + ": output folder is not writable");
  std::fclose(f);
  std::remove(probe.c_str());
}

}  // namespace gaitid::cli
