// double_integrator: docs/model.md's disc, the force m u (the default; golden hashes stay).
#include "model.hpp"

#include <cmath>

namespace formation::detail::models {
namespace {

class DoubleIntegrator final : public Model {
 public:
  Actuation actuate(const Robot& r, Motion&, const Vec2& u, double, Saturation&) const override {
    Actuation a;
    a.force = r.mass * u;
    return a;
  }
  // In a world with heading models: its heading is its velocity's direction (kept while
  // it stands still), its speed |v|, its yaw rate 0.
  void read_back(Motion& m, const Vec2& velocity, double, double) const override {
    const double s = velocity.norm();
    if (s > 0) m.theta = std::atan2(velocity.y(), velocity.x());
    m.v = s;
    m.omega = 0;
  }
};

}  // namespace

const Model& double_integrator() {
  static const DoubleIntegrator m;
  return m;
}

}  // namespace formation::detail::models
