#pragma once
// The options `gaitid fit` and `gaitid diagnose` both take, registered once (add_run_options), and
// what both do with them.
#include <CLI/CLI.hpp>

#include <atomic>
#include <string>
#include <vector>

#include "gaitid/identify/search.hpp"

namespace gaitid::cli {

struct RunOptions {
  std::string config;                  ///< CONFIG
  std::string out;                     ///< --out (the command's default folder)
  long long seed = 1;                  ///< --seed (read wide, checked to 0..2^32-1: -1 is an error, not 4294967295)
  int threads = 0;                     ///< --threads (0: all cores)
  bool quiet = false;                  ///< --quiet
  std::string time_axis = "s";         ///< --time-axis of the HTML page's stance plots: s or percent
  const CLI::Option* seed_option = nullptr;
  bool seed_given() const { return seed_option && seed_option->count() > 0; }
  /// The config's search with --seed and --threads applied.
  identify::SearchOptions search(identify::SearchOptions s) const {
    if (seed_given()) s.seed = static_cast<unsigned>(seed);
    if (threads > 0) s.threads = threads;
    return s;
  }
};

/// CONFIG, --out (`out_what`: what the folder holds), --seed, --threads, --quiet (`quiet_what`) and --set.
inline void add_run_options(CLI::App* cmd, RunOptions& o, std::vector<std::string>& overrides, const std::string& out_what,
                            const std::string& quiet_what) {
  cmd->add_option("CONFIG", o.config, "config file")->required();
  cmd->add_option("--out", o.out, "output folder (" + out_what + ")");
  o.seed_option = cmd->add_option("--seed", o.seed, "search seed (0 to 4294967295)")->check(CLI::Range(0LL, 4294967295LL));
  cmd->add_option("--threads", o.threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_flag("--quiet", o.quiet, quiet_what);
  cmd->add_option("--time-axis", o.time_axis, "time axis of the HTML page's stance plots: s (since heel strike, default) or percent (of stance)")
      ->check(CLI::IsMember({"s", "percent"}));
  cmd->add_option("--set", overrides, "override a config value: dotted.key=value");
}

/// SIGINT, SIGTERM, SIGHUP (Ctrl-C, `timeout`, a batch scheduler, `docker stop`): stop the search, skip
/// the profile, keep and write its best point marked interrupted; a second signal exits at once.
extern std::atomic<bool> g_cancel;
void install_sigint();
/// 128 + the signal that stopped the run: 130 (SIGINT), 143 (SIGTERM), 129 (SIGHUP).
int interrupted_exit_code();

/// Creates the folder and checks that a file can be written in it (before a fit spends minutes).
void ensure_writable_dir(const std::string& dir);

}  // namespace gaitid::cli
