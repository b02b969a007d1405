#pragma once
// Sensing (docs/sensing.md): what robot i perceives of the other
// bodies. A body farther than i's range, surface to surface, is not sensed; a sensed one
// is seen where it was `delay` steps ago (before step 0: where it started), displaced by
// a Gaussian error per axis drawn from a key of (seed, step sensed, observer, body), so
// the same world gives the same errors on any thread count. With every robot's sensing
// ideal none of this runs and the strategies read the state directly.

#include <formation/state.hpp>
#include <formation/world.hpp>

#include "../geometry/neighbor_grid.hpp"
#include "../random.hpp"

#include <cmath>
#include <map>
#include <vector>

namespace formation::detail {

// Draws for one observer at one sensing step: the key (seed, step, observer) is mixed
// once, and each body's pair of uniforms comes from one further mix of it, so a draw is a
// function of (seed, step, observer, body, salt) alone, whichever thread asks and when.
class KeyedGauss {
 public:
  KeyedGauss(std::uint64_t seed, std::int64_t step, std::uint64_t observer)
      : base_(splitmix(splitmix(splitmix(seed ^ (static_cast<std::uint64_t>(Stream::Sensing) << 56)) ^
                                static_cast<std::uint64_t>(step)) ^
                       observer)) {}
  // The longest draw there is: Box-Muller's radius sqrt(-2 ln u1) at the smallest u1,
  // 2^-33, is 6.7637056; this rounds it up past the last bits of log and sqrt.
  static constexpr double kMaxRadius = 6.764;

  // A 2-D standard Gaussian (Box-Muller on two 32-bit uniforms, the first kept off 0).
  Vec2 operator()(std::uint64_t body, std::uint64_t salt) const {
    return from_bits(splitmix(base_ ^ (body * 0x9E3779B97F4A7C15ull) ^ (salt << 58)));
  }
  // The draw of one 64-bit hash: its high half gives the radius, its low half the angle.
  static Vec2 from_bits(std::uint64_t z) {
    const double u1 = (static_cast<double>(z >> 32) + 0.5) * 0x1.0p-32;
    const double u2 = static_cast<double>(z & 0xFFFFFFFFull) * 0x1.0p-32;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double t = 6.283185307179586 * u2;
    return Vec2(r * std::cos(t), r * std::sin(t));
  }

 private:
  std::uint64_t base_;
};

class Sensing {
 public:
  // No sensed error is longer than this many sigma (KeyedGauss::kMaxRadius), so a body
  // whose true position is farther than a term's reach by more than this can never be
  // sensed within it, and skipping it changes nothing.
  static constexpr double kSigmas = KeyedGauss::kMaxRadius;

  explicit Sensing(const World& w);
  // Some robot senses imperfectly (now, or after a sensor event).
  bool active() const { return active_; }
  const SensingSpec& spec(std::size_t i) const { return spec_[i]; }
  void set(std::size_t i, const SensingSpec& spec);

  // Before each step's commands, with the state they are computed from.
  void update(const State& s);

  // Calls f(j, p, v, r_j) for every robot j != i that robot i senses now, with its sensed
  // position and velocity, among those whose true position then lies within `reach`
  // (surface to surface, m) of i plus the margin that delay and error need.
  // Velocity errors are drawn only `with_velocity` (repulsion reads none), position
  // errors only `with_position` (apf's attraction draws its summed error once).
  template <class F>
  void for_each_robot(std::size_t i, double reach, F&& f, bool with_velocity = false, bool with_position = true) const {
    Observer o;
    if (!observer(i, o)) return;
    const SensingSpec& sp = *o.spec;
    const PointGrid& g = *o.grid;
    const std::int64_t then = o.then;
    const Vec2 pi = o.position;
    const double ri = o.radius;
    const std::vector<Vec2>& V = past_v_[ring(then)];
    const double gate = std::min(sp.range, reach + margin(sp));
    const double centre = gate + ri + r_max_;
    const int rings = std::max(1, static_cast<int>(std::ceil(centre / g.cell())));
    const KeyedGauss gauss(seed_, then, i);
    const bool vel = with_velocity && sp.velocity_noise > 0;
    g.for_each_slot_near(o.slot, [&](std::size_t k) {
      const double rj = g.radius(k);
      const double dx = g.x(k) - pi.x(), dy = g.y(k) - pi.y();
      const double lim = gate + ri + rj;
      if (dx * dx + dy * dy > lim * lim) return;
      const std::size_t j = g.id(k);
      Vec2 p(g.x(k), g.y(k));
      if (with_position && sp.position_noise > 0) p += sp.position_noise * gauss(j, 0);
      if (vel) {
        f(j, p, Vec2(V[j] + sp.velocity_noise * gauss(j, 1)), rj);
      } else {
        f(j, p, V[j], rj);
      }
    }, rings);
  }

