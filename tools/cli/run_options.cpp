#include "run_options.hpp"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <signal.h>
#include <unistd.h>

namespace gaitid::cli {

namespace fs = std::filesystem;

std::atomic<bool> g_cancel{false};
namespace {
volatile std::sig_atomic_t g_signal = 0;
/// The first signal asks the search to stop (its best point is still written); a second one exits at
/// once with the first one's code (128 + signal).
extern "C" void on_signal(int sig) {
  if (g_signal != 0) _exit(128 + g_signal);
  g_signal = sig;
  g_cancel.store(true);
}
}  // namespace

void install_sigint() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
}

int interrupted_exit_code() { return g_signal != 0 ? 128 + static_cast<int>(g_signal) : 130; }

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
