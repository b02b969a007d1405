// 1. apf: the paper's artificial potential fields (docs/model.md), unchanged by the
// strategies; with a shape, its slots are the leader-referenced ones, for the metrics.
#include "avoidance.hpp"
#include "registry.hpp"

namespace formation::detail {
namespace {

class Apf final : public Controller {
 public:
  explicit Apf(const World& w) : Controller(w), avoid_(w, sensing(), target_), track_(w) {}

  void commands(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const ControllerParams& c = w.controller;
    const std::size_t n = w.robots.size();
    u.resize(n);
    track_.track(leader_position(s), leader_velocity(s), reference_, team_);
    avoid_.update(s);
    // a_att of every member from the sum identity sum_j (p_j - p_i) = S - n p_i, over the
    // members (and a virtual leader, which attracts as a robot would).
    Vec2 sum = Vec2::Zero();
    double count = static_cast<double>(n);
    if (!team_.faulted) {
      for (const Vec2& p : s.position) sum += p;
    } else {
      for (std::size_t i = 0; i < n; ++i)
        if (member(i)) sum += s.position[i];
      count = static_cast<double>(team_.count);
      if (team_.virtual_leader) {
        sum += team_.virtual_position;
        count += 1;
      }
    }
    const PointGrid& grid = avoid_.grid();
    for_each_slot(grid.size(), [&](std::size_t slot) {
      const std::size_t i = grid.id(slot);
      if (!member(i)) return;
      const Vec2 p = grid.position(slot);
      Vec2 a;
      if (sensing().active()) {
        // Attraction to the members it senses, where it senses them (and a virtual leader).
        auto [seen, k] = sensing().sensed_sum(i, [&](std::size_t j) { return member(j); });
        if (team_.virtual_leader) {
          seen += team_.virtual_position;
          k += 1;
        }
        a = c.robot_attraction * (seen - k * p);
      } else {
        a = c.robot_attraction * (sum - count * p);
      }
      avoid_.add(slot, a, virtual_obstacles_);
      if (team_.leads(i)) a += c.goal_gain * goal_vector(p);
      a -= c.damping * s.velocity[i];
      u[i] = apf::saturate(c, a, s.velocity[i], w.time.dt);
    });
  }

 private:
  Avoidance avoid_;
  Tracker track_;
};

}  // namespace

std::unique_ptr<Controller> make_apf(const World& w) { return std::make_unique<Apf>(w); }

}  // namespace formation::detail
