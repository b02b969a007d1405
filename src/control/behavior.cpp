// 6. behavior: motor schemas (Balch and Arkin 1998; docs/strategies.md section 6).
#include "../random.hpp"
#include "avoidance.hpp"
#include "network.hpp"
#include "registry.hpp"

namespace formation::detail {
namespace {

// The avoid schema's magnitude for clearance s: 0 beyond the sphere, a ramp down to the
// margin, and 1000 within it.
inline double schema(double s, double sphere, double margin) {
  if (s > sphere) return 0;
  return s > margin ? (sphere - s) / (sphere - margin) : 1000.0;
}

class Behavior final : public Controller {
 public:
  explicit Behavior(const World& w) : Controller(w), track_(w), noise_rng_(w.seed, Stream::BehaviorNoise) {
    const StrategyParams& k = w.controller.strategy;
    for (const Robot& r : w.robots) radius_.push_back(r.radius);
    obstacles_.build(w, k.obstacle_sphere + w.max_robot_radius());
    noise_.assign(w.robots.size(), Vec2::Zero());
  }

  // With the unit centre as reference, every member's goal schema pulls: the centre
  // follows the path.
  Vec2 path_point(const State& s) const override {
    if (world_.controller.strategy.reference != BehaviorReference::UnitCenter) return leader_position(s);
    Vec2 pbar = Vec2::Zero();
    for (std::size_t i = 0; i < world_.robots.size(); ++i)
      if (member(i)) pbar += s.position[i];
    return pbar / static_cast<double>(std::max<std::size_t>(team_.count, 1));
  }

