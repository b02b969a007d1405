// 3. virtual_structure: a rigid virtual body that every robot tracks (docs/strategies.md section 3).
#include "avoidance.hpp"
#include "registry.hpp"

namespace formation::detail {
namespace {

class VirtualStructure final : public Controller {
 public:
  explicit VirtualStructure(const World& w)
      : Controller(w), avoid_(w, sensing(), target_), track_(w), c_(w.robots[w.leader].position), w_(Vec2::Zero()), c_dot_(Vec2::Zero()) {
    // The body starts on the leader as Box2D holds it (single precision), as the state does.
    c_ = Vec2(static_cast<float>(c_.x()), static_cast<float>(c_.y()));
    reference_.virtual_body = true;
  }

  // The body's centre is what the goal term pulls, so it is what follows a path.
  Vec2 path_point(const State&) const override { return c_; }

  void commands(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const ControllerParams& c = w.controller;
    const StrategyParams& k = c.strategy;
    const std::size_t n = w.robots.size();
    u.resize(n);
    // 1. heading from c_dot, slots on the body.
    track_.track(c_, c_dot_, reference_, team_);
    const std::vector<Vec2>& r = reference_.slots;
    // 2. every robot tracks its slot.
    avoid_.update(s);
    const PointGrid& grid = avoid_.grid();
    for_each_slot(grid.size(), [&](std::size_t slot) {
      const std::size_t i = grid.id(slot);
      if (!member(i)) return;
      const Vec2& p = s.position[i];
      const Vec2& v = s.velocity[i];
      Vec2 a = k.formation_gain * (r[i] - p) + k.velocity_gain * (c_dot_ - v);
      avoid_.add(slot, a, virtual_obstacles_);
      u[i] = apf::saturate(c, a, v, w.time.dt);
    });
    // 3. the mean error over this step's slots (the members').
    double e = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (member(i)) e += (r[i] - s.position[i]).norm();
    if (team_.count > 0) e /= static_cast<double>(team_.count);
    // 4. the body moves.
    Vec2 a_c = c.goal_gain * goal_vector(c_) - c.damping * w_;
    const double na = a_c.norm();
    if (na > c.max_accel) a_c *= c.max_accel / na;
    w_ += w.time.dt * a_c;
    const double nw = w_.norm();
    if (nw > k.structure_speed) w_ *= k.structure_speed / nw;
    c_dot_ = w_ / (1.0 + k.leader_feedback * e);
    c_ += w.time.dt * c_dot_;
  }

 private:
  Avoidance avoid_;
  Tracker track_;
  Vec2 c_, w_, c_dot_;  // body centre, nominal velocity, and the velocity it moved with
};

}  // namespace

std::unique_ptr<Controller> make_virtual_structure(const World& w) { return std::make_unique<VirtualStructure>(w); }

}  // namespace formation::detail
