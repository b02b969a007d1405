// `safety: {type: cbf}`: decentralized barrier certificates for double integrators
// (Wang, Ames, Egerstedt 2017), as docs/safety.md states them: one row per body within
// `range` of clearance, obstacles first (by distance), then robots (by distance), ties
// by index; the command nearest u_hat within the rows and |u| <= max_accel.
#include "filter.hpp"
#include "lp.hpp"
#include "rows.hpp"

#include "../geometry/capsule.hpp"
#include "../geometry/neighbor_grid.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace formation::detail::safety {

BarrierRow barrier_row(const Vec2& n, double D, double Ds, const Vec2& dv, double A, double share, bool curved,
                       double gamma, double alpha_i) {
  BarrierRow out;
  out.n = n;
  if (D > Ds) {
    const double root = std::sqrt(2 * A * (D - Ds));
    const double along = n.dot(dv);
    out.h = root + along;
    // b = gamma h^3 + A (n . dv) / sqrt(2 A (D - Ds)) [+ (|dv|^2 - (n . dv)^2) / D]: the row
    // h_dot >= -gamma h^3 solved for the accelerations, robot i's share of it.
    double b = gamma * out.h * out.h * out.h + A * along / root;
    if (curved) b += (dv.squaredNorm() - along * along) / D;
    out.bound = share * b;
  } else {
    out.bound = -alpha_i;  // push apart at full braking: n . u >= alpha_i
  }
  return out;
}

namespace {

// A row a . u <= b against the body at `distance` (index `index` among its kind).
struct CbfRow {
  double distance;
  std::size_t index;
  Vec2 a;
  double b;
};
struct CbfScratch {
  std::vector<CbfRow> obstacle_rows, robot_rows;
  std::vector<Line> lines;
};

class Cbf final : public Filter {
 public:
  explicit Cbf(const World& w) : w_(w) {
    for (const Robot& r : w.robots) {
      radius_.push_back(r.radius);
      rmax_ = std::max(rmax_, r.radius);
    }
    obstacles_.build(w, w.safety.range + rmax_);
  }

  void prepare(const State& s) override {
    state_ = &s;
    // Cells half the widest reach: the cells a robot's reach covers are found by their
    // distance from it, fewer than the 3 x 3 block of reach-sized cells.
    const double reach = w_.safety.range + 2 * rmax_;
    robots_.build(s.position, radius_, reach / 2, s.present);
  }

