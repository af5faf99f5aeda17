#include "gaitid/io/c3d.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "text_util.hpp"

namespace gaitid::io {

float dec_to_float(const std::uint8_t b[4]) {
  const std::uint32_t u = (std::uint32_t(b[1]) << 24) | (std::uint32_t(b[0]) << 16) |
                          (std::uint32_t(b[3]) << 8) | std::uint32_t(b[2]);
  const int e = static_cast<int>((u >> 23) & 0xff);
  if (e == 0) return 0.0f;  // zero (sign 1 with e 0 is a DEC "reserved operand"; read as 0)
  const double mant = (double(0x800000u | (u & 0x7fffffu))) / double(1u << 24);
  const double v = std::ldexp(mant, e - 128);
  return static_cast<float>((u >> 31) ? -v : v);
}

void float_to_dec(float value, std::uint8_t b[4]) {
  std::uint32_t u = 0;
  if (value != 0.0f && std::isfinite(value)) {
    int ex = 0;
    const double m = std::frexp(std::fabs(double(value)), &ex);  // m in [0.5, 1)
    int e = ex + 128;
    std::uint32_t f = static_cast<std::uint32_t>(std::llround((m - 0.5) * double(1u << 24)));
    if (f >= 0x800000u) {
      f = 0;
      ++e;
    }
    if (e > 0) {
      if (e > 255) {
        e = 255;
        f = 0x7fffffu;
      }
      u = (value < 0 ? 0x80000000u : 0u) | (std::uint32_t(e) << 23) | f;
    }
  }
  b[1] = static_cast<std::uint8_t>(u >> 24);
  b[0] = static_cast<std::uint8_t>(u >> 16);
  b[3] = static_cast<std::uint8_t>(u >> 8);
  b[2] = static_cast<std::uint8_t>(u);
}

namespace {
// Float to integer without undefined behaviour for NaN or out-of-range values.
long to_long(double v) {
  if (!(v == v)) return -1;
  if (v > 1e15) return 1000000000000000L;
  if (v < -1e15) return -1000000000000000L;
  return static_cast<long>(v);
}
}  // namespace

long C3DParameter::unsigned_int(std::size_t i) const {
  double v = values.at(i);
  if (type == 2 && v < 0) v += 65536.0;
  return to_long(v);
}

namespace {

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string rtrim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0' || s.back() == '\t' ||
                        s.back() == '\r' || s.back() == '\n'))
    s.pop_back();
  return s;
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(8);
  o << v;
  return o.str();
}

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n, const std::string& src) : d_(d), n_(n), src_(src) {}
  std::size_t size() const { return n_; }
  void need(std::size_t off, std::size_t len, const std::string& what) const {
    if (off > n_ || len > n_ - off)
      throw ReadError(src_, at_byte(off), what + " (" + std::to_string(len) + " bytes)",
                      "end of file at byte " + std::to_string(n_) + " (truncated file)");
  }
  std::uint8_t u8(std::size_t off) const { return d_[off]; }
  std::int8_t i8(std::size_t off) const { return static_cast<std::int8_t>(d_[off]); }
  std::uint16_t u16(std::size_t off) const {
    return big_ ? std::uint16_t((d_[off] << 8) | d_[off + 1]) : std::uint16_t(d_[off] | (d_[off + 1] << 8));
  }
  std::int16_t i16(std::size_t off) const { return static_cast<std::int16_t>(u16(off)); }
  float f32(std::size_t off) const {
    if (dec_) return dec_to_float(d_ + off);
    std::uint32_t u;
    if (big_)
      u = (std::uint32_t(d_[off]) << 24) | (std::uint32_t(d_[off + 1]) << 16) |
          (std::uint32_t(d_[off + 2]) << 8) | d_[off + 3];
    else
      u = (std::uint32_t(d_[off + 3]) << 24) | (std::uint32_t(d_[off + 2]) << 16) |
          (std::uint32_t(d_[off + 1]) << 8) | d_[off];
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  void set_processor(int p) {
    big_ = (p == 86);
    dec_ = (p == 85);
  }
  const std::uint8_t* data() const { return d_; }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::string src_;
  bool big_ = false, dec_ = false;
};

std::string pname(const std::string& g, const std::string& n) { return "parameter " + g + ":" + n; }

// Strings of a parameter and its continuations (LABELS, LABELS2, LABELS3, ...).
std::vector<std::string> strings_ext(const C3DFile& f, const std::string& g, const std::string& n) {
  std::vector<std::string> out;
  if (auto* p = f.find(g, n)) out = p->strings;
  for (int k = 2; k < 100; ++k) {
    auto* p = f.find(g, n + std::to_string(k));
    if (!p) break;
    out.insert(out.end(), p->strings.begin(), p->strings.end());
  }
  return out;
}
std::vector<double> values_ext(const C3DFile& f, const std::string& g, const std::string& n) {
  std::vector<double> out;
  if (auto* p = f.find(g, n)) out = p->values;
  for (int k = 2; k < 100; ++k) {
    auto* p = f.find(g, n + std::to_string(k));
    if (!p) break;
    out.insert(out.end(), p->values.begin(), p->values.end());
  }
  return out;
}

