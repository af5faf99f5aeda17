// libFuzzer target (issue 18): arbitrary bytes as a gaitid config (first byte even) or as a fit.yaml
// (odd), read by the config reader and by `gaitid report`'s fit.yaml reader. The only acceptable outcome
// of bad input is the reader's own error: config::ConfigError for a config, std::runtime_error naming
// the file for a fit.yaml. yaml-cpp's exceptions leaking through (they carry no file name), any other
// exception, a crash, a hang or a sanitizer report is a bug.
// Build: cmake -DGAITID_BUILD_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
//   -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" && make fuzz_config
// Run:   build-fuzz/tests/config/fuzz_config -runs=1000000 -max_len=4096 CORPUS_DIR  (seed it with configs/*.yaml)
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "config.hpp"
#include "fit_yaml.hpp"

namespace {
const std::string& scratch() {
  static const std::string p = "/dev/shm/gaitid_fuzz_config_" + std::to_string(getpid()) + ".yaml";
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool config = (data[0] & 1) == 0;
  {
    std::ofstream f(scratch(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    if (config) {
      (void)gaitid::config::load_config(scratch(), {});
    } else {
      (void)gaitid::cli::fit_from_yaml(scratch());
    }
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "yaml-cpp's exception leaked without a file name: %s\n", e.what());
    std::abort();
  } catch (const gaitid::config::ConfigError&) {
  } catch (const std::runtime_error& e) {
    if (config) {
      std::fprintf(stderr, "config: not a ConfigError: %s\n", e.what());
      std::abort();
    }
    if (std::string(e.what()).find(scratch()) == std::string::npos) {
      std::fprintf(stderr, "fit.yaml: the error does not name the file: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
