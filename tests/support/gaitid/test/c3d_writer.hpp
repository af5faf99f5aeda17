#pragma once
// A minimal C3D writer for tests (the C3D reader's and the c3d trial format's): header, parameter
// section, points and analog data in any processor format, float or int16.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "gaitid/io/c3d.hpp"

namespace gaitid::test {

using ::gaitid::io::float_to_dec;

// ---------------------------------------------------------------- minimal C3D writer
struct C3DParam {
  std::string group, name;
  int type;  // -1, 1, 2, 4
  std::vector<int> dims;
  std::vector<double> numbers;
  std::vector<std::string> strings;  // for type -1 with dims {len, n}
};

class C3DWriter {
 public:
  int proc = 84;            // 84 Intel, 85 DEC, 86 MIPS
  bool floats = true;       // float data (negative scale) or int16
  double point_scale = 0.1; // |scale|; mm per bit for ints
  double rate = 100;
  std::size_t spf = 10;     // analog samples per frame
  std::size_t frames = 0, npoints = 0, nchan = 0;
  std::vector<std::vector<double>> points;  // [frame][point*4]: x y z residual(-1 invalid)
  std::vector<std::vector<double>> analog;  // [channel][sample] RAW stored value
  std::vector<C3DParam> params;
  std::vector<std::string> groups{"POINT", "ANALOG", "FORCE_PLATFORM", "EVENT"};

  void add(C3DParam p) { params.push_back(std::move(p)); }

  std::vector<std::uint8_t> build() const {
    // parameter section
    std::vector<std::uint8_t> ps = {1, 0x50, 0, static_cast<std::uint8_t>(proc)};
    auto gid = [&](const std::string& g) {
      for (std::size_t i = 0; i < groups.size(); ++i)
        if (groups[i] == g) return static_cast<int>(i + 1);
      return 99;
    };
    std::vector<std::vector<std::uint8_t>> entries;
    for (std::size_t i = 0; i < groups.size(); ++i) {
      std::vector<std::uint8_t> e;
      e.push_back(static_cast<std::uint8_t>(groups[i].size()));
      e.push_back(static_cast<std::uint8_t>(-(static_cast<int>(i) + 1)));
      e.insert(e.end(), groups[i].begin(), groups[i].end());
      e.push_back(0), e.push_back(0);  // offset placeholder
      e.push_back(0);                  // description length
      entries.push_back(e);
    }
    for (const auto& p : params) {
      std::vector<std::uint8_t> e;
      e.push_back(static_cast<std::uint8_t>(p.name.size()));
      e.push_back(static_cast<std::uint8_t>(gid(p.group)));
      e.insert(e.end(), p.name.begin(), p.name.end());
      e.push_back(0), e.push_back(0);
      e.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(p.type)));
      e.push_back(static_cast<std::uint8_t>(p.dims.size()));
      for (int d : p.dims) e.push_back(static_cast<std::uint8_t>(d));
      if (p.type == -1) {
        std::size_t len = p.dims.empty() ? 1 : p.dims[0];
        std::size_t n = 1;
        for (std::size_t k = 1; k < p.dims.size(); ++k) n *= p.dims[k];
        for (std::size_t s = 0; s < n; ++s) {
          std::string str = s < p.strings.size() ? p.strings[s] : "";
          str.resize(len, ' ');
          e.insert(e.end(), str.begin(), str.end());
        }
      } else {
        for (double v : p.numbers) put(e, v, p.type);
      }
      e.push_back(0);  // description
      entries.push_back(e);
    }
    for (std::size_t i = 0; i < entries.size(); ++i) {
      auto& e = entries[i];
      const std::size_t off_pos = 2 + e[0];
      const std::size_t next = (i + 1 == entries.size()) ? 0 : e.size() - off_pos;
      put16(e, off_pos, static_cast<int>(next));
      ps.insert(ps.end(), e.begin(), e.end());
    }
    ps.push_back(0), ps.push_back(0);
    const std::size_t nblocks = (ps.size() + 511) / 512;
    ps.resize(nblocks * 512, 0);
    ps[2] = static_cast<std::uint8_t>(nblocks);
    // header
    std::vector<std::uint8_t> h(512, 0);
    h[0] = 2;
    h[1] = 0x50;
    put16(h, 2, static_cast<int>(npoints));
    put16(h, 4, static_cast<int>(nchan * spf));
    put16(h, 6, 1);
    put16(h, 8, static_cast<int>(frames));
    put16(h, 10, 10);
    putf(h, 12, floats ? -point_scale : point_scale);
    put16(h, 16, static_cast<int>(2 + nblocks));
    put16(h, 18, static_cast<int>(spf));
    putf(h, 20, rate);
    std::vector<std::uint8_t> out(h.size() + ps.size());
    std::copy(h.begin(), h.end(), out.begin());
    std::copy(ps.begin(), ps.end(), out.begin() + static_cast<std::ptrdiff_t>(h.size()));
    const int t = floats ? 4 : 2;
    for (std::size_t f = 0; f < frames; ++f) {
      for (std::size_t i = 0; i < npoints; ++i)
        for (int j = 0; j < 4; ++j) {
          double v = points[f][i * 4 + j];
          if (!floats && j < 3) v = std::round(v / point_scale);
          if (j == 3) v = v < 0 ? -1 : (floats ? 256.0 * 3 + std::round(v / point_scale) : 256 * 3 + std::round(v / point_scale));
          put(out, v, t);
        }
      for (std::size_t s = 0; s < spf; ++s)
        for (std::size_t c = 0; c < nchan; ++c) put(out, analog[c][f * spf + s], t);
    }
    out.resize((out.size() + 511) / 512 * 512, 0);
    return out;
  }

 private:
  void put16(std::vector<std::uint8_t>& b, std::size_t off, int v) const {
    const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
    if (proc == 86) b[off] = u >> 8, b[off + 1] = u & 0xff;
    else b[off] = u & 0xff, b[off + 1] = u >> 8;
  }
  void putf(std::vector<std::uint8_t>& b, std::size_t off, double v) const {
    std::uint8_t x[4];
    float f = static_cast<float>(v);
    if (proc == 85) {
      float_to_dec(f, x);
    } else {
      std::uint32_t u;
      std::memcpy(&u, &f, 4);
      if (proc == 86) x[0] = u >> 24, x[1] = (u >> 16) & 0xff, x[2] = (u >> 8) & 0xff, x[3] = u & 0xff;
      else x[0] = u & 0xff, x[1] = (u >> 8) & 0xff, x[2] = (u >> 16) & 0xff, x[3] = u >> 24;
    }
    std::memcpy(&b[off], x, 4);
  }
  void put(std::vector<std::uint8_t>& b, double v, int type) const {
    const std::size_t off = b.size();
    b.resize(off + static_cast<std::size_t>(std::abs(type)));
    if (type == 1) b[off] = static_cast<std::uint8_t>(v);
    else if (type == 2) put16(b, off, static_cast<int>(v));
    else putf(b, off, v);
  }
};

}  // namespace gaitid::test
