#include "osim_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gaitid::cli {

namespace {
struct Doc {
  std::string path, text;
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(path + ": " + what); }
  /// [begin, end) of the element <tag name="name"> ... </tag>.
  std::pair<std::size_t, std::size_t> element(const std::string& tag, const std::string& name, std::size_t from = 0,
                                              std::size_t to = std::string::npos) const {
    const std::string open = "<" + tag + " name=\"" + name + "\"";
    const std::size_t b = text.find(open, from);
    if (b == std::string::npos || (to != std::string::npos && b >= to)) fail("<" + tag + " name=\"" + name + "\"> not found");
    const std::string close = "</" + tag + ">";
    const std::size_t e = text.find(close, b);
    if (e == std::string::npos) fail("<" + tag + " name=\"" + name + "\"> is not closed");
    return {b, e};
  }
  /// Numbers inside the first <child>...</child> in [from, to).
  std::vector<double> numbers(const std::string& child, std::size_t from, std::size_t to, const std::string& context) const {
    const std::size_t b = text.find("<" + child + ">", from);
    if (b == std::string::npos || b >= to) fail(context + ": <" + child + "> not found");
    const std::size_t s = b + child.size() + 2;
    const std::size_t e = text.find("</" + child + ">", s);
    if (e == std::string::npos || e > to) fail(context + ": <" + child + "> is not closed");
    std::istringstream in(text.substr(s, e - s));
    std::vector<double> v;
    double x;
    while (in >> x) v.push_back(x);
    if (!in.eof()) fail(context + ": <" + child + ">: expected numbers, found '" + text.substr(s, std::min<std::size_t>(40, e - s)) + "'");
    return v;
  }
  /// Translation of the joint's offset frame attached to `frame` (e.g. pelvis_offset).
  std::vector<double> offset(const std::string& joint_tag, const std::string& joint, const std::string& frame) const {
    const auto [jb, je] = element(joint_tag, joint);
    const auto [fb, fe] = element("PhysicalOffsetFrame", frame, jb, je);
    auto v = numbers("translation", fb, fe, joint + "/" + frame);
    if (v.size() != 3) fail(joint + "/" + frame + ": <translation>: expected 3 numbers, found " + std::to_string(v.size()));
    return v;
  }
};

double lerp(const std::vector<double>& x, const std::vector<double>& y, double q) {
  if (q <= x.front()) return y.front();
  if (q >= x.back()) return y.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), q) - x.begin());
  const double w = (q - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}
}  // namespace

double OsimLeg::thigh_length(double q) const {
  const double tx = lerp(knee_q, knee_tx, q), ty = lerp(knee_q, knee_ty, q);
  return std::hypot(tx, ty);
}

OsimGeometry read_osim_geometry(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": OpenSim model file does not exist or cannot be read");
  std::stringstream ss;
  ss << f.rdbuf();
  Doc d{path, ss.str()};
  if (d.text.find("<OpenSimDocument") == std::string::npos) d.fail("not an OpenSim model (no <OpenSimDocument>)");
  OsimGeometry g;
  g.source = path;
  for (const std::string s : {"r", "l"}) {
    OsimLeg& L = s == "r" ? g.r : g.l;
    const auto hip = d.offset("PinJoint", "hip_" + s, "pelvis_offset");
    L.hip_x = hip[0];
    L.hip_y = hip[1];
    const auto ankle = d.offset("PinJoint", "ankle_" + s, "tibia_" + s + "_offset");
    L.ankle_y = ankle[1];
    const auto talus = d.offset("WeldJoint", "subtalar_" + s, "talus_" + s + "_offset");
    const auto calcn = d.offset("WeldJoint", "mtp_" + s, "calcn_" + s + "_offset");
    L.mtp_x = talus[0] + calcn[0];
    L.mtp_y = talus[1] + calcn[1];
    const auto [kb, ke] = d.element("CustomJoint", "knee_" + s);
    std::vector<double> kx[2], ky[2];
    for (int axis = 0; axis < 2; ++axis) {
      const std::string ax = "translation" + std::to_string(axis + 1);
      const auto [tb, te] = d.element("TransformAxis", ax, kb, ke);
      const std::string ctx = "knee_" + s + "/" + ax;
      kx[axis] = d.numbers("x", tb, te, ctx);
      ky[axis] = d.numbers("y", tb, te, ctx);
      const auto sc = d.numbers("scale", tb, te, ctx);
      if (kx[axis].size() != ky[axis].size() || kx[axis].size() < 2) d.fail(ctx + ": expected matching <x> and <y> knots");
      for (double& v : ky[axis]) v *= sc.empty() ? 1.0 : sc[0];
    }
    // The two splines have their own knots: tx is resampled on ty's knots.
    L.knee_q = kx[1];
    L.knee_ty = ky[1];
    for (double q : L.knee_q) L.knee_tx.push_back(lerp(kx[0], ky[0], q));
  }
  std::size_t p = 0;
  while ((p = d.text.find("<mass>", p)) != std::string::npos) {
    g.total_mass += std::atof(d.text.c_str() + p + 6);
    p += 6;
  }
  return g;
}

}  // namespace gaitid::cli