double length_unit_to_m(const std::string& u, const std::string& src, const std::string& where) {
  const std::string l = detail::lower(detail::trim(u));
  if (l.empty() || l == "mm") return 1e-3;
  if (l == "cm") return 1e-2;
  if (l == "m") return 1.0;
  throw ReadError(src, where, "a length unit mm, cm or m", "'" + u + "'");
}

void read_parameters(const Bytes& b, std::size_t start, C3DFile& f) {
  const std::string& src = f.source;
  const std::size_t nblocks = b.u8(start + 2);
  std::size_t end = b.size();
  if (nblocks > 0) end = std::min(end, start + nblocks * 512);
  std::size_t pos = start + 4;
  for (int guard = 0; guard < 100000; ++guard) {
    if (pos + 2 > end) break;
    const int nchar = b.i8(pos);
    const int id = b.i8(pos + 1);
    if (nchar == 0 || id == 0) break;
    const std::size_t len = static_cast<std::size_t>(std::abs(nchar));
    b.need(pos + 2, len + 2, "a parameter/group name and offset");
    std::string name = upper(rtrim(std::string(reinterpret_cast<const char*>(b.data() + pos + 2), len)));
    const std::size_t off_pos = pos + 2 + len;
    const int next = b.i16(off_pos);
    std::size_t q = off_pos + 2;
    if (id < 0) {
      C3DGroup g;
      g.id = -id;
      g.name = name;
      g.locked = nchar < 0;
      b.need(q, 1, "the description length of group " + name);
      const std::size_t dl = b.u8(q);
      b.need(q + 1, dl, "the description of group " + name);
      g.description = rtrim(std::string(reinterpret_cast<const char*>(b.data() + q + 1), dl));
      f.groups.push_back(g);
    } else {
      C3DParameter p;
      p.offset = pos;
      p.name = name;
      p.locked = nchar < 0;
      p.group = "#" + std::to_string(id);  // resolved after all groups are read
      b.need(q, 2, "the type and dimension count of parameter " + name);
      p.type = b.i8(q);
      const std::size_t nd = b.u8(q + 1);
      q += 2;
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
        throw ReadError(src, at_byte(q - 2) + " (parameter " + name + ")",
                        "a data type -1, 1, 2 or 4", std::to_string(p.type));
      b.need(q, nd, "the dimensions of parameter " + name);
      std::size_t count = 1;
      for (std::size_t k = 0; k < nd; ++k) {
        p.dims.push_back(b.u8(q + k));
        count *= b.u8(q + k);
        if (count > b.size())  // cannot fit in the file (and would overflow further on)
          throw ReadError(src, at_byte(q + k) + " (parameter " + name + ")",
                          "dimensions whose product fits in the file (" + std::to_string(b.size()) + " bytes)",
                          "a product above " + std::to_string(count) + " after " + std::to_string(k + 1) +
                              " of " + std::to_string(nd) + " dimensions");
      }
      q += nd;
      const std::size_t elem = static_cast<std::size_t>(std::abs(p.type));
      b.need(q, count * elem, "the data of parameter " + name);
      if (p.type == -1) {
        const char* c = reinterpret_cast<const char*>(b.data() + q);
        if (nd == 0) {
          p.strings.push_back(rtrim(std::string(c, 1)));
        } else {
          const std::size_t slen = p.dims[0];
          const std::size_t nstr = slen ? count / slen : 0;
          for (std::size_t s = 0; s < nstr; ++s) p.strings.push_back(rtrim(std::string(c + s * slen, slen)));
          if (nd == 1) p.strings.resize(1);  // a single string (possibly empty)
        }
      } else {
        p.values.resize(count);
        for (std::size_t k = 0; k < count; ++k) {
          const std::size_t o = q + k * elem;
          p.values[k] = p.type == 1 ? double(b.u8(o)) : p.type == 2 ? double(b.i16(o)) : double(b.f32(o));
        }
      }
      q += count * elem;
      b.need(q, 1, "the description length of parameter " + name);
      const std::size_t dl = b.u8(q);
      b.need(q + 1, dl, "the description of parameter " + name);
      p.description = rtrim(std::string(reinterpret_cast<const char*>(b.data() + q + 1), dl));
      f.parameters.push_back(std::move(p));
    }
    if (next == 0) break;
    if (next < 0)
      throw ReadError(src, at_byte(off_pos) + " (entry " + name + ")",
                      "a positive offset to the next parameter", std::to_string(next));
    pos = off_pos + static_cast<std::size_t>(next);
  }
  for (auto& p : f.parameters) {
    const int id = std::atoi(p.group.c_str() + 1);
    std::string g;
    for (const auto& gr : f.groups)
      if (gr.id == id) g = gr.name;
    p.group = g.empty() ? "GROUP" + std::to_string(id) : g;
  }
}

