#include "gaitid/core/model.hpp"

#include <stdexcept>

namespace gaitid::core {

int Model::coordinate(const std::string& name) const {
  for (int i = 0; i < nq(); ++i)
    if (bodies[static_cast<std::size_t>(i)].coordinate == name) return i;
  std::string have;
  for (const auto& b : bodies) have += (have.empty() ? "" : ", ") + b.coordinate;
  throw std::invalid_argument("unknown coordinate '" + name + "' (the model has: " + have + ")");
}

int Model::body(const std::string& name) const {
  for (int i = 0; i < nq(); ++i)
    if (bodies[static_cast<std::size_t>(i)].name == name) return i;
  std::string have;
  for (const auto& b : bodies) have += (have.empty() ? "" : ", ") + b.name;
  throw std::invalid_argument("unknown body '" + name + "' (the model has: " + have + ")");
}

void Model::validate() const {
  for (int i = 0; i < nq(); ++i) {
    const Body& b = bodies[static_cast<std::size_t>(i)];
    const std::string where = "body " + std::to_string(i) + " ('" + b.name + "')";
    if (b.parent >= i || b.parent < -1)
      throw std::invalid_argument(where + ": parent index must be in [-1, " + std::to_string(i - 1) +
                                  "], found " + std::to_string(b.parent));
    if (!(b.mass >= 0.0)) throw std::invalid_argument(where + ": mass must be >= 0, found " + std::to_string(b.mass));
    if (!(b.inertia >= 0.0))
      throw std::invalid_argument(where + ": inertia must be >= 0, found " + std::to_string(b.inertia));
  }
  for (const auto& s : springs)
    if (s.coordinate < 0 || s.coordinate >= nq())
      throw std::invalid_argument("spring '" + s.name + "': coordinate index out of range");
  for (const auto& c : contacts) {
    if (c.body < 0 || c.body >= nq())
      throw std::invalid_argument("contact '" + c.name + "': body index out of range");
    if (!(c.radius > 0.0)) throw std::invalid_argument("contact '" + c.name + "': radius must be > 0");
    const auto& p = c.params;
    if (!(p.cN > 0.0)) throw std::invalid_argument("contact '" + c.name + "': cN must be > 0, found " + std::to_string(p.cN));
    if (!(p.e > 0.0 && p.e <= 1.0))
      throw std::invalid_argument("contact '" + c.name + "': restitution e must be in (0, 1], found " + std::to_string(p.e));
    if (!(p.eT >= 0.0 && p.eT <= 1.0))
      throw std::invalid_argument("contact '" + c.name + "': eT must be in [0, 1], found " + std::to_string(p.eT));
    if (!(p.mu_st >= 0.0 && p.mu_sl >= 0.0))
      throw std::invalid_argument("contact '" + c.name + "': friction coefficients must be >= 0");
    if (!(p.n > 0.0 && p.nT > 0.0)) throw std::invalid_argument("contact '" + c.name + "': exponents must be > 0");
  }
}

bool force_moves_free_coordinate(const Model& model, int body, const std::vector<bool>& is_free) {
  if (static_cast<int>(is_free.size()) != model.nq())
    throw std::invalid_argument("force_moves_free_coordinate: " + std::to_string(model.nq()) + " flags expected, found " +
                                std::to_string(is_free.size()));
  if (body < 0 || body >= model.nq()) throw std::invalid_argument("force_moves_free_coordinate: no body " + std::to_string(body));
  for (int b = body; b >= 0; b = model.bodies[static_cast<std::size_t>(b)].parent)
    if (is_free[static_cast<std::size_t>(b)]) return true;
  return false;
}

double Model::total_mass() const {
  double m = 0.0;
  for (const auto& b : bodies) m += b.mass;
  return m;
}

}  // namespace gaitid::core