  void commands(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const ControllerParams& c = w.controller;
    const StrategyParams& k = c.strategy;
    const std::size_t n = w.robots.size();
    const bool centered = k.reference == BehaviorReference::UnitCenter;
    u.resize(n);
    if (centered) {
      Vec2 pbar = Vec2::Zero(), vbar = Vec2::Zero();
      for (std::size_t i = 0; i < n; ++i)
        if (member(i)) {
          pbar += s.position[i];
          vbar += s.velocity[i];
        }
      const double m = static_cast<double>(std::max<std::size_t>(team_.count, 1));
      track_.track(pbar / m, vbar / m, reference_, team_, true);
    } else {
      track_.track(leader_position(s), leader_velocity(s), reference_, team_);
    }
    const std::vector<Vec2>& r = reference_.slots;
    // Noise: fresh unit vectors every noise_every steps from step 0, robot by robot in
    // world order, from the seed's noise stream (never drawn with noise_weight 0).
    if (k.noise_weight > 0 && s.step % k.noise_every == 0)
      for (Vec2& e : noise_) {
        const double a = noise_rng_.angle();
        e = Vec2(std::cos(a), std::sin(a));
      }
    robots_.build(s.position, radius_, k.robot_sphere + 2.0 * w.max_robot_radius(), s.present);
    // With a communication block a follower keeps its slot about the leader state it last heard of.
    const Network* net = team_.virtual_leader || centered ? nullptr : messages();
    // Without one, a follower senses the leader; out of range, it keeps what it sensed last.
    const bool sensed = !net && !team_.virtual_leader && !centered && sensing().active();
    if (sensed && seen_.empty()) seen_.assign(n, {s.position[team_.leader], s.velocity[team_.leader]});
    for_each_slot(robots_.size(), [&](std::size_t slot) {
      const std::size_t i = robots_.id(slot);
      if (!member(i)) return;
      const bool leads = team_.leads(i);
      const Vec2& p = s.position[i];
      const Vec2& v = s.velocity[i];
      const double ri = w.robots[i].radius;
      Vec2 V = Vec2::Zero();
      if (centered || leads) {
        const Vec2 g = goal_vector(p);
        V += k.goal_weight * g / std::max(g.norm(), k.goal_slow_radius);
      }
      if (centered || !leads) {
        Vec2 target = r[i];
        if (net) {
          const LeaderInfo& L = net->leader_info(i);
          target = L.p + rotate(L.theta, team_.slots[i]);
        } else if (sensed) {
          auto& [pL, vL] = seen_[i];
          sensing().sense(i, team_.leader, pL, vL);
          target = pL + rotate(reference_.theta, team_.slots[i]);
        }
        const Vec2 e = target - p;
        const double ne = e.norm();
        if (ne > k.dead_zone) {
          const double m = ne < k.control_zone ? (ne - k.dead_zone) / (k.control_zone - k.dead_zone) : 1.0;
          V += k.formation_weight * m * (e / ne);
        }
      }
      RealNear real;  // the real obstacles within the sphere, for the virtual discs' push
      // One schema per obstacle, at its nearest point (docs/rooms.md).
      auto avoid_obstacle = [&](const Near& nr) {
        const Vec2 term = k.obstacle_weight * schema(nr.s, k.obstacle_sphere, k.obstacle_margin) * nr.n;
        V += term;
        if (nr.s <= k.obstacle_sphere) real.add(nr.n, term);
      };
      auto avoid_robot = [&](std::size_t j, const Vec2& at, double rj) {
        Vec2 nrm;
        const double gap = away(p, at, i < j, nrm) - ri - rj;
        V += k.robot_weight * schema(gap, k.robot_sphere, k.robot_margin) * nrm;
      };
      if (sensing().active()) {
        sensing().for_each_obstacle(i, p, ri, k.obstacle_sphere, [&](std::size_t, const Near& nr) { avoid_obstacle(nr); });
      } else {
        obstacles_.for_each_near(p, ri, [&](std::size_t, const Near& nr) { avoid_obstacle(nr); });
        for (std::size_t o : w.dynamic_obstacles)
          if (s.has_obstacle(o)) avoid_obstacle(nearest(w, w.obstacles[o], s.obstacle_position[o], p, ri));
      }
      Vec2 push = Vec2::Zero();
      for (const Obstacle& ob : virtual_obstacles_) {
        Vec2 nrm;
        const double gap = away(p, ob.position, true, nrm) - ri - ob.radius;
        if (gap < 0 && ob.expel != Vec2::Zero()) push += k.obstacle_weight * ob.expel;
        else push += k.obstacle_weight * schema(gap, w.stall.obstacle_range, 0.0) * nrm;
      }
      V += keep_off_real(push, real);
      if (sensing().active()) {
        sensing().for_each_robot(i, k.robot_sphere,
                                 [&](std::size_t j, const Vec2& at, const Vec2&, double rj) { avoid_robot(j, at, rj); });
      } else {
        robots_.for_each_near(slot, [&](std::size_t j, double xj, double yj, double rj) { avoid_robot(j, Vec2(xj, yj), rj); });
      }
      V += k.noise_weight * noise_[i];
      const Vec2 v_des = c.max_speed * V / std::max(1.0, V.norm());
      u[i] = apf::saturate(c, k.velocity_gain * (v_des - v), v, w.time.dt);
    });
  }

  // The move-to-goal schema alone, as the leader would have it with nothing near.
  Vec2 virtual_leader_command(const Vec2& p, const Vec2& v) const override {
    const StrategyParams& k = world_.controller.strategy;
    const Vec2 g = goal_vector(p);
    const Vec2 V = k.goal_weight * g / std::max(g.norm(), k.goal_slow_radius);
    return k.velocity_gain * (world_.controller.max_speed * V / std::max(1.0, V.norm()) - v);
  }

 private:
  Listens listens() const override {
    return world_.controller.strategy.reference == BehaviorReference::Leader ? Listens::Leader : Listens::Nothing;
  }

  Tracker track_;
  Rng noise_rng_;
  std::vector<double> radius_;
  std::vector<Vec2> noise_;
  PointGrid robots_;
  ObstacleGrid obstacles_;
  std::vector<std::pair<Vec2, Vec2>> seen_;  // the leader as each follower last sensed it
};

}  // namespace

std::unique_ptr<Controller> make_behavior(const World& w) { return std::make_unique<Behavior>(w); }

}  // namespace formation::detail