// Why four CORNERS cannot be a force plate's surface ("" when they can): exporters leave
// uninitialised memory there for plates they did not set up (FP_Type1.c3d's plates 2-4).
std::string corner_problem(const std::array<Eigen::Vector3d, 4>& c) {
  for (const auto& p : c)
    if (!p.allFinite() || p.norm() > 100.0) return "a corner lies " + (p.allFinite() ? fmt(p.norm()) + " m" : std::string("at a non-finite place")) + " from the lab origin (expected within 100 m)";
  double lo = 1e300, hi = 0;
  for (int k = 0; k < 4; ++k) {
    const double e = (c[k] - c[(k + 1) % 4]).norm();
    lo = std::min(lo, e), hi = std::max(hi, e);
  }
  if (lo < 0.05 || hi > 10.0) return "edges of " + fmt(lo) + " to " + fmt(hi) + " m (expected 0.05-10 m)";
  const double d1 = (c[0] - c[2]).norm(), d2 = (c[1] - c[3]).norm();
  if (std::fabs(d1 - d2) > 0.1 * std::max(d1, d2)) return "diagonals of " + fmt(d1) + " and " + fmt(d2) + " m (not a rectangle)";
  return "";
}

// Length unit of an analog channel (type-1 COP channels) to metres; the point unit when unknown.
double channel_length_to_m(const C3DFile& f, int channel) {
  const std::string u = detail::lower(detail::trim(channel < (int)f.analog_units.size() ? f.analog_units[channel] : ""));
  if (u == "m") return 1.0;
  if (u == "cm") return 1e-2;
  if (u == "mm") return 1e-3;
  return f.point_unit_to_m;
}

