// 2. leader_follower: offset keeping (docs/strategies.md section 2).
#include "avoidance.hpp"
#include "network.hpp"
#include "registry.hpp"

namespace formation::detail {
namespace {

class LeaderFollower final : public Controller {
 public:
  explicit LeaderFollower(const World& w) : Controller(w), avoid_(w, sensing(), target_), track_(w) {}

  void commands(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const ControllerParams& c = w.controller;
    const StrategyParams& k = c.strategy;
    const std::size_t n = w.robots.size();
    u.resize(n);
    const Vec2 v_L = leader_velocity(s);
    track_.track(leader_position(s), v_L, reference_, team_);
    const std::vector<Vec2>& r = reference_.slots;
    // The leader-feedback factor s_f = 1 / (1 + k_f e_bar), e_bar over the followers.
    double e_bar = 0;
    std::size_t followers = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (member(i) && !team_.leads(i)) {
        e_bar += (r[i] - s.position[i]).norm();
        ++followers;
      }
    if (followers > 0) e_bar /= static_cast<double>(followers);
    const double s_f = 1.0 / (1.0 + k.leader_feedback * e_bar);
    avoid_.update(s);
    const PointGrid& grid = avoid_.grid();
    // With a communication block a follower tracks the leader state it last heard of.
    const Network* net = team_.virtual_leader ? nullptr : messages();
    // Without one, a follower senses the leader; out of range, it keeps what it sensed last.
    const bool sensed = !net && !team_.virtual_leader && sensing().active();
    if (sensed && seen_.empty()) seen_.assign(n, {s.position[team_.leader], s.velocity[team_.leader]});
    for_each_slot(grid.size(), [&](std::size_t slot) {
      const std::size_t i = grid.id(slot);
      if (!member(i)) return;
      const Vec2& p = s.position[i];
      const Vec2& v = s.velocity[i];
      Vec2 a;
      if (team_.leads(i)) {
        a = s_f * c.goal_gain * goal_vector(p) - c.damping * v;
      } else if (net) {
        const LeaderInfo& L = net->leader_info(i);
        a = k.formation_gain * (L.p + rotate(L.theta, team_.slots[i]) - p) + k.velocity_gain * (L.v - v);
      } else if (sensed) {
        auto& [pL, vL] = seen_[i];
        sensing().sense(i, team_.leader, pL, vL);
        a = k.formation_gain * (pL + rotate(reference_.theta, team_.slots[i]) - p) + k.velocity_gain * (vL - v);
      } else {
        a = k.formation_gain * (r[i] - p) + k.velocity_gain * (v_L - v);
      }
      avoid_.add(slot, a, virtual_obstacles_);
      u[i] = apf::saturate(c, a, v, w.time.dt);
    });
  }

 private:
  Listens listens() const override { return Listens::Leader; }

  Avoidance avoid_;
  Tracker track_;
  std::vector<std::pair<Vec2, Vec2>> seen_;  // the leader as each follower last sensed it
};

}  // namespace

std::unique_ptr<Controller> make_leader_follower(const World& w) { return std::make_unique<LeaderFollower>(w); }

}  // namespace formation::detail
