// libFuzzer target for the C3D trial loader (trial.format c3d, tools/lab/src/format_c3d.cpp): the
// input mutates a small valid walking-like C3D (11 markers: both legs and the shoulders, one type-2 plate under the
// right foot) built once with the tests' C3D writer, so that most inputs get past the reader into
// the loader (lab frame, roles, plate assignment, windows, inverse dynamics); an input whose first
// byte is odd is taken as a whole file instead. The loader's errors (std::runtime_error naming the
// key, io::ReadError) are expected; any other exception, crash or sanitizer report is a bug.
// Build: cmake -DGAITID_BUILD_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ (tools/io/README, "Fuzzing").
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gaitid/io/c3d.hpp"
#include "gaitid/lab/trial_formats.hpp"
#include "gaitid/test/c3d_writer.hpp"

using namespace gaitid;

namespace {
std::vector<std::uint8_t> make_template() {
  test::C3DWriter w;
  w.rate = 100, w.spf = 2, w.frames = 60, w.npoints = 11, w.nchan = 6;
  const char* names[11] = {"R_HIP", "R_KNE", "R_ANK", "R_HEE", "R_MET", "L_HIP", "L_KNE", "L_ANK", "L_HEE", "L_MET", "C_SHO"};
  for (std::size_t k = 0; k < w.frames; ++k) {
    const double t = 0.01 * static_cast<double>(k), x = 0.2 + 1.0 * t, sw = 0.3 * std::sin(6.0 * t);
    std::vector<double> p;
    auto put = [&](double px, double py, double pz) { p.insert(p.end(), {px, py, pz, 0.0}); };
    put(x, -0.1, 0.9), put(0.5 + 0.3 * (x - 0.5), -0.1, 0.5), put(0.5, -0.1, 0.09), put(0.44, -0.1, 0.04), put(0.66, -0.1, 0.03);
    put(x, 0.1, 0.9), put(x - 0.1 + sw, 0.1, 0.5), put(x - 0.2 + sw, 0.1, 0.15), put(x - 0.26 + sw, 0.1, 0.12), put(x - 0.05 + sw, 0.1, 0.1);
    put(x + 0.02, 0.0, 1.45);
    w.points.push_back(p);
  }
  w.analog.assign(6, std::vector<double>(w.frames * w.spf, 0.0));
  for (std::size_t i = 0; i < w.frames * w.spf; ++i) {
    const double t = 0.005 * static_cast<double>(i);
    if (t > 0.1 && t < 0.45) w.analog[2][i] = 700.0 * std::sin(M_PI * (t - 0.1) / 0.35), w.analog[4][i] = -w.analog[2][i] * 0.05;
  }
  w.add({"POINT", "USED", 2, {}, {11}, {}});
  w.add({"POINT", "UNITS", -1, {2}, {}, {"m"}});
  w.add({"POINT", "LABELS", -1, {5, 11}, {}, {names, names + 11}});
  w.add({"POINT", "RATE", 4, {}, {100}, {}});
  w.add({"POINT", "FRAMES", 2, {}, {60}, {}});
  w.add({"POINT", "SCALE", 4, {}, {-1}, {}});
  w.add({"ANALOG", "USED", 2, {}, {6}, {}});
  w.add({"ANALOG", "RATE", 4, {}, {200}, {}});
  w.add({"ANALOG", "GEN_SCALE", 4, {}, {1}, {}});
  w.add({"ANALOG", "SCALE", 4, {6}, {1, 1, 1, 1, 1, 1}, {}});
  w.add({"ANALOG", "OFFSET", 2, {6}, {0, 0, 0, 0, 0, 0}, {}});
  w.add({"ANALOG", "LABELS", -1, {2, 6}, {}, {"FX", "FY", "FZ", "MX", "MY", "MZ"}});
  w.add({"ANALOG", "UNITS", -1, {2, 6}, {}, {"N", "N", "N", "Nm", "Nm", "Nm"}});
  w.add({"FORCE_PLATFORM", "USED", 2, {}, {1}, {}});
  w.add({"FORCE_PLATFORM", "TYPE", 2, {1}, {2}, {}});
  w.add({"FORCE_PLATFORM", "CHANNEL", 2, {6, 1}, {1, 2, 3, 4, 5, 6}, {}});
  w.add({"FORCE_PLATFORM", "CORNERS", 4, {3, 4, 1}, {0.8, 0.2, 0, 0.2, 0.2, 0, 0.2, -0.4, 0, 0.8, -0.4, 0}, {}});
  w.add({"FORCE_PLATFORM", "ORIGIN", 4, {3, 1}, {0, 0, -0.04}, {}});
  return w.build();
}

lab::TrialSpec make_spec(const std::string& path, std::uint8_t knobs) {
  lab::TrialSpec s;
  s.config_path = "fuzz.yaml";
  s.config_dir = ".";
  s.format = "c3d";
  s.name = "fuzz";
  lab::find_trial_format("c3d")->defaults(s);
  s.files = {{"c3d", path}};
  s.mass = 70;
  s.height = (knobs & 1) ? 1.75 : 0.0;  // 0: from the leg markers
  s.stance_side = "r";
  s.strides = {0};
  s.pad_s = (knobs & 2) ? -1.0 : 0.1;
  s.markers = {{"hip_r", "R_HIP"}, {"knee_r", "R_KNE"}, {"ankle_r", "R_ANK"}, {"heel_r", "R_HEE"}, {"met_r", "R_MET"},
               {"hip_l", "L_HIP"}, {"knee_l", "L_KNE"}, {"ankle_l", "L_ANK+L_KNE"}, {"heel_l", "L_HEE"}, {"met_l", "L_MET"}, {"shoulders", "C_SHO"}};
  if (knobs & 4) s.c3d_plates = {{"r", {1}}};
  if (knobs & 8) s.has_standing = true, s.standing = {0.15, 0.3};
  if (knobs & 16) s.c3d_forward = "+x", s.c3d_up = "+z";
  if (knobs & 32) s.smoothing_hz = 0;
  if (knobs & 64) s.belt_mode = "auto";
  s.strict = knobs & 128;
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::uint8_t> base = make_template();
  static const std::string path = "/tmp/gaitid_fuzz_c3d_trial_" + std::to_string(::getpid()) + ".c3d";
  if (size < 2) return 0;
  std::vector<std::uint8_t> file;
  if (data[0] & 1) {
    file.assign(data + 2, data + size);
  } else {
    // (offset hi, offset lo, value) triples XORed into the template; a trailing byte truncates it
    file = base;
    std::size_t i = 2;
    for (; i + 2 < size; i += 3) file[((std::size_t(data[i]) << 8) | data[i + 1]) % file.size()] ^= data[i + 2];
    if (i < size && (data[0] & 2)) file.resize(file.size() * data[i] / 256);
  }
  {
    std::ofstream o(path, std::ios::binary | std::ios::trunc);
    o.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
  }
  try {
    lab::TrialSummary sum;  // the loader's warnings go here, not to stderr
    const auto trials = lab::load_trials(make_spec(path, data[1]), &sum);
    for (const auto& t : trials) t.validate();
#ifdef GAITID_FUZZ_DEBUG
    std::fprintf(stderr, "loaded %zu trial(s)\n", trials.size());
#endif
  } catch (const std::invalid_argument& e) {  // Trial::validate on a trial the loader made: a bug
    std::fprintf(stderr, "invalid trial: %s\n", e.what());
    __builtin_trap();
  } catch (const std::runtime_error& e) {  // io::ReadError, and the loader's errors naming the key (SpecContext::fail)
#ifdef GAITID_FUZZ_DEBUG
    std::fprintf(stderr, "error: %s\n", e.what());
#endif
  }
  return 0;
}