// Force plates (C3D user guide, FORCE_PLATFORM group; Kistler's formulae for type 3):
//   type 1: channels Fx Fy Fz (N), COPx COPy (plate axes, from the surface centre) and Tz (free moment);
//   type 2: Fx Fy Fz Mx My Mz about the transducer origin, plate axes;
//   type 3: Kistler's eight channels fx12 fx34 fy14 fy23 fz1 fz2 fz3 fz4, ORIGIN = (a, b, az0), the
//           sensor offsets and the depth of the sensor plane, and the COP correction FPCOPPOLY;
//   type 4: as type 2 after the 6x6 CAL_MATRIX (column-major).
// ZERO = [first, last] (1-based frames of this file, first <= last) subtracts each channel's mean over
// those frames (not the type-1 COP and free-moment channels, which the amplifier computed).
void compute_plates(C3DFile& f, const C3DOptions& opt) {
  const auto* used = f.find("FORCE_PLATFORM", "USED");
  if (!used || used->values.empty()) return;
  const long n = to_long(used->values[0]);
  if (n <= 0) return;
  if (n > 1000)
    throw ReadError(f.source, pname("FORCE_PLATFORM", "USED"), "a plate count below 1000", std::to_string(n));
  const auto& type = f.get("FORCE_PLATFORM", "TYPE");
  const auto& chan = f.get("FORCE_PLATFORM", "CHANNEL");
  const auto& corners = f.get("FORCE_PLATFORM", "CORNERS");
  const auto& origin = f.get("FORCE_PLATFORM", "ORIGIN");
  const auto* cal = f.find("FORCE_PLATFORM", "CAL_MATRIX");
  const auto* poly = f.find("FORCE_PLATFORM", "FPCOPPOLY");
  const auto* zero = f.find("FORCE_PLATFORM", "ZERO");
  const std::size_t rows = chan.dims.empty() ? 6 : static_cast<std::size_t>(chan.dims[0]);
  auto need_count = [&](const C3DParameter& p, std::size_t count) {
    if (p.values.size() < count)
      throw ReadError(f.source, pname(p.group, p.name), std::to_string(count) + " values for " +
                                                            std::to_string(n) + " plates",
                      std::to_string(p.values.size()));
  };
  need_count(type, n);
  need_count(chan, rows * n);
  need_count(corners, 12 * n);
  need_count(origin, 3 * n);
  const std::size_t ns = f.analog_samples();
  // Baseline frames (0-based, inclusive), or none.
  long z0 = -1, z1 = -1;
  if (zero && zero->values.size() >= 2) {
    const long a = zero->unsigned_int(0), b = zero->unsigned_int(1);
    if (a >= 1 && b >= a && f.frames > 0) {
      z0 = a - 1;
      z1 = std::min<long>(b - 1, static_cast<long>(f.frames) - 1);
      if (z0 > z1) z0 = z1 = -1;
    }
  }
  for (long p = 0; p < n; ++p) {
    C3DForcePlate pl;
    pl.type = static_cast<int>(std::clamp<long>(to_long(type.values[p]), -1000, 1000));
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 3; ++j) pl.corners[k][j] = corners.values[(p * 4 + k) * 3 + j] * f.point_unit_to_m;
    for (int j = 0; j < 3; ++j) pl.origin[j] = origin.values[p * 3 + j] * f.point_unit_to_m;
    pl.centre = (pl.corners[0] + pl.corners[1] + pl.corners[2] + pl.corners[3]) / 4.0;
    const std::string bad = corner_problem(pl.corners);
    if (!bad.empty()) {
      pl.centre.setConstant(std::nan(""));
      pl.note = "implausible FORCE_PLATFORM:CORNERS: " + bad;
      f.plates.push_back(pl);
      continue;
    }
    Eigen::Vector3d x = pl.corners[0] - pl.corners[1], y = pl.corners[0] - pl.corners[3];
    Eigen::Vector3d z = x.cross(y);
    if (x.norm() > 0 && z.norm() > 0) {
      x.normalize();
      z.normalize();
      y = z.cross(x);
      pl.axes.col(0) = x;
      pl.axes.col(1) = y;
      pl.axes.col(2) = z;
    }
    const std::size_t nch = pl.type == 3 ? 8 : 6;
    if (pl.type < 1 || pl.type > 4) pl.note = "type " + std::to_string(pl.type) + " is not supported (types 1-4 are)";
    else if (pl.type == 4 && !cal) pl.note = "type 4 without FORCE_PLATFORM:CAL_MATRIX";
    else if (rows < nch) pl.note = "FORCE_PLATFORM:CHANNEL has " + std::to_string(rows) + " rows, type " + std::to_string(pl.type) + " needs " + std::to_string(nch);
    if (!pl.note.empty()) {
      f.plates.push_back(pl);
      continue;
    }
    pl.channels.resize(nch);
    for (std::size_t j = 0; j < nch; ++j) {
      const long c = to_long(chan.values[p * rows + j]) - 1;
      if (c < 0 || c >= to_long(f.analog_count()))
        throw ReadError(f.source, pname("FORCE_PLATFORM", "CHANNEL"),
                        "analog channels 1.." + std::to_string(f.analog_count()) + " for plate " +
                            std::to_string(p + 1),
                        std::to_string(c + 1));
      pl.channels[j] = static_cast<int>(c);
    }
    // Moment unit from ANALOG:UNITS of the Mx channel (type 1: Tz; type 3 has no moment channels: its
    // moments are forces times ORIGIN's lengths, already in N·m).
    const int mchan = pl.type == 1 ? pl.channels[5] : pl.type == 3 ? -1 : pl.channels[3];
    std::string mu = detail::lower(mchan >= 0 && mchan < (int)f.analog_units.size() ? f.analog_units[mchan] : "");
    mu.erase(std::remove_if(mu.begin(), mu.end(), [](char c) { return c == ' ' || c == '.' || c == '*'; }), mu.end());
    if (pl.type == 3) pl.moment_scale = 1.0;
    else if (mu == "nm") pl.moment_scale = 1.0;
    else if (mu == "nmm") pl.moment_scale = 1e-3;
    else pl.moment_scale = f.point_unit_to_m;  // unknown: assume the point length unit
    Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Identity();
    if (pl.type == 4) {
      need_count(*cal, 36 * (p + 1));
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) C(r, c) = cal->values[p * 36 + c * 6 + r];
    }
    std::array<double, 12> cp{};  // type 3: FPCOPPOLY Px1..Px6, Py1..Py6 (mm)
    if (pl.type == 3 && poly && poly->values.size() >= static_cast<std::size_t>(12 * (p + 1)))
      for (int k = 0; k < 12; ++k) cp[k] = poly->values[p * 12 + k];
    // Baseline of each channel over the ZERO frames (type 1: forces only).
    std::vector<double> base(nch, 0.0);
    if (z0 >= 0) {
      pl.zero_frames = {static_cast<int>(z0 + 1), static_cast<int>(z1 + 1)};
      const std::size_t a = static_cast<std::size_t>(z0) * f.analog_per_frame, b = static_cast<std::size_t>(z1 + 1) * f.analog_per_frame;
      for (std::size_t j = 0; j < (pl.type == 1 ? 3 : nch); ++j) {
        double s = 0;
        for (std::size_t i = a; i < b && i < ns; ++i) s += f.analog[pl.channels[j]][i];
        base[j] = b > a ? s / static_cast<double>(std::min(b, ns) - a) : 0.0;
      }
    }
    // ORIGIN: vector between the transducer origin O and the surface centre, in plate axes.
    // Files disagree on its direction; take the one that puts the surface above O. Type 3 stores the
    // sensor offsets a, b in its x, y: O lies under the centre, az0 below the surface.
    const Eigen::Vector3d zl = pl.axes.col(2);
    Eigen::Index up_axis;
    zl.cwiseAbs().maxCoeff(&up_axis);
    const double s = zl[up_axis] >= 0 ? 1.0 : -1.0;  // plate z along (+1) or against lab up
    Eigen::Vector3d oc = pl.type == 3 ? Eigen::Vector3d(0, 0, pl.origin.z()) : pl.origin;  // O -> surface centre, plate axes
    if (oc.z() * s < 0) oc = -oc;
    const double h = oc.z();
    const double a3 = pl.origin.x(), b3 = pl.origin.y();  // type 3 sensor offsets (m)
    const double cop_unit = pl.type == 1 ? channel_length_to_m(f, pl.channels[3]) : 1.0;
    pl.force.resize(ns);
    pl.moment.resize(ns);
    pl.cop.resize(ns);
    const double nan = std::nan("");
    std::vector<double> tz(ns, nan);
    for (std::size_t i = 0; i < ns; ++i) {
      double ch[8];
      for (std::size_t j = 0; j < nch; ++j) ch[j] = f.analog[pl.channels[j]][i] - base[j];
      Eigen::Vector3d F, M;  // plate axes; M about O (types 2-4)
      if (pl.type == 3) {
        F = Eigen::Vector3d(ch[0] + ch[1], ch[2] + ch[3], ch[4] + ch[5] + ch[6] + ch[7]);
        M = Eigen::Vector3d(b3 * (ch[4] + ch[5] - ch[6] - ch[7]), a3 * (-ch[4] + ch[5] + ch[6] - ch[7]),
                            b3 * (-ch[0] + ch[1]) + a3 * (ch[2] - ch[3]));
      } else if (pl.type == 1) {
        F = Eigen::Vector3d(ch[0], ch[1], ch[2]);
        M.setZero();
      } else {
        Eigen::Matrix<double, 6, 1> raw;
        for (int j = 0; j < 6; ++j) raw[j] = ch[j];
        raw.tail<3>() *= pl.moment_scale;
        if (pl.type == 4) raw = C * raw;
        F = raw.head<3>(), M = raw.tail<3>();
      }
      Eigen::Vector3d cop_lab(nan, nan, nan);
      if (pl.type == 1) {
        const double x = ch[3] * cop_unit, y = ch[4] * cop_unit;
        if (std::fabs(F.z()) >= opt.cop_threshold && std::isfinite(x) && std::isfinite(y)) {
          tz[i] = ch[5] * pl.moment_scale;
          cop_lab = pl.centre + pl.axes * Eigen::Vector3d(x, y, 0.0);
        }
      } else if (std::fabs(F.z()) >= opt.cop_threshold) {
        // COP on the surface (z = h in plate axes from O): horizontal moments vanish there.
        double x = (h * F.x() - M.y()) / F.z();
        double y = (M.x() + h * F.y()) / F.z();
        if (pl.type == 3) {  // Kistler's correction, in mm: x' = x - dx(x, y), y' = y - dy(x, y)
          const double xm = x * 1e3, ym = y * 1e3;
          const double dx = (cp[0] * std::pow(ym, 4) + cp[1] * ym * ym + cp[2]) * xm * xm * xm +
                            (cp[3] * std::pow(ym, 4) + cp[4] * ym * ym + cp[5]) * xm;
          const double dy = (cp[6] * std::pow(xm, 4) + cp[7] * xm * xm + cp[8]) * ym * ym * ym +
                            (cp[9] * std::pow(xm, 4) + cp[10] * xm * xm + cp[11]) * ym;
          x = (xm - dx) * 1e-3, y = (ym - dy) * 1e-3;
        }
        tz[i] = M.z() - x * F.y() + y * F.x();
        const Eigen::Vector3d d(x, y, h);
        cop_lab = pl.centre + pl.axes * (d - oc);
      }
      pl.force[i] = pl.axes * F;
      pl.cop[i] = cop_lab;
    }
    // Polarity: the reaction on the subject points up while the plate is loaded. Files differ in
    // whether the channels carry the action or the reaction; decide from loaded samples
    // (|vertical| > 200 N) and keep the file's sign when the plate never carries that much.
    double sum_up = 0;
    for (const auto& F : pl.force)
      if (std::fabs(F[up_axis]) > 200.0) sum_up += F[up_axis];
    pl.sign = sum_up < 0 ? -1.0 : 1.0;
    for (std::size_t i = 0; i < ns; ++i) {
      pl.force[i] *= pl.sign;
      pl.moment[i] = std::isnan(tz[i]) ? Eigen::Vector3d(nan, nan, nan)
                                       : Eigen::Vector3d(pl.sign * (pl.axes * Eigen::Vector3d(0, 0, tz[i])));
    }
    pl.up_axis = static_cast<int>(up_axis);
    pl.supported = true;
    f.plates.push_back(std::move(pl));
  }
}

