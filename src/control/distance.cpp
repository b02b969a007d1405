// 5. distance: distance-based gradient control (STRATEGIES.md section 5). The shape is
// kept up to rotation and reflection, so the heading only serves the metrics.
#include "avoidance.hpp"
#include "neighbors.hpp"
#include "registry.hpp"

namespace formation::detail {
namespace {

class Distance final : public Controller {
 public:
  explicit Distance(const World& w) : Controller(w), avoid_(w), track_(w), neighbors_(w) {}

  void compute(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const ControllerParams& c = w.controller;
    const StrategyParams& k = c.strategy;
    const std::vector<Vec2>& d = w.formation->slots;
    const std::size_t n = w.robots.size(), L = w.leader;
    u.resize(n);
    track_.track(s.position[L], s.velocity[L], reference_);
    neighbors_.update(s);
    avoid_.update(s);
    const PointGrid& grid = avoid_.grid();
    for_each_slot(n, [&](std::size_t slot) {
      const std::size_t i = grid.id(slot);
      const Vec2& p = s.position[i];
      const Vec2& v = s.velocity[i];
      Vec2 a;
      if (i == L) {
        a = c.goal_gain * (goal_ - p) - c.damping * v;
      } else {
        bool any = false;
        Vec2 grad = Vec2::Zero(), dv = Vec2::Zero();
        neighbors_.for_each(i, s, [&](std::size_t j) {
          any = true;
          const Vec2 pij = p - s.position[j];
          const double delta2 = (d[i] - d[j]).squaredNorm();
          grad += (pij.squaredNorm() - delta2) * pij;
          dv += v - s.velocity[j];
        });
        a = any ? Vec2(-k.formation_gain * grad - k.velocity_gain * dv) : Vec2(-c.damping * v);
      }
      avoid_.add(slot, a, virtual_obstacles_);
      u[i] = apf::limit(c, a, v, w.time.dt);
    });
  }

 private:
  Avoidance avoid_;
  Tracker track_;
  Neighbors neighbors_;
};

}  // namespace

std::unique_ptr<Controller> make_distance(const World& w) { return std::make_unique<Distance>(w); }

}  // namespace formation::detail
