// libFuzzer target: feeds arbitrary bytes to the C3D and MAT5 readers and the text readers. Any exception
// other than gaitid::io::ReadError, any crash, leak or sanitizer report is a bug.
// Build: cmake -DGAITID_BUILD_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ (gaitid_io should be built with
// -fsanitize=fuzzer-no-link,address,undefined for coverage feedback inside the library).
#include <cstddef>
#include <cstdint>
#include <string>

#include "gaitid/io/c3d.hpp"
#include "gaitid/io/gaitid_csv.hpp"
#include "gaitid/io/mat5.hpp"
#include "gaitid/io/moore2015.hpp"
#include "gaitid/io/opensim.hpp"
#include "gaitid/io/table.hpp"

using namespace gaitid::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t selector = data[0];
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  const std::string text(reinterpret_cast<const char*>(body), n);
  try {
    switch (selector % 7) {
      case 0:
      case 1: {
        C3DFile f = parse_c3d(body, n, "fuzz.c3d");
        (void)f.marker_table();
        (void)f.analog_table();
        break;
      }
      case 2: {
        TrcData d = parse_trc(text, "fuzz.trc");
        try {
          fill_gaps(d.table, 0.1);
        } catch (const ReadError&) {
        }
        break;
      }
      case 3: {
        StorageData d = parse_storage(text, "fuzz.mot");
        if (d.table.rows() > 1 && d.table.rows() < 10000) (void)resample_uniform(d.table, 100.0);
        break;
      }
      case 4: {
        Table t = parse_moore2015_raw(text, "fuzz.csv");
        (void)parse_moore2015_events(text, "fuzz_event.csv");
        if (t.time.back() - t.time.front() < 100.0) (void)resample_uniform(t, 100.0);
        break;
      }
      case 5: {
        Trial tr = parse_gaitid_csv(text, "fuzz_trial.csv");
        Trial back = parse_gaitid_csv(format_gaitid_csv(tr), "roundtrip.csv");
        if (back.table.cols() != tr.table.cols() || back.table.rows() != tr.table.rows()) __builtin_trap();
        break;
      }
      case 6: {
        Mat5Options opt;
        opt.max_inflated_bytes = std::size_t(1) << 24;  // keep zlib bombs within the fuzzer's memory
        Mat5File f = parse_mat5(body, n, "fuzz.mat", opt);
        for (const auto& a : f.arrays)
          if (a.real.size() != (a.dims.empty() ? 0 : a.rows() * a.cols())) __builtin_trap();
        break;
      }
    }
  } catch (const ReadError&) {
    // expected for malformed input
  }
  return 0;
}