void read_events(C3DFile& f) {
  const auto* used = f.find("EVENT", "USED");
  if (!used || used->values.empty()) return;
  const long n = to_long(used->values[0]);
  if (n <= 0) return;
  const auto& times = f.get("EVENT", "TIMES");
  if (times.values.size() < static_cast<std::size_t>(2 * n))
    throw ReadError(f.source, pname("EVENT", "TIMES"), std::to_string(2 * n) + " values for " +
                                                          std::to_string(n) + " events (EVENT:USED)",
                    std::to_string(times.values.size()));
  const auto* ctx = f.find("EVENT", "CONTEXTS");
  const auto* lab = f.find("EVENT", "LABELS");
  const auto* des = f.find("EVENT", "DESCRIPTIONS");
  for (long i = 0; i < n; ++i) {
    C3DEvent e;
    e.time = times.values[2 * i] * 60.0 + times.values[2 * i + 1];
    if (ctx) e.context = ctx->text(i);
    if (lab) e.label = lab->text(i);
    if (des) e.description = des->text(i);
    f.events.push_back(e);
  }
  std::stable_sort(f.events.begin(), f.events.end(),
                   [](const C3DEvent& a, const C3DEvent& b) { return a.time < b.time; });
}

}  // namespace

const C3DParameter* C3DFile::find(const std::string& group, const std::string& name) const {
  const std::string g = upper(group), n = upper(name);
  for (const auto& p : parameters)
    if (p.group == g && p.name == n) return &p;
  return nullptr;
}

