// 4. consensus: displacement-based consensus with a leader (STRATEGIES.md section 4).
#include "avoidance.hpp"
#include "neighbors.hpp"
#include "registry.hpp"

namespace formation::detail {
namespace {

class Consensus final : public Controller {
 public:
  explicit Consensus(const World& w) : Controller(w), avoid_(w), track_(w), neighbors_(w) {}

  void compute(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const ControllerParams& c = w.controller;
    const StrategyParams& k = c.strategy;
    const std::size_t n = w.robots.size(), L = w.leader;
    u.resize(n);
    track_.track(s.position[L], s.velocity[L], reference_);
    // q_i = p_i - R(theta) d_i: where robot i says the formation origin is.
    q_.resize(n);
    for (std::size_t i = 0; i < n; ++i) q_[i] = s.position[i] - track_.offsets()[i];
    Vec2 q_sum = Vec2::Zero(), v_sum = Vec2::Zero();
    if (neighbors_.everyone())
      for (std::size_t i = 0; i < n; ++i) {
        q_sum += q_[i];
        v_sum += s.velocity[i];
      }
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
        std::size_t count = 0;
        Vec2 dq = Vec2::Zero(), dv = Vec2::Zero();
        if (neighbors_.everyone()) {
          // sum_{j != i} (x_i - x_j) = n x_i - sum_j x_j
          count = n - 1;
          dq = static_cast<double>(n) * q_[i] - q_sum;
          dv = static_cast<double>(n) * v - v_sum;
        } else {
          neighbors_.for_each(i, s, [&](std::size_t j) {
            ++count;
            dq += q_[i] - q_[j];
            dv += v - s.velocity[j];
          });
        }
        a = count > 0 ? Vec2(-k.formation_gain * dq - k.velocity_gain * dv) : Vec2(-c.damping * v);
      }
      avoid_.add(slot, a, virtual_obstacles_);
      u[i] = apf::limit(c, a, v, w.time.dt);
    });
  }

 private:
  Avoidance avoid_;
  Tracker track_;
  Neighbors neighbors_;
  std::vector<Vec2> q_;
};

}  // namespace

std::unique_ptr<Controller> make_consensus(const World& w) { return std::make_unique<Consensus>(w); }

}  // namespace formation::detail