  // Calls f(k, near) for every obstacle k that robot i senses now, with its nearest point
  // to the robot disc (p_now, r_now) as sensed: the obstacle where it was `delay` steps
  // ago, moved by the sensing error (a shape translates; it never turns). Among those
  // within `reach` (surface to surface, m) of i plus the margin; an obstacle farther than
  // i's range from where i was then is not sensed.
  template <class F>
  void for_each_obstacle(std::size_t i, const Vec2& p_now, double r_now, double reach, F&& f) const {
    Observer o;
    if (!observer(i, o)) return;
    const SensingSpec& sp = *o.spec;
    const std::int64_t then = o.then;
    const Vec2 pi = o.position;
    const double ri = o.radius;
    const double gate = std::min(sp.range, reach + margin(sp));
    const KeyedGauss gauss(seed_, then, i);
    auto error = [&](std::size_t k) {
      return sp.position_noise > 0 ? Vec2(sp.position_noise * gauss(w_.robots.size() + k, 0)) : Vec2(Vec2::Zero());
    };
    obstacles_.for_each_span(p_now, [&](std::size_t k, const PlacedCapsule* first, const PlacedCapsule* last) {
      if (first->disc) {
        // A disc as the first model sensed it, to the bit, from its cell entry alone.
        const double lim = gate + ri + first->c;
        if ((first->a - pi).squaredNorm() > lim * lim) return;
        Vec2 at = first->a;
        if (sp.position_noise > 0) at += sp.position_noise * gauss(w_.robots.size() + k, 0);
        f(k, disc_near(at, first->c, p_now, r_now));
        return;
      }
      const Obstacle& ob = w_.obstacles[k];
      // The shape's span in this cell holds its capsules within reach of p_now, and so
      // its nearest point to pi when that is within the gate.
      if (nearest(w_, ob, ob.position, pi, ri).s > gate) return;
      f(k, obstacles_.near_span(k, first, last, error(k), p_now, r_now));
    });
    if (!w_.dynamic_obstacles.empty()) {
      const std::vector<Vec2>& O = past_o_[ring(then)];
      const std::vector<char>& in = past_in_[ring(then)];
      for (std::size_t k : w_.dynamic_obstacles) {
        if (!in[k]) continue;
        const Obstacle& ob = w_.obstacles[k];
        if (ob.disc()) {
          const double lim = gate + ri + ob.radius;
          if ((O[k] - pi).squaredNorm() > lim * lim) continue;
          Vec2 at = O[k];
          if (sp.position_noise > 0) at += sp.position_noise * gauss(w_.robots.size() + k, 0);
          f(k, disc_near(at, ob.radius, p_now, r_now));
          continue;
        }
        if (nearest(w_, ob, O[k], pi, ri).s > gate) continue;
        f(k, nearest(w_, ob, Vec2(O[k] + error(k)), p_now, r_now));
      }
    }
  }

  // What robot i senses of robot j now: false if j is beyond i's range (or gone).
  bool sense(std::size_t i, std::size_t j, Vec2& p, Vec2& v) const {
    const SensingSpec& sp = spec_[i];
    const std::int64_t then = step_ - sp.delay;
    const std::vector<Vec2>& P = past_p_[ring(then)];
    if (!present_.empty() && !present_[j]) return false;
    if ((P[j] - P[i]).norm() - radius_[i] - radius_[j] > sp.range) return false;
    p = P[j];
    v = past_v_[ring(then)][j];
    const KeyedGauss gauss(seed_, then, i);
    if (sp.position_noise > 0) p += sp.position_noise * gauss(j, 0);
    if (sp.velocity_noise > 0) v += sp.velocity_noise * gauss(j, 1);
    return true;
  }