const C3DParameter& C3DFile::get(const std::string& group, const std::string& name) const {
  if (auto* p = find(group, name)) return *p;
  throw ReadError(source, pname(upper(group), upper(name)), "the parameter to be present", "no such parameter");
}

int C3DFile::point_index(const std::string& label) const {
  for (std::size_t i = 0; i < point_labels.size(); ++i)
    if (point_labels[i] == label) return static_cast<int>(i);
  std::string list;
  for (std::size_t i = 0; i < point_labels.size(); ++i) list += (i ? ", " : "") + point_labels[i];
  throw ReadError(source, "no point '" + label + "'; the file has the points: " + list);
}

Eigen::Vector3d C3DFile::point(std::size_t frame, std::size_t index) const {
  const std::size_t o = (frame * point_labels.size() + index) * 3;
  return Eigen::Vector3d(points.at(o), points.at(o + 1), points.at(o + 2));
}

Table C3DFile::marker_table() const {
  Table t;
  t.source = source;
  const std::size_t np = point_labels.size();
  t.time.resize(frames);
  for (std::size_t k = 0; k < frames; ++k) t.time[k] = frame_time(k);
  for (std::size_t i = 0; i < np; ++i)
    for (int j = 0; j < 3; ++j) {
      t.names.push_back(point_labels[i] + (j == 0 ? ".x" : j == 1 ? ".y" : ".z"));
      t.units.push_back("m");
      std::vector<double> v(frames);
      for (std::size_t k = 0; k < frames; ++k) v[k] = points[(k * np + i) * 3 + j];
      t.columns.push_back(std::move(v));
    }
  return t;
}

Table C3DFile::analog_table() const {
  Table t;
  t.source = source;
  const std::size_t ns = analog_samples();
  t.time.resize(ns);
  for (std::size_t k = 0; k < ns; ++k) t.time[k] = analog_time(k);
  for (std::size_t c = 0; c < analog.size(); ++c) {
    t.names.push_back(c < analog_labels.size() ? analog_labels[c] : "channel" + std::to_string(c + 1));
    t.units.push_back(c < analog_units.size() ? analog_units[c] : "");
    t.columns.push_back(analog[c]);
  }
  return t;
}

