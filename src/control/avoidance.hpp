#pragma once
// a_avoid (docs/model.md items 2 and 3) through uniform grids, shared by the strategies,
// and the reference tracking every strategy does the same way.

#include <formation/controller.hpp>
#include <formation/shape.hpp>

#include "../geometry/neighbor_grid.hpp"
#include "../parallel.hpp"
#include "sensing.hpp"
#include "terms.hpp"

#include <cstdint>
#include <vector>

namespace formation::detail {

// Robot count from which a strategy splits its loop over threads (parallel.hpp).
constexpr std::size_t kParallelRobots = 2048;

// Calls f(slot) for slot = 0..n-1, on every thread for large n. Every u_i depends on
// the snapshot alone, so any thread count gives the same bits.
template <class F>
void for_each_slot(std::size_t n, F&& f) {
  if (n >= kParallelRobots) {
    parallel_for(n, 256, [&](std::size_t begin, std::size_t end) {
      for (std::size_t slot = begin; slot < end; ++slot) f(slot);
    });
  } else {
    // Small worlds stay on one thread: waking the workers would cost more than it saves.
    for (std::size_t slot = 0; slot < n; ++slot) f(slot);
  }
}

class Avoidance {
 public:
  // `sensing`: what each robot perceives (owned by the controller); repulsion reads the
  // sensed bodies when it is active.
  // `goal`: the goal now (the obstacle term's rho_g), owned by the controller.
  Avoidance(const World& w, const Sensing& sensing, const Vec2& goal) : w_(w), sensing_(sensing), goal_(goal) {
    for (const Robot& r : w.robots) radius_.push_back(r.radius);
    obstacles_.build(w, w.controller.obstacle_range + w.max_robot_radius());
  }

  // Buckets the robots of `s`; call once per step before add(). Any pair with clearance
  // <= robot_range is within reach() centre distance; with `also_within`, add() looks as
  // many rings of cells out as that distance needs, to hand every pair within it to a
  // strategy's own term too.
  void update(const State& s, double also_within = 0) {
    state_ = &s;
    robots_.build(s.position, radius_, reach(), s.present);
    rings_ = std::max(1, static_cast<int>(std::ceil(also_within / robots_.cell())));
  }
  double reach() const { return w_.controller.robot_range + 2.0 * w_.max_robot_radius(); }
  const PointGrid& grid() const { return robots_; }

  // Adds robot repulsion, obstacle repulsion, then the virtual obstacles' repulsion for
  // the robot in grid slot `slot` onto a, term by term in a fixed order.
  void add(std::size_t slot, Vec2& a, const std::vector<Obstacle>& virtual_obstacles) const {
    add(slot, a, virtual_obstacles, -1.0, [](std::size_t, std::size_t) {});
  }
  // The same, and near(j, slot_j) for every other robot within centre distance `within`
  // (m; the grid must have been updated with also_within >= within), in grid order.
  template <class NearFn>
  void add(std::size_t slot, Vec2& a, const std::vector<Obstacle>& virtual_obstacles, double within,
           NearFn&& near) const {
    const ControllerParams& c = w_.controller;
    const std::size_t i = robots_.id(slot);
    const Vec2 p = robots_.position(slot);
    const double r = robots_.radius(slot);
    const double within2 = within * within;
    RealNear real;  // the real obstacles in range, for the virtual discs' push (if any)
    const bool collect = !virtual_obstacles.empty();
    if (sensing_.active()) {
      add_sensed(slot, a, within, near, collect ? &real : nullptr);
    } else {
      robots_.for_each_slot_near(slot, [&](std::size_t k) {
        const std::size_t j = robots_.id(k);
        const double xj = robots_.x(k), yj = robots_.y(k), rj = robots_.radius(k);
        const double dx = p.x() - xj, dy = p.y() - yj;
        const double d2 = dx * dx + dy * dy;
        if (within >= 0 && d2 <= within2) near(j, k);
        const double lim = c.robot_range + r + rj;
        if (d2 > lim * lim) return;
        const double d = std::sqrt(d2);
        const double s = d - r - rj;
        const double mag = barrier(c.robot_repulsion, s, c.robot_range);
        if (d > 0) {
          a.x() += mag * (dx / d);
          a.y() += mag * (dy / d);
        } else {
          a.x() += i < j ? mag : -mag;
        }
      }, rings_);
      const Vec2& goal = goal_;
      // One term per obstacle, at its nearest point (docs/rooms.md).
      obstacles_.for_each_near(p, r, [&](std::size_t, const Near& nr) {
        if (nr.s > c.obstacle_range) return;
        const Vec2 term = obstacle_term(c, nr.s, nr.n, goal - p);
        a += term;
        if (collect) real.add(nr.n, term);
      });
      for (std::size_t k : w_.dynamic_obstacles) {
        if (!state_->has_obstacle(k)) continue;
        const Near nr = nearest(w_, w_.obstacles[k], state_->obstacle_position[k], p, r);
        if (nr.s <= c.obstacle_range) {
          const Vec2 term = obstacle_term(c, nr.s, nr.n, goal - p);
          a += term;
          if (collect) real.add(nr.n, term);
        }
      }
    }
    if (virtual_obstacles.empty()) return;
    Vec2 push = Vec2::Zero();
    const double range = w_.stall.obstacle_range, beta = w_.stall.obstacle_repulsion;
    for (const Obstacle& o : virtual_obstacles) {
      Vec2 nrm;
      const double s = away(p, o.position, true, nrm) - r - o.radius;
      if (s < 0 && o.expel != Vec2::Zero()) push += barrier(beta, 0.25 * range, range) * o.expel;
      else if (s <= range) push += barrier(beta, s, range) * nrm;
    }
    a += keep_off_real(push, real);
  }