  // apf's attraction: the sum of the sensed positions of the robots that `counts` admits
  // (members) within range, and their count. The summed error is one Gaussian of sigma
  // sqrt(count): exactly the law of the sum of their errors, drawn once rather than per
  // pair (so it is independent of the errors the repulsion sees).
  template <class Counts>
  std::pair<Vec2, double> sensed_sum(std::size_t i, Counts&& counts) const;

  // Where robot i's own delayed view puts body positions (for tests).
  std::int64_t step() const { return step_; }

 private:
  struct Grid {
    PointGrid points;
  };
  // Robot i as it senses now: its spec, the grid of its delay (which holds the
  // positions at `then`), its slot there, and its own position and radius then.
  // Read from the grid, in slot order, rather than by index: at 10,000 robots the
  // scattered reads of spec_[i], P[i] and radius_[j] missed the cache, and perf put
  // about 40 % of the sensed scan's samples on them.
  struct Observer {
    const SensingSpec* spec = nullptr;
    const PointGrid* grid = nullptr;
    std::size_t slot = 0;
    std::int64_t then = 0;
    Vec2 position = Vec2::Zero();
    double radius = 0;
  };
  // False when robot i is not in the world now.
  bool observer(std::size_t i, Observer& o) const {
    o.spec = uniform_ ? &spec_.front() : &spec_[i];
    o.grid = only_ ? &only_->points : &grids_.at(o.spec->delay).points;
    o.slot = o.grid->slot_of(i);
    if (o.slot == UINT32_MAX) return false;
    o.then = step_ - o.spec->delay;
    o.position = o.grid->position(o.slot);
    o.radius = o.grid->radius(o.slot);
    return true;
  }
  double margin(const SensingSpec& sp) const {
    return kSigmas * sp.position_noise + static_cast<double>(sp.delay) * w_.time.dt * 2.0 * w_.controller.max_speed;
  }
  std::size_t ring(std::int64_t step) const {
    return static_cast<std::size_t>(std::max<std::int64_t>(step, 0) % (deepest_ + 1));
  }
  void build_obstacles();
  void find_delays();

  const World& w_;
  std::uint64_t seed_;
  std::vector<SensingSpec> spec_;
  std::vector<double> radius_;
  double r_max_ = 0;
  bool active_ = false;
  std::int64_t deepest_ = 0;
  std::int64_t step_ = -1;
  std::vector<std::vector<Vec2>> past_p_, past_v_;
  std::vector<char> present_;
  std::vector<std::vector<Vec2>> past_o_;   // dynamic obstacles' positions, same ring
  std::vector<std::vector<char>> past_in_;  // and whether they were there
  std::map<std::int64_t, Grid> grids_;  // one per delay in use
  const Grid* only_ = nullptr;          // the one grid when one delay is in use
  bool uniform_ = false;                // every robot senses alike (spec_ all equal)
  std::vector<std::int64_t> delays_;    // the delays in use, each once
  ObstacleGrid obstacles_;
  double cell_ = 1;
};

template <class Counts>
std::pair<Vec2, double> Sensing::sensed_sum(std::size_t i, Counts&& counts) const {
  const SensingSpec& sp = spec_[i];
  const std::int64_t then = step_ - sp.delay;
  const std::vector<Vec2>& P = past_p_[ring(then)];
  Vec2 sum = Vec2::Zero();
  double n = 0;
  if (std::isfinite(sp.range)) {
    // The true positions of the robots within range (no error drawn per pair here) ...
    for_each_robot(i, sp.range, [&](std::size_t j, const Vec2& p, const Vec2&, double) {
      if (!counts(j)) return;
      sum += p;
      n += 1;
    }, false, false);
  } else {
    for (std::size_t j = 0; j < P.size(); ++j)
      if (j != i && counts(j)) {
        sum += P[j];
        n += 1;
      }
  }
  // ... and their summed error as one Gaussian of sigma sqrt(n): the sum's law exactly.
  if (sp.position_noise > 0 && n > 0) sum += sp.position_noise * std::sqrt(n) * KeyedGauss(seed_, then, i)(i, 2);
  return {sum, n};
}

}  // namespace formation::detail