C3DFile parse_c3d(const std::uint8_t* data, std::size_t size, const std::string& src,
                  const C3DOptions& opt) {
  C3DFile f;
  f.source = src;
  Bytes b(data, size, src);
  b.need(0, 512, "the 512-byte C3D header block");
  if (b.u8(1) != 0x50)
    throw ReadError(src, at_byte(1), "the C3D key byte 0x50 (80)", std::to_string(b.u8(1)) + " (not a C3D file)");
  const std::size_t param_block = b.u8(0);
  if (param_block < 2)
    throw ReadError(src, at_byte(0), "a parameter section block number >= 2", std::to_string(param_block));
  const std::size_t pstart = (param_block - 1) * 512;
  b.need(pstart, 4, "the parameter section header at block " + std::to_string(param_block));
  f.processor = b.u8(pstart + 3);
  if (f.processor != 84 && f.processor != 85 && f.processor != 86)
    throw ReadError(src, at_byte(pstart + 3), "processor type 84 (Intel), 85 (DEC) or 86 (MIPS)",
                    std::to_string(f.processor));
  b.set_processor(f.processor);
  const std::size_t npoints = b.u16(2);
  const std::size_t analog_total = b.u16(4);
  f.first_frame = b.u16(6);
  f.last_frame = b.u16(8);
  f.point_scale = b.f32(12);
  const std::size_t data_block = b.u16(16);
  const std::size_t spf = b.u16(18);
  f.point_rate = b.f32(20);
  read_parameters(b, pstart, f);

  if (auto* p = f.find("POINT", "RATE"); p && !p->values.empty() && p->values[0] > 0) f.point_rate = p->values[0];
  if (!(f.point_rate > 0) || !std::isfinite(f.point_rate) || f.point_rate > 1e6)
    throw ReadError(src, at_byte(20) + " / POINT:RATE", "a positive frame rate", fmt(f.point_rate));
  f.float_data = f.point_scale < 0;
  if (auto* p = f.find("POINT", "SCALE"); p && !p->values.empty() && p->values[0] != 0) {
    if ((p->values[0] < 0) != f.float_data)
      throw ReadError(src, pname("POINT", "SCALE"), "the same sign as the header scale " + fmt(f.point_scale),
                      fmt(p->values[0]));
  }
  if (!std::isfinite(f.point_scale))
    throw ReadError(src, at_byte(12), "a finite point scale factor", fmt(f.point_scale));
  // frame count
  long frames = (f.last_frame >= f.first_frame) ? f.last_frame - f.first_frame + 1 : 0;
  if (auto* p = f.find("POINT", "FRAMES"); p && !p->values.empty()) {
    const long pf = p->unsigned_int(0);
    if (f.last_frame == 65535 || (pf > frames && frames == 0)) frames = pf;
    if (auto* a = f.find("TRIAL", "ACTUAL_END_FIELD"); a && a->values.size() >= 2 && f.last_frame == 65535) {
      const long end = a->unsigned_int(0) + 65536L * a->unsigned_int(1);
      long start = f.first_frame;
      if (auto* s = f.find("TRIAL", "ACTUAL_START_FIELD"); s && s->values.size() >= 2)
        start = s->unsigned_int(0) + 65536L * s->unsigned_int(1);
      if (end >= start) frames = end - start + 1;
    }
  }
  f.frames = static_cast<std::size_t>(std::max(0L, frames));
  // data start
  std::size_t dblock = data_block;
  if (dblock == 0) {
    if (auto* p = f.find("POINT", "DATA_START"); p && !p->values.empty()) dblock = p->unsigned_int(0);
  }
  if (dblock < 2)
    throw ReadError(src, at_byte(16), "a data section block number >= 2", std::to_string(dblock));
  f.data_offset = (dblock - 1) * 512;
  // points
  f.point_units = "mm";
  if (auto* p = f.find("POINT", "UNITS")) f.point_units = p->text();
  f.point_unit_to_m = length_unit_to_m(f.point_units, src, pname("POINT", "UNITS"));
  f.point_labels = strings_ext(f, "POINT", "LABELS");
  f.point_descriptions = strings_ext(f, "POINT", "DESCRIPTIONS");
  f.point_labels.resize(npoints);
  for (std::size_t i = 0; i < npoints; ++i)
    if (f.point_labels[i].empty()) f.point_labels[i] = "point" + std::to_string(i + 1);
  f.point_descriptions.resize(npoints);
  // analog layout
  std::size_t nchan = 0;
  f.analog_per_frame = 0;
  if (analog_total > 0) {
    std::size_t per = spf;
    if (per == 0) {
      if (auto* r = f.find("ANALOG", "RATE"); r && !r->values.empty() && r->values[0] > 0)
        {
          const double q = r->values[0] / f.point_rate;
          per = (q > 0 && q < 65536) ? static_cast<std::size_t>(std::lround(q)) : 0;
        }
    }
    if (per == 0 || analog_total % per != 0)
      throw ReadError(src, at_byte(18), "analog samples per frame dividing the " +
                                            std::to_string(analog_total) + " analog values per frame",
                      std::to_string(per));
    nchan = analog_total / per;
    f.analog_per_frame = per;
    if (auto* u = f.find("ANALOG", "USED"); u && !u->values.empty() && u->unsigned_int(0) != to_long(nchan))
      throw ReadError(src, pname("ANALOG", "USED"), std::to_string(nchan) + " channels (from the header)",
                      std::to_string(u->unsigned_int(0)));
  }
  f.analog_rate = f.point_rate * static_cast<double>(f.analog_per_frame);
  if (auto* r = f.find("ANALOG", "RATE"); r && !r->values.empty() && r->values[0] > 0 && nchan > 0)
    f.analog_rate = r->values[0];
  // size check before allocating
  const std::size_t bps = f.float_data ? 4 : 2;
  const std::size_t per_frame = (npoints * 4 + analog_total) * bps;
  const std::size_t need = f.data_offset + f.frames * per_frame;
  f.declared_frames = f.frames;
  if (f.data_offset > size || (per_frame > 0 && f.frames > (size - std::min(size, f.data_offset)) / per_frame)) {
    // A truncated export: the data section ends before the declared frames. Read the complete frames
    // there are (with a warning) unless the caller is strict or not one frame is complete.
    std::size_t found = f.data_offset > size ? 0 : (size - f.data_offset) / per_frame;
    // The file ends in zeros up to its last 512-byte block: all-zero frames there are padding.
    while (found > 0) {
      const std::uint8_t* fr = data + f.data_offset + (found - 1) * per_frame;
      if (std::any_of(fr, fr + per_frame, [](std::uint8_t c) { return c != 0; })) break;
      --found;
    }
    if (opt.strict || found == 0)
      throw ReadError(src, "data section at " + at_byte(f.data_offset),
                      std::to_string(f.frames) + " frames of " + std::to_string(per_frame) +
                          " bytes, i.e. a file of at least " + std::to_string(need) + " bytes",
                      "a file of " + std::to_string(size) + " bytes holding " + std::to_string(found) +
                          " complete frames (header/parameters claim data beyond the end of the file" +
                          (opt.strict && found > 0 ? "; strict reading refuses a truncated file" : "") + ")");
    f.frames = found;
    f.warnings.push_back(src + ": truncated file: the header and POINT:FRAMES declare " + std::to_string(f.declared_frames) +
                         " frames, the data section holds " + std::to_string(found) + " complete frames (" +
                         std::to_string(size) + " bytes, " + std::to_string(need) + " needed); read the " +
                         std::to_string(found) + " frames up to the end of the file");
  }
  // analog scaling
  f.analog_labels = strings_ext(f, "ANALOG", "LABELS");
  f.analog_units = strings_ext(f, "ANALOG", "UNITS");
  f.analog_labels.resize(nchan);
  f.analog_units.resize(nchan);
  std::vector<double> scale = values_ext(f, "ANALOG", "SCALE"), offset = values_ext(f, "ANALOG", "OFFSET");
  if (nchan > 0 && !scale.empty() && scale.size() < nchan)
    throw ReadError(src, pname("ANALOG", "SCALE"), std::to_string(nchan) + " values", std::to_string(scale.size()));
  if (nchan > 0 && !offset.empty() && offset.size() < nchan)
    throw ReadError(src, pname("ANALOG", "OFFSET"), std::to_string(nchan) + " values", std::to_string(offset.size()));
  scale.resize(nchan, 1.0);
  offset.resize(nchan, 0.0);
  double gen = 1.0;
  if (auto* g = f.find("ANALOG", "GEN_SCALE"); g && !g->values.empty()) gen = g->values[0];
  bool unsigned_analog = false;
  if (auto* fm = f.find("ANALOG", "FORMAT")) unsigned_analog = detail::lower(fm->text()) == "unsigned";
  if (unsigned_analog)
    for (auto& o : offset)
      if (o < 0) o += 65536.0;
  // read
  f.points.assign(f.frames * npoints * 3, 0.0);
  f.residuals.assign(f.frames * npoints, 0.0f);
  f.analog.assign(nchan, std::vector<double>(f.frames * f.analog_per_frame));
  const double pscale = std::fabs(f.point_scale);
  const double nan = std::nan("");
  for (std::size_t fr = 0; fr < f.frames; ++fr) {
    std::size_t o = f.data_offset + fr * per_frame;
    for (std::size_t i = 0; i < npoints; ++i, o += 4 * bps) {
      double xyz[3];
      double res;
      if (f.float_data) {
        for (int j = 0; j < 3; ++j) xyz[j] = b.f32(o + 4 * j);
        const float w = b.f32(o + 12);
        const double wi = std::isfinite(w) ? double(w) : -1.0;
        res = wi < 0 ? -1.0 : double(to_long(wi) & 0xff) * pscale;
      } else {
        for (int j = 0; j < 3; ++j) xyz[j] = double(b.i16(o + 2 * j)) * pscale;
        const int w = b.i16(o + 6);
        res = w < 0 ? -1.0 : double(w & 0xff) * pscale;
      }
      f.residuals[fr * npoints + i] = static_cast<float>(res);
      for (int j = 0; j < 3; ++j)
        f.points[(fr * npoints + i) * 3 + j] = res < 0 ? nan : xyz[j] * f.point_unit_to_m;
    }
    for (std::size_t s = 0; s < f.analog_per_frame; ++s)
      for (std::size_t c = 0; c < nchan; ++c, o += bps) {
        double raw;
        if (f.float_data) raw = b.f32(o);
        else raw = unsigned_analog ? double(b.u16(o)) : double(b.i16(o));
        f.analog[c][fr * f.analog_per_frame + s] = (raw - offset[c]) * scale[c] * gen;
      }
  }
  compute_plates(f, opt);
  read_events(f);
  return f;
}

C3DFile read_c3d(const std::string& path, const C3DOptions& opt) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ReadError(path, "cannot open file", "an existing, readable C3D file", "nothing (missing or unreadable)");
  // Not read to its end when it has none (/dev/zero ran to std::bad_alloc after 10 s) or is beyond any
  // gait trial (the header's promises are checked against the size in parse_c3d).
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ReadError(path, "file type", "a regular C3D file", "a device, FIFO, folder or other special file");
  constexpr std::uintmax_t kMaxBytes = 4ull << 30;
  if (const std::uintmax_t size = std::filesystem::file_size(path, ec); !ec && size > kMaxBytes)
    throw ReadError(path, "file size", "at most 4 GiB", std::to_string(size) + " bytes");
  std::vector<std::uint8_t> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_c3d(buf.data(), buf.size(), path, opt);
}

}  // namespace gaitid::io