  RobotResult robot(const State& s, std::size_t i, const Vec2& u_hat) const override {
    const SafetySpec& k = w_.safety;
    const double alpha = w_.controller.max_accel, gamma = k.gain;
    const Vec2 p = s.position[i], v = s.velocity[i];
    const double rho = radius_[i];
    RobotResult out;
    // Scratch kept per thread: a robot's rows are built afresh each call, without allocating.
    thread_local CbfScratch scratch;
    std::vector<CbfRow>& obstacle_rows = scratch.obstacle_rows;
    std::vector<CbfRow>& robot_rows = scratch.robot_rows;
    std::vector<Line>& lines = scratch.lines;
    obstacle_rows.clear();
    robot_rows.clear();
    lines.clear();
    // One body's row: -n . u <= share * b when D > Ds, else n . u >= alpha (push apart at full braking).
    auto row = [&](const Vec2& n, double D, double Ds, const Vec2& dv, double A, double share, bool curved,
                   std::vector<CbfRow>& rows, std::size_t index) {
      const BarrierRow r = barrier_row(n, D, Ds, dv, A, share, curved, gamma, alpha);
      if (!std::isnan(r.h)) out.min_barrier = std::min(out.min_barrier, r.h);
      rows.push_back({D, index, Vec2(-n), r.bound});
    };
    auto obstacle = [&](std::size_t k_index, const Near& nr, const Vec2& vo) {
      if (nr.s > k.range) return;
      const double D = (p - nr.q).norm();
      const double Ds = rho + nr.c + k.margin;
      // Inside a solid shape: the D <= Ds case, pushed out along n.
      row(nr.n, nr.inside ? 0.0 : D, Ds, Vec2(v - vo), alpha, 1.0, nr.end, obstacle_rows, k_index);
    };
    obstacles_.for_each_near(p, rho, [&](std::size_t k_index, const Near& nr) { obstacle(k_index, nr, Vec2::Zero()); });
    for (std::size_t kd : w_.dynamic_obstacles) {
      if (!state_->has_obstacle(kd)) continue;
      const Obstacle& o = w_.obstacles[kd];
      obstacle(kd, nearest(w_, o, state_->obstacle_position[kd], p, rho), o.velocity);
    }
    // Every robot j with D - rho - rho_j <= range lies within range + rho + rmax.
    const double within = k.range + rho + rmax_, within2 = within * within;
    robots_.for_each_slot_within(robots_.slot_of(i), [&] { return within2; }, [&](std::size_t sj) {
      const Vec2 dp = p - robots_.position(sj);
      const double rj = robots_.radius(sj), far = k.range + rho + rj;
      // Far beyond range on the squares already (the exact test below decides the rest).
      if (dp.squaredNorm() > far * far * (1 + 1e-9)) return;
      const double D = dp.norm();
      if (D - rho - rj > k.range) return;
      const std::size_t j = robots_.id(sj);
      const Vec2 n = D > 0 ? Vec2(dp / D) : Vec2(i < j ? 1.0 : -1.0, 0.0);
      row(n, D, rho + robots_.radius(sj) + k.margin, Vec2(v - s.velocity[j]), 2 * alpha, 0.5, true, robot_rows, j);
    });
    // u_hat inside the disc and clear of every row by more than rounding: the solve below
    // would return u_hat itself, so the rows need no order and no program.
    const double u_norm = u_hat.norm();
    // Within the disc, or over it by rounding alone (a law saturated to max_accel).
    const bool in_disc = u_norm <= alpha * (1 + 1e-12);
    if (in_disc) {
      auto clear = [&](const CbfRow& r) { return r.a.dot(u_hat) - r.b < -1e-12 * (std::abs(r.b) + u_norm + 1); };
      if (std::all_of(obstacle_rows.begin(), obstacle_rows.end(), clear) &&
          std::all_of(robot_rows.begin(), robot_rows.end(), clear)) {
        out.u = u_hat;
        return out;
      }
    }
    auto by_distance = [](const CbfRow& x, const CbfRow& y) { return std::tie(x.distance, x.index) < std::tie(y.distance, y.index); };
    std::sort(obstacle_rows.begin(), obstacle_rows.end(), by_distance);
    std::sort(robot_rows.begin(), robot_rows.end(), by_distance);
    for (const CbfRow& r : obstacle_rows) lines.push_back(half_plane(r.a, r.b));
    for (const CbfRow& r : robot_rows) lines.push_back(half_plane(r.a, r.b));
    if (lines.empty()) {
      // No row: the nearest point of the disc |u| <= alpha, which is u_hat unless a law
      // (a plug-in, Python) asked for more than max_accel.
      out.u = in_disc ? u_hat : Vec2(u_hat * (alpha / u_norm));
      return out;
    }
    Vec2 u = u_hat;
    out.feasible = solve(lines, obstacle_rows.size(), alpha, u_hat, u);
    // Untouched when u_hat met every row and the disc: keep its bits. (program2 keeps an
    // inside target too, but a command the law saturated to max_accel can sit an ulp
    // outside |u| <= alpha, and its projection would count as an intervention.)
    bool met = in_disc;
    for (const Line& l : lines) met = met && violation(l, u_hat) <= 0;
    out.u = met ? u_hat : u;
    return out;
  }

 private:
  const World& w_;
  const State* state_ = nullptr;
  std::vector<double> radius_;
  double rmax_ = 0;
  PointGrid robots_;
  ObstacleGrid obstacles_;
};

}  // namespace

std::unique_ptr<Filter> make_cbf(const World& w) { return std::make_unique<Cbf>(w); }

}  // namespace formation::detail::safety
