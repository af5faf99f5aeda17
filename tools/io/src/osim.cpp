#include "gaitid/io/osim.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "gaitid/io/error.hpp"
#include "text_util.hpp"

namespace gaitid::io {

namespace {
struct Doc {
  std::string path, text;
  /// [begin, end) of the element <tag name="name"> ... </tag> that starts inside [from, to).
  std::pair<std::size_t, std::size_t> element(const std::string& tag, const std::string& name, const std::string& where,
                                              std::size_t from = 0, std::size_t to = std::string::npos) const {
    const std::string open = "<" + tag + " name=\"" + name + "\"";
    const std::size_t b = text.find(open, from);
    if (b == std::string::npos || (to != std::string::npos && b >= to))
      throw ReadError(path, where, "an element <" + tag + " name=\"" + name + "\">", "none");
    const std::string close = "</" + tag + ">";
    const std::size_t e = text.find(close, b);
    if (e == std::string::npos) throw ReadError(path, where, "</" + tag + "> closing <" + tag + " name=\"" + name + "\">", "an unclosed element");
    return {b, e};
  }
  /// Numbers inside the first <child>...</child> in [from, to); `required` false: empty when absent.
  std::vector<double> numbers(const std::string& child, std::size_t from, std::size_t to, const std::string& where,
                              bool required = true) const {
    const std::size_t b = text.find("<" + child + ">", from);
    if (b == std::string::npos || b >= to) {
      if (!required) return {};
      throw ReadError(path, where, "a <" + child + "> element", "none");
    }
    const std::size_t s = b + child.size() + 2;
    const std::size_t e = text.find("</" + child + ">", s);
    if (e == std::string::npos || e > to) throw ReadError(path, where, "</" + child + ">", "an unclosed element");
    std::istringstream in(text.substr(s, e - s));
    std::vector<double> v;
    double x;
    while (in >> x) v.push_back(x);
    if (!in.eof())
      throw ReadError(path, where + " <" + child + ">", "numbers", "'" + text.substr(s, std::min<std::size_t>(40, e - s)) + "'");
    return v;
  }
  /// Translation (3 numbers) of the joint's offset frame `frame` (e.g. pelvis_offset).
  std::vector<double> offset(const std::string& joint_tag, const std::string& joint, const std::string& frame) const {
    const std::string where = "joint " + joint;
    const auto [jb, je] = element(joint_tag, joint, where);
    const auto [fb, fe] = element("PhysicalOffsetFrame", frame, where, jb, je);
    auto v = numbers("translation", fb, fe, where + "/" + frame);
    if (v.size() != 3) throw ReadError(path, where + "/" + frame + " <translation>", "3 numbers", std::to_string(v.size()));
    return v;
  }
};
}  // namespace

double KnotFunction::operator()(double q) const {
  if (q <= x.front()) return y.front();
  if (q >= x.back()) return y.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), q) - x.begin());
  const double w = (q - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

OsimModel read_osim(const std::string& path) {
  std::ifstream f = detail::open_or_throw(path);
  std::stringstream ss;
  ss << f.rdbuf();
  Doc d{path, ss.str()};
  if (d.text.find("<OpenSimDocument") == std::string::npos)
    throw ReadError(path, "the document", "an OpenSim model (<OpenSimDocument>)", "no <OpenSimDocument>");
  OsimModel g;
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
    const std::string knee = "joint knee_" + s;
    const auto [kb, ke] = d.element("CustomJoint", "knee_" + s, knee);
    for (int axis = 0; axis < 2; ++axis) {
      const std::string ax = "translation" + std::to_string(axis + 1);
      const std::string where = knee + " " + ax;
      const auto [tb, te] = d.element("TransformAxis", ax, where, kb, ke);
      KnotFunction& k = axis == 0 ? L.knee_tx : L.knee_ty;
      k.x = d.numbers("x", tb, te, where);
      k.y = d.numbers("y", tb, te, where);
      const auto sc = d.numbers("scale", tb, te, where, false);
      if (k.x.size() != k.y.size() || k.x.size() < 2 || sc.size() > 1)
        throw ReadError(path, where, "spline knots x and y of equal length (at least 2) and at most one scale",
                        std::to_string(k.x.size()) + " x, " + std::to_string(k.y.size()) + " y, " + std::to_string(sc.size()) +
                            " scale values");
      for (double& v : k.y) v *= sc.empty() ? 1.0 : sc[0];
    }
  }
  for (std::size_t p = d.text.find("<mass>"); p != std::string::npos; p = d.text.find("<mass>", p + 6))
    g.total_mass += std::atof(d.text.c_str() + p + 6);
  return g;
}

}  // namespace gaitid::io