 private:
  // The same terms from the bodies robot i senses, at their sensed positions; neighbours
  // within `within` still come from the true state (they are heard, not sensed).
  template <class NearFn>
  void add_sensed(std::size_t slot, Vec2& a, double within, NearFn&& near, RealNear* real) const {
    const ControllerParams& c = w_.controller;
    const std::size_t i = robots_.id(slot);
    const Vec2 p = robots_.position(slot);
    const double r = robots_.radius(slot);
    if (within >= 0) {
      const double within2 = within * within;
      robots_.for_each_slot_near(slot, [&](std::size_t k) {
        const double dx = p.x() - robots_.x(k), dy = p.y() - robots_.y(k);
        if (dx * dx + dy * dy <= within2) near(robots_.id(k), k);
      }, rings_);
    }
    sensing_.for_each_robot(i, c.robot_range, [&](std::size_t j, const Vec2& pj, const Vec2&, double rj) {
      Vec2 nrm;
      const double s = away(p, pj, i < j, nrm) - r - rj;
      if (s <= c.robot_range) a += barrier(c.robot_repulsion, s, c.robot_range) * nrm;
    });
    const Vec2& goal = goal_;
    sensing_.for_each_obstacle(i, p, r, c.obstacle_range, [&](std::size_t, const Near& nr) {
      if (nr.s <= c.obstacle_range) {
        const Vec2 term = obstacle_term(c, nr.s, nr.n, goal - p);
        a += term;
        if (real) real->add(nr.n, term);
      }
    });
  }

  const World& w_;
  const Sensing& sensing_;
  const Vec2& goal_;
  const State* state_ = nullptr;  // of the last update(): where the dynamic obstacles are
  std::vector<double> radius_;
  PointGrid robots_;
  ObstacleGrid obstacles_;
  int rings_ = 1;
};

// The heading and the slots r_i, as every strategy keeps them (docs/strategies.md "Orientation").
class Tracker {
 public:
  explicit Tracker(const World& w) : w_(w), heading_(w.formation ? *w.formation : none_) {}

  // At this step: the heading from v_ref (initialised from p_ref before the first step),
  // then r_i = p_ref + R(theta) d_i, or R(theta)(d_i - d_bar) when `centered`, with the
  // team's slots d_i (d_bar over its members).
  void track(const Vec2& p_ref, const Vec2& v_ref, Reference& ref, const Team& team, bool centered = false) {
    ref.position = p_ref;
    ref.velocity = v_ref;
    if (!w_.formation) return;
    if (first_) heading_.reset(p_ref, w_.goal.position);
    first_ = false;
    heading_.update(v_ref, w_.time.dt);
    ref.theta = heading_.theta();
    const std::vector<Vec2>& d = team.slots;
    Vec2 dbar = Vec2::Zero();
    if (centered && team.count > 0) {
      for (std::size_t i = 0; i < d.size(); ++i)
        if (team.member[i]) dbar += d[i];
      dbar /= static_cast<double>(team.count);
    }
    ref.slots.resize(d.size());
    offsets_.resize(d.size());
    const double cs = std::cos(ref.theta), sn = std::sin(ref.theta);
    for (std::size_t i = 0; i < d.size(); ++i) {
      const Vec2 di = centered ? Vec2(d[i] - dbar) : d[i];
      offsets_[i] = Vec2(cs * di.x() - sn * di.y(), sn * di.x() + cs * di.y());
      ref.slots[i] = p_ref + offsets_[i];
    }
  }
  // R(theta) d_i (or R(theta)(d_i - d_bar)) of the last track().
  const std::vector<Vec2>& offsets() const { return offsets_; }

 private:
  const World& w_;
  static inline const FormationSpec none_{};
  HeadingFilter heading_;
  std::vector<Vec2> offsets_;
  bool first_ = true;
};

}  // namespace formation::detail
