// 4. consensus: displacement-based consensus with a leader (docs/strategies.md section 4).
#include "avoidance.hpp"
#include "neighbors.hpp"
#include "network.hpp"
#include "registry.hpp"

namespace formation::detail {
namespace {

class Consensus final : public Controller {
 public:
  explicit Consensus(const World& w) : Controller(w), avoid_(w, sensing(), target_), track_(w), neighbors_(w) {}

  void commands(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const ControllerParams& c = w.controller;
    const StrategyParams& k = c.strategy;
    const std::size_t n = w.robots.size();
    u.resize(n);
    track_.track(leader_position(s), leader_velocity(s), reference_, team_);
    // q_i = p_i - R(theta) d_i: where robot i says the formation origin is. A virtual
    // leader is every member's neighbour, with q = its position.
    const bool vl = team_.virtual_leader;
    const Vec2 q_v = team_.virtual_position, v_v = team_.virtual_velocity;
    q_.resize(n);
    for (std::size_t i = 0; i < n; ++i) q_[i] = s.position[i] - track_.offsets()[i];
    Vec2 q_sum = Vec2::Zero(), v_sum = Vec2::Zero();
    double m = 0;
    if (neighbors_.everyone()) {
      for (std::size_t i = 0; i < n; ++i)
        if (member(i)) {
          q_sum += q_[i];
          v_sum += s.velocity[i];
        }
      m = static_cast<double>(team_.count);
      if (vl) {
        q_sum += q_v;
        v_sum += v_v;
        m += 1;
      }
    }
    // With a communication block neighbours are those linked now, each as last heard.
    const Network* net = messages();
    const bool ranged = neighbors_.ranged() && !net;
    avoid_.update(s, ranged ? neighbors_.range() : 0.0);
    const PointGrid& grid = avoid_.grid();
    if (ranged) {
      in_slot_order(grid, q_, q_near_);
      in_slot_order(grid, s.velocity, v_near_);
    }
    for_each_slot(grid.size(), [&](std::size_t slot) {
      const std::size_t i = grid.id(slot);
      if (net && slot + 2 < grid.size()) net->prefetch(grid.id(slot + 2));
      if (!member(i)) return;
      const bool leads = team_.leads(i);
      const Vec2& v = s.velocity[i];
      std::size_t count = 0;
      Vec2 dq = Vec2::Zero(), dv = Vec2::Zero();
      Vec2 rep = Vec2::Zero();
      if (ranged && !leads) {
        // Neighbours within comm_range come in the same pass as the repulsion.
        avoid_.add(slot, rep, virtual_obstacles_, neighbors_.range(), [&](std::size_t j, std::size_t kk) {
          if (!member(j)) return;
          ++count;
          dq += q_[i] - q_near_[kk];
          dv += v - v_near_[kk];
        });
      } else {
        avoid_.add(slot, rep, virtual_obstacles_);
        if (!leads && net) {
          for (const Heard& h : net->heard(i)) {
            if (h.sent == kNever || !member(h.from)) continue;
            ++count;
            dq += q_[i] - (net->extrapolated(h) - track_.offsets()[h.from]);
            dv += v - h.v;
          }
        } else if (!leads && neighbors_.everyone()) {
          // sum_{j != i} (x_i - x_j) = m x_i - sum_j x_j, over the m members
          count = static_cast<std::size_t>(m) - 1;
          dq = m * q_[i] - q_sum;
          dv = m * v - v_sum;
        } else if (!leads) {
          neighbors_.for_each(i, [&](std::size_t j) {
            if (!member(j)) return;
            ++count;
            dq += q_[i] - q_[j];
            dv += v - s.velocity[j];
          });
        }
      }
      if (vl && (net || !neighbors_.everyone())) {
        ++count;
        dq += q_[i] - q_v;
        dv += v - v_v;
      }
      Vec2 a;
      if (leads) a = c.goal_gain * goal_vector(s.position[i]) - c.damping * v;
      else a = count > 0 ? Vec2(-k.formation_gain * dq - k.velocity_gain * dv) : Vec2(-c.damping * v);
      u[i] = apf::saturate(c, a + rep, v, w.time.dt);
    });
  }

 private:
  Listens listens() const override { return Listens::Neighbours; }

  Avoidance avoid_;
  Tracker track_;
  Neighbors neighbors_;
  std::vector<Vec2> q_, q_near_, v_near_;
};

}  // namespace

std::unique_ptr<Controller> make_consensus(const World& w) { return std::make_unique<Consensus>(w); }

}  // namespace formation::detail
