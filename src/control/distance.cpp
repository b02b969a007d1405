// 5. distance: distance-based gradient control (docs/strategies.md section 5). The shape is
// kept up to rotation and reflection, so the heading only serves the metrics.
#include "avoidance.hpp"
#include "neighbors.hpp"
#include "network.hpp"
#include "registry.hpp"

namespace formation::detail {
namespace {

class Distance final : public Controller {
 public:
  explicit Distance(const World& w) : Controller(w), avoid_(w, sensing(), target_), track_(w), neighbors_(w) {}

  void commands(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const ControllerParams& c = w.controller;
    const StrategyParams& k = c.strategy;
    const std::vector<Vec2>& d = team_.slots;
    const std::size_t n = w.robots.size();
    u.resize(n);
    track_.track(leader_position(s), leader_velocity(s), reference_, team_);
    // With a communication block neighbours are those linked now, each as last heard.
    const Network* net = messages();
    const bool ranged = neighbors_.ranged() && !net;
    avoid_.update(s, ranged ? neighbors_.range() : 0.0);
    const PointGrid& grid = avoid_.grid();
    if (ranged) {
      in_slot_order(grid, s.velocity, v_near_);
      in_slot_order(grid, d, d_near_);
    }
    for_each_slot(grid.size(), [&](std::size_t slot) {
      const std::size_t i = grid.id(slot);
      if (net && slot + 2 < grid.size()) net->prefetch(grid.id(slot + 2));
      if (!member(i)) return;
      const bool leads = team_.leads(i);
      const Vec2& p = s.position[i];
      const Vec2& v = s.velocity[i];
      bool any = false;
      Vec2 grad = Vec2::Zero(), dv = Vec2::Zero(), rep = Vec2::Zero();
      // The gradient term of one neighbour, from its position, velocity and slot.
      auto term = [&](const Vec2& pj, const Vec2& vj, const Vec2& dj) {
        any = true;
        const Vec2 pij = p - pj;
        grad += (pij.squaredNorm() - (d[i] - dj).squaredNorm()) * pij;
        dv += v - vj;
      };
      if (ranged && !leads) {
        // Neighbours within comm_range come in the same pass as the repulsion.
        avoid_.add(slot, rep, virtual_obstacles_, neighbors_.range(), [&](std::size_t j, std::size_t kk) {
          if (member(j)) term(grid.position(kk), v_near_[kk], d_near_[kk]);
        });
      } else {
        avoid_.add(slot, rep, virtual_obstacles_);
        if (!leads && net) {
          for (const Heard& h : net->heard(i))
            if (h.sent != kNever && member(h.from)) term(net->extrapolated(h), h.v, d[h.from]);
        } else if (!leads)
          neighbors_.for_each(i, [&](std::size_t j) {
            if (member(j)) term(s.position[j], s.velocity[j], d[j]);
          });
      }
      // A virtual leader is every member's neighbour, in the leader's slot (0, 0).
      if (team_.virtual_leader) term(team_.virtual_position, team_.virtual_velocity, Vec2::Zero());
      Vec2 a;
      if (leads) a = c.goal_gain * goal_vector(p) - c.damping * v;
      else a = any ? Vec2(-k.formation_gain * grad - k.velocity_gain * dv) : Vec2(-c.damping * v);
      u[i] = apf::saturate(c, a + rep, v, w.time.dt);
    });
  }

 private:
  Listens listens() const override { return Listens::Neighbours; }

  Avoidance avoid_;
  Tracker track_;
  Neighbors neighbors_;
  std::vector<Vec2> v_near_, d_near_;
};

}  // namespace

std::unique_ptr<Controller> make_distance(const World& w) { return std::make_unique<Distance>(w); }

}  // namespace formation::detail
