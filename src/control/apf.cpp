// 1. apf: the paper's artificial potential fields (MODEL.md), unchanged by the
// strategies; with a shape, its slots are the leader-referenced ones, for the metrics.
#include "avoidance.hpp"
#include "registry.hpp"

namespace formation::detail {
namespace {

class Apf final : public Controller {
 public:
  explicit Apf(const World& w) : Controller(w), avoid_(w), track_(w) {}

  void compute(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const ControllerParams& c = w.controller;
    const std::size_t n = w.robots.size();
    u.resize(n);
    track_.track(s.position[w.leader], s.velocity[w.leader], reference_);
    avoid_.update(s);
    // a_att of every robot from the sum identity sum_j (p_j - p_i) = S - n p_i.
    Vec2 sum = Vec2::Zero();
    for (const Vec2& p : s.position) sum += p;
    const PointGrid& grid = avoid_.grid();
    for_each_slot(n, [&](std::size_t slot) {
      const std::size_t i = grid.id(slot);
      const Vec2 p = grid.position(slot);
      Vec2 a = c.robot_attraction * (sum - static_cast<double>(n) * p);
      avoid_.add(slot, a, virtual_obstacles_);
      if (i == w.leader) a += apf::goal_attraction(c, p, goal_);
      a -= c.damping * s.velocity[i];
      u[i] = apf::limit(c, a, s.velocity[i], w.time.dt);
    });
  }

 private:
  Avoidance avoid_;
  Tracker track_;
};

}  // namespace

std::unique_ptr<Controller> make_apf(const World& w) { return std::make_unique<Apf>(w); }

}  // namespace formation::detail
