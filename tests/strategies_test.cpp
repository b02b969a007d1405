// The strategies of docs/strategies.md (src/control/*.cpp): each law on hand-computed
// states, a contact-free run against an independent re-computation of the page, open-
// field convergence, thread-count independence, and a golden hash per strategy.
#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/shape.hpp>
#include <formation/simulation.hpp>
#include <formation/world_loader.hpp>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "test_files.hpp"
#include "parallel.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

using formation::State;
using formation::Vec2;
using formation::World;
namespace fs = std::filesystem;

namespace {

World world(const std::string& yaml) { return formation::load_world_string(yaml, "test.yaml"); }

// Limits far away and repulsion off, so a law's raw formula is what comes out.
const char* kFree = "  max_accel: 1000\n  max_speed: 40\n  robot_repulsion: 0\n  obstacle_repulsion: 0\n";

void expect_vec(const Vec2& got, const Vec2& want, double tol = 1e-12) {
  EXPECT_NEAR(got.x(), want.x(), tol) << "got (" << got.transpose() << ") want (" << want.transpose() << ")";
  EXPECT_NEAR(got.y(), want.y(), tol) << "got (" << got.transpose() << ") want (" << want.transpose() << ")";
}

State state_of(const World& w, const std::vector<Vec2>& p, const std::vector<Vec2>& v) {
  State s = State::initial(w);
  s.position = p;
  s.velocity = v;
  return s;
}

}  // namespace

// ---- each law on hand-computed states ------------------------------------------------

TEST(LeaderFollower, LawOnAHandComputedState) {
  // Fixed orientation 0: slots r_1 = p_L + (-2, 2), r_2 = p_L + (-2, -2) (wedge, s = 2).
  const World w = world(std::string("goal: {position: [10, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
                                    "  - {name: a, position: [-1, 3]}\n  - {name: b, position: [-3, -1]}\n"
                                    "formation: {shape: wedge, spacing: 2, orientation: 0}\n"
                                    "controller:\n  type: leader_follower\n  goal_gain: 0.2\n  damping: 0.5\n"
                                    "  formation_gain: 1.5\n  velocity_gain: 0.7\n  leader_feedback: 0.4\n") + kFree);
  const State s = state_of(w, {{0, 0}, {-1, 3}, {-3, -1}}, {{1, 0}, {0, 1}, {0.5, 0}});
  std::vector<Vec2> u;
  formation::make_controller(w)->compute(s, u);
  // e_bar = (|(-2,2)-(-1,3)| + |(-2,-2)-(-3,-1)|) / 2 = sqrt(2); s_f = 1 / (1 + 0.4 sqrt 2).
  const double sf = 1 / (1 + 0.4 * std::sqrt(2.0));
  expect_vec(u[0], Vec2(sf * 0.2 * 10 - 0.5 * 1, 0));
  expect_vec(u[1], 1.5 * Vec2(-1, -1) + 0.7 * Vec2(1, -1));
  expect_vec(u[2], 1.5 * Vec2(1, -1) + 0.7 * Vec2(0.5, 0));
}

TEST(VirtualStructure, BodyAndRobotsOverTwoSteps) {
  const World w = world(std::string("goal: {position: [10, 0]}\ntime: {dt: 0.1}\nrobots:\n"
                                    "  - {name: L, position: [0, 0], leader: true}\n  - {name: a, position: [-3, 0]}\n"
                                    "formation: {shape: column, spacing: 2, orientation: 0}\n"
                                    "controller:\n  type: virtual_structure\n  goal_gain: 0.5\n  damping: 0.2\n"
                                    "  formation_gain: 2\n  velocity_gain: 1\n  leader_feedback: 1\n"
                                    "  structure_speed: 0.3\n  max_accel: 1000\n  max_speed: 4\n  robot_repulsion: 0\n"));
  const auto c = formation::make_controller(w);
  std::vector<Vec2> u;
  State s = state_of(w, {{0, 0}, {-3, 0}}, {{0, 0}, {0, 0}});
  c->compute(s, u);
  // Step 0: c = p_L, c_dot = 0: slots (0,0) and (-2,0).
  expect_vec(c->reference().position, Vec2(0, 0));
  expect_vec(u[0], Vec2(0, 0));
  expect_vec(u[1], Vec2(2 * 1, 0));
  // Body: a_c = 0.5 * 10 = 5, saturated to max_accel 1000 (no), w = 0.5, clamped to 0.3;
  // e = (0 + 1) / 2 = 0.5, c_dot = 0.3 / 1.5 = 0.2, c = 0.02.
  s.velocity = {{0.1, 0}, {0, 0}};
  c->compute(s, u);
  expect_vec(c->reference().position, Vec2(0.02, 0));
  expect_vec(c->reference().slots[1], Vec2(-1.98, 0));
  expect_vec(u[0], Vec2(2 * 0.02 + 1 * (0.2 - 0.1), 0));
  expect_vec(u[1], Vec2(2 * 1.02 + 1 * 0.2, 0));
}

TEST(Consensus, LawOverFixedEdges) {
  // Edges L-a, a-b: a hears L and b, b hears a. Orientation 0, column, s = 1.
  const World w = world(std::string("goal: {position: [10, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
                                    "  - {name: a, position: [-1, 1]}\n  - {name: b, position: [-3, -1]}\n"
                                    "formation: {shape: column, spacing: 1, orientation: 0}\n"
                                    "controller:\n  type: consensus\n  goal_gain: 0.2\n  damping: 0.5\n"
                                    "  formation_gain: 2\n  velocity_gain: 0.5\n  edges: [[L, a], [a, b]]\n") + kFree);
  const State s = state_of(w, {{0, 0}, {-1, 1}, {-3, -1}}, {{1, 0}, {0, 1}, {1, 1}});
  std::vector<Vec2> u;
  formation::make_controller(w)->compute(s, u);
  // q_L = (0,0), q_a = (-1,1) - (-1,0) = (0,1), q_b = (-3,-1) - (-2,0) = (-1,-1).
  expect_vec(u[0], Vec2(0.2 * 10 - 0.5, 0));
  expect_vec(u[1], -2 * (Vec2(0, 1) + Vec2(1, 2)) - 0.5 * (Vec2(-1, 1) + Vec2(-1, 0)));
  expect_vec(u[2], -2 * Vec2(-1, -2) - 0.5 * Vec2(1, 0));
}

// The same law over a communication block with delay 1 (docs/sensing.md): at step 1 a
// follower's neighbours are as they were at step 0, its own q and v as they are now:
// a_i = -k_p sum_j (q_i(1) - q_j(0)) - k_v sum_j (v_i(1) - v_j(0)). The control is the
// step itself: every state differs between steps 0 and 1, so a law reading the
// neighbours now, or its own state then, or either difference the other way round
// (v_j - v_i), misses by more than 0.1 m/s^2.
TEST(Consensus, LawOverACommunicationBlockReadsTheNeighboursOneDelayLate) {
  const World w = world(std::string("goal: {position: [10, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
                                    "  - {name: a, position: [-1, 1]}\n  - {name: b, position: [-3, -1]}\n"
                                    "formation: {shape: column, spacing: 1, orientation: 0}\n"
                                    "communication: {edges: [[L, a], [a, b]], delay: 1}\n"
                                    "controller:\n  type: consensus\n  goal_gain: 0.2\n  damping: 0.5\n"
                                    "  formation_gain: 2\n  velocity_gain: 0.5\n") + kFree);
  const std::vector<Vec2> p0 = {{0, 0}, {-1, 1}, {-3, -1}}, v0 = {{1, 0}, {0, 1}, {1, 1}};
  const std::vector<Vec2> p1 = {{0.25, -0.5}, {-0.75, 1.25}, {-3.5, -0.5}}, v1 = {{0.5, 0.25}, {-1, 0.5}, {2, -1}};
  State s0 = state_of(w, p0, v0), s1 = state_of(w, p1, v1);
  s1.step = 1;
  s1.time = w.time.dt;
  const auto c = formation::make_controller(w);
  std::vector<Vec2> u;
  c->compute(s0, u);
  c->compute(s1, u);
  const std::vector<Vec2> d = {{0, 0}, {-1, 0}, {-2, 0}};  // the column's slots
  auto q = [&](const std::vector<Vec2>& p, std::size_t i) { return Vec2(p[i] - d[i]); };
  const Vec2 want_a = -2 * (Vec2(q(p1, 1) - q(p0, 0)) + Vec2(q(p1, 1) - q(p0, 2))) -
                      0.5 * (Vec2(v1[1] - v0[0]) + Vec2(v1[1] - v0[2]));
  const Vec2 want_b = -2 * Vec2(q(p1, 2) - q(p0, 1)) - 0.5 * Vec2(v1[2] - v0[1]);
  expect_vec(u[0], Vec2(0.2 * (Vec2(10, 0) - p1[0]) - 0.5 * v1[0]));  // the leader obeys no neighbour
  expect_vec(u[1], want_a);
  expect_vec(u[2], want_b);
  // The velocity term the other way round would be this far off.
  EXPECT_GT((want_a - (want_a + 2 * 0.5 * (Vec2(v1[1] - v0[0]) + Vec2(v1[1] - v0[2])))).norm(), 0.1);
}

TEST(Consensus, CommRangeAndTheLoneFollower) {
  // comm_range 2.5: a hears L (2 m); c is 10 m from everyone and brakes.
  const World w = world(std::string("goal: {position: [10, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
                                    "  - {name: a, position: [-2, 0]}\n  - {name: c, position: [0, 10]}\n"
                                    "formation: {shape: column, spacing: 2, orientation: 0}\n"
                                    "controller:\n  type: consensus\n  damping: 0.5\n  formation_gain: 2\n"
                                    "  velocity_gain: 0.5\n  comm_range: 2.5\n") + kFree);
  const State s = state_of(w, {{0, 0}, {-2, 0}, {0, 10}}, {{0, 0}, {1, 0}, {0, 2}});
  std::vector<Vec2> u;
  formation::make_controller(w)->compute(s, u);
  expect_vec(u[1], -0.5 * Vec2(1, 0));  // q_a = q_L: only the velocity term
  expect_vec(u[2], -0.5 * Vec2(0, 2));  // no neighbour: -k_d v
}

TEST(Distance, LawOnAHandComputedState) {
  const World w = world(std::string("goal: {position: [10, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
                                    "  - {name: a, position: [-1, 1]}\n  - {name: b, position: [-3, 0]}\n"
                                    "formation: {shape: column, spacing: 2}\n"
                                    "controller:\n  type: distance\n  goal_gain: 0.2\n  damping: 0.5\n"
                                    "  formation_gain: 0.3\n  velocity_gain: 0.5\n") + kFree);
  const State s = state_of(w, {{0, 0}, {-1, 1}, {-3, 0}}, {{0, 0}, {0, 1}, {0, 0}});
  std::vector<Vec2> u;
  formation::make_controller(w)->compute(s, u);
  // Slots (0,0), (-2,0), (-4,0): delta_aL = 2, delta_ab = 2, delta_bL = 4.
  const Vec2 aL(-1, 1), ab(2, 1), bL(-3, 0), ba(-2, -1);
  expect_vec(u[1], -0.3 * ((2 - 4) * aL + (5 - 4) * ab) - 0.5 * (Vec2(0, 1) + Vec2(0, 1)));
  expect_vec(u[2], -0.3 * ((9 - 16) * bL + (5 - 4) * ba) - 0.5 * (Vec2(0, 0) + Vec2(0, -1)));
}

TEST(Behavior, SchemasOnAHandComputedState) {
  // Followers' keep-formation: a is 0.5 m off its slot (ramp), b 3 m (unit), c 0.01 m (dead zone).
  const World w = world(
      "goal: {position: [100, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
      "  - {name: a, position: [-2, 2.5]}\n  - {name: b, position: [-2, -5]}\n  - {name: c, position: [-4, 4.01]}\n"
      "obstacles:\n  - {name: o, position: [10, 0], radius: 1}\n"
      "formation: {shape: wedge, spacing: 2, orientation: 0}\n"
      "controller:\n  type: behavior\n  max_accel: 1000\n  max_speed: 2\n  velocity_gain: 3\n  goal_weight: 0.5\n"
      "  formation_weight: 0.8\n  obstacle_weight: 2\n  robot_weight: 0\n  dead_zone: 0.1\n  control_zone: 1.1\n"
      "  obstacle_sphere: 9\n  obstacle_margin: 1\n  goal_slow_radius: 1\n");
  const State s = state_of(w, {{0, 0}, {-2, 2.5}, {-2, -5}, {-4, 4.01}}, {{0, 0}, {0, 0}, {0.5, 0}, {0, 0}});
  std::vector<Vec2> u;
  formation::make_controller(w)->compute(s, u);
  // Leader: goal 0.5 (1, 0); obstacle clearance 10 - 0.5 - 1 = 8.5 <= 9: (9 - 8.5)/(9 - 1) along -x, weight 2.
  const Vec2 VL = 0.5 * Vec2(1, 0) + 2 * (0.5 / 8) * Vec2(-1, 0);
  expect_vec(u[0], 3 * (2 * VL / std::max(1.0, VL.norm())));
  // a: e = (0, -0.5), |e| in the ramp: (0.5 - 0.1)/(1.1 - 0.1) = 0.4.
  expect_vec(u[1], 3 * (2 * 0.8 * 0.4 * Vec2(0, -1)));
  // b: e = (0, 3): unit, weight 0.8; v_des = 2 * 0.8 (0, 1).
  expect_vec(u[2], 3 * (2 * 0.8 * Vec2(0, 1) - Vec2(0.5, 0)));
  expect_vec(u[3], Vec2(0, 0));
}

TEST(Behavior, UnitCenterSlotsAboutTheCentroid) {
  const World w = world(
      "goal: {position: [100, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
      "  - {name: a, position: [-2, 2]}\n  - {name: b, position: [-2, -2]}\n"
      "formation: {shape: wedge, spacing: 2, orientation: 0}\n"
      "controller:\n  type: behavior\n  reference: unit_center\n  robot_weight: 0\n");
  const State s = state_of(w, {{0, 0}, {-2, 2}, {-2, -2}}, {{0, 0}, {0, 0}, {0, 0}});
  const auto c = formation::make_controller(w);
  std::vector<Vec2> u;
  c->compute(s, u);
  // In its shape already: slots on the robots, about the centroid (-4/3, 0).
  expect_vec(c->reference().position, Vec2(-4.0 / 3, 0));
  for (int i = 0; i < 3; ++i) expect_vec(c->reference().slots[i], s.position[i], 1e-12);
  // Formation schemas all in the dead zone; each robot has the goal schema only:
  // V = 0.5 unit(p_g - p), v_des = max_speed V, u = k_v v_des (k_v = 2, max_speed 2).
  for (int i = 0; i < 3; ++i) expect_vec(u[i], 2 * 2 * 0.5 * (w.goal.position - s.position[i]).normalized());
}

// ---- a contact-free run against an independent re-computation ------------------------

namespace {

// docs/strategies.md written out again, directly and naively, from the page.
class Reference {
 public:
  explicit Reference(const World& w) : w_(w) {
    c_ = w.robots[w.leader].position.cast<float>().cast<double>();
  }

  void compute(const State& s, std::vector<Vec2>& u) {
    const auto& k = w_.controller.strategy;
    const auto& cp = w_.controller;
    const auto type = cp.type;
    const std::size_t n = w_.robots.size(), L = w_.leader;
    const auto& d = w_.formation->slots;
    const bool centered = type == formation::ControllerType::Behavior && k.reference == formation::BehaviorReference::UnitCenter;
    Vec2 p_ref = s.position[L], v_ref = s.velocity[L];
    if (type == formation::ControllerType::VirtualStructure) {
      p_ref = c_;
      v_ref = c_dot_;
    }
    Vec2 dbar = Vec2::Zero();
    if (centered) {
      p_ref = v_ref = Vec2::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        p_ref += s.position[i] / n;
        v_ref += s.velocity[i] / n;
        dbar += d[i] / n;
      }
    }
    // Heading.
    if (first_) {
      const Vec2 g = w_.goal.position - p_ref;
      e_ = g.norm() > 0 ? Vec2(g.normalized()) : Vec2(1, 0);
      first_ = false;
    }
    if (v_ref.norm() > w_.formation->heading_min_speed) {
      const double lambda = std::min(1.0, w_.time.dt / w_.formation->heading_filter);
      const Vec2 sum = e_ + lambda * (v_ref.normalized() - e_);
      if (sum.norm() > 0) e_ = sum.normalized();
    }
    const double th = w_.formation->angle ? *w_.formation->angle : std::atan2(e_.y(), e_.x());
    const Eigen::Rotation2Dd R(th);
    std::vector<Vec2> r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = p_ref + R * (d[i] - dbar);
    u.assign(n, Vec2::Zero());
    auto avoid = [&](std::size_t i) {
      Vec2 a = Vec2::Zero();
      for (std::size_t j = 0; j < n; ++j)
        if (j != i)
          a += formation::apf::robot_repulsion(cp, s.position[i], w_.robots[i].radius, i, s.position[j],
                                               w_.robots[j].radius, j);
      for (const auto& o : w_.obstacles)
        a += formation::apf::obstacle_repulsion(cp, s.position[i], w_.robots[i].radius, o, w_.goal.position);
      return a;
    };
    auto neighbours = [&](std::size_t i) {
      std::vector<std::size_t> out;
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && (s.position[i] - s.position[j]).norm() <= k.comm_range) out.push_back(j);
      return out;
    };
    double ebar = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (i != L) ebar += (r[i] - s.position[i]).norm() / (n - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 &p = s.position[i], &v = s.velocity[i];
      Vec2 a;
      switch (type) {
        case formation::ControllerType::LeaderFollower:
          a = i == L ? Vec2(cp.goal_gain * (w_.goal.position - p) / (1 + k.leader_feedback * ebar) - cp.damping * v)
                     : Vec2(k.formation_gain * (r[i] - p) + k.velocity_gain * (s.velocity[L] - v));
          a += avoid(i);
          break;
        case formation::ControllerType::VirtualStructure:
          a = k.formation_gain * (r[i] - p) + k.velocity_gain * (c_dot_ - v) + avoid(i);
          break;
        case formation::ControllerType::Consensus:
        case formation::ControllerType::Distance: {
          if (i == L) {
            a = cp.goal_gain * (w_.goal.position - p) - cp.damping * v;
          } else {
            const auto nb = neighbours(i);
            if (nb.empty()) {
              a = -cp.damping * v;
            } else {
              a = Vec2::Zero();
              for (std::size_t j : nb) {
                if (type == formation::ControllerType::Consensus)
                  a += -k.formation_gain * ((p - R * d[i]) - (s.position[j] - R * d[j]));
                else
                  a += -k.formation_gain * ((p - s.position[j]).squaredNorm() - (d[i] - d[j]).squaredNorm()) *
                       (p - s.position[j]);
                a += -k.velocity_gain * (v - s.velocity[j]);
              }
            }
          }
          a += avoid(i);
          break;
        }
        case formation::ControllerType::Behavior: {
          Vec2 V = Vec2::Zero();
          if (centered || i == L)
            V += k.goal_weight * (w_.goal.position - p) / std::max((w_.goal.position - p).norm(), k.goal_slow_radius);
          if (centered || i != L) {
            const Vec2 e = r[i] - p;
            const double m = e.norm() <= k.dead_zone     ? 0
                             : e.norm() < k.control_zone ? (e.norm() - k.dead_zone) / (k.control_zone - k.dead_zone)
                                                         : 1;
            if (m > 0) V += k.formation_weight * m * e.normalized();
          }
          auto schema = [](double gap, double S, double M) { return gap > S ? 0 : gap > M ? (S - gap) / (S - M) : 1000; };
          for (const auto& o : w_.obstacles) {
            const double gap = (p - o.position).norm() - w_.robots[i].radius - o.radius;
            V += k.obstacle_weight * schema(gap, k.obstacle_sphere, k.obstacle_margin) * (p - o.position).normalized();
          }
          for (std::size_t j = 0; j < n; ++j)
            if (j != i) {
              const double gap = (p - s.position[j]).norm() - w_.robots[i].radius - w_.robots[j].radius;
              V += k.robot_weight * schema(gap, k.robot_sphere, k.robot_margin) * (p - s.position[j]).normalized();
            }
          a = k.velocity_gain * (cp.max_speed * V / std::max(1.0, V.norm()) - v);
          break;
        }
        default: break;
      }
      u[i] = formation::apf::saturate(cp, a, v, w_.time.dt);
    }
    if (type == formation::ControllerType::VirtualStructure) {
      double e = 0;
      for (std::size_t i = 0; i < n; ++i) e += (r[i] - s.position[i]).norm() / n;
      Vec2 ac = cp.goal_gain * (w_.goal.position - c_) - cp.damping * wv_;
      if (ac.norm() > cp.max_accel) ac *= cp.max_accel / ac.norm();
      wv_ += w_.time.dt * ac;
      if (wv_.norm() > k.structure_speed) wv_ *= k.structure_speed / wv_.norm();
      c_dot_ = wv_ / (1 + k.leader_feedback * e);
      c_ += w_.time.dt * c_dot_;
    }
  }

 private:
  const World& w_;
  Vec2 e_ = Vec2(1, 0), c_, wv_ = Vec2::Zero(), c_dot_ = Vec2::Zero();
  bool first_ = true;
};

// Six robots and two obstacles on a contact-free course; `extra` sets the type and its keys.
World course(const std::string& extra) {
  return world("time: {dt: 0.01, duration: 30}\ngoal: {position: [40, 3]}\nrobots:\n"
               "  - {name: L, position: [0, 0], leader: true}\n  - {name: a, position: [-3, 2]}\n"
               "  - {name: b, position: [-2, -3]}\n  - {name: c, position: [-6, 4]}\n  - {name: d, position: [-5, -4]}\n"
               "  - {name: e, position: [-7, 7]}\n"
               "obstacles:\n  - {name: o1, position: [15, 9], radius: 2}\n  - {name: o2, position: [25, -6], radius: 2}\n"
               "formation: {shape: wedge, spacing: 2.5, heading_filter: 0.5}\n" + extra);
}

void expect_matches_reference(const World& w) {
  formation::Simulation sim(w);
  const auto controller = formation::make_controller(w);
  Reference ref(w);
  std::vector<Vec2> u, want;
  double worst = 0;
  for (std::int64_t k = 0; k < w.time.steps; ++k) {
    controller->compute(sim.state(), u);
    ref.compute(sim.state(), want);
    for (std::size_t i = 0; i < u.size(); ++i) worst = std::max(worst, (u[i] - want[i]).norm() / (1 + want[i].norm()));
    sim.step(u);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_TRUE(sim.contacts().empty()) << "the course is meant to be contact-free";
  // The run did move: the leader is well on its way.
  EXPECT_GT(sim.state().position[w.leader].x(), 10);
}

}  // namespace

TEST(LeaderFollower, ContactFreeRunMatchesThePage) {
  expect_matches_reference(course("controller: {type: leader_follower, goal_gain: 0.05, leader_feedback: 0.3}\n"));
}
TEST(VirtualStructure, ContactFreeRunMatchesThePage) {
  expect_matches_reference(course("controller: {type: virtual_structure, goal_gain: 0.05, leader_feedback: 0.5}\n"));
}
TEST(Consensus, ContactFreeRunMatchesThePage) {
  expect_matches_reference(course("controller: {type: consensus, goal_gain: 0.05, comm_range: 5}\n"));
}
TEST(Distance, ContactFreeRunMatchesThePage) {
  expect_matches_reference(course("controller: {type: distance, goal_gain: 0.05, comm_range: 6}\n"));
}
TEST(Behavior, ContactFreeRunMatchesThePage) {
  expect_matches_reference(course("controller: {type: behavior, goal_weight: 0.5}\n"));
  expect_matches_reference(course(
      "controller: {type: behavior, reference: unit_center, goal_weight: 0.5, obstacle_weight: 3, robot_weight: 3}\n"));
}

TEST(Reference, CatchesAWrongLaw) {
  // The reference is not just the controller again: a world whose gains the reference
  // reads differently (as if k_v were 0) must not match. Here: the controller with k_v,
  // compared with the reference on a world without it.
  const World with = course("controller: {type: leader_follower, velocity_gain: 2}\n");
  const World without = course("controller: {type: leader_follower, velocity_gain: 0}\n");
  formation::Simulation sim(with);
  const auto controller = formation::make_controller(with);
  Reference ref(without);
  std::vector<Vec2> u, want;
  double worst = 0;
  for (int k = 0; k < 50; ++k) {
    controller->compute(sim.state(), u);
    ref.compute(sim.state(), want);
    for (std::size_t i = 0; i < u.size(); ++i) worst = std::max(worst, (u[i] - want[i]).norm());
    sim.step(u);
  }
  EXPECT_GT(worst, 1e-3);
}

// ---- convergence in an open field -------------------------------------------------------

namespace {

// Five robots scattered about a leader crossing an open field; returns the summary.
formation::Summary open_field(const std::string& controller, const std::string& shape = "wedge") {
  const World w = world("time: {dt: 0.01, duration: 80}\ngoal: {position: [40, 0], tolerance: 0.5}\nrobots:\n"
                        "  - {name: L, position: [0, 0], leader: true}\n  - {name: a, position: [-4, 5]}\n"
                        "  - {name: b, position: [-1, -6]}\n  - {name: c, position: [-8, 1]}\n"
                        "  - {name: d, position: [-6, -3]}\n"
                        "formation: {shape: " + shape + ", spacing: 2.5, formed_tolerance: 0.01}\n" + controller);
  return formation::run_world(w);
}

}  // namespace

TEST(Convergence, LeaderFollowerFormsBelowOneCentimetre) {
  const auto s = open_field("controller: {type: leader_follower, goal_gain: 0.03, damping: 0.6}\n");
  ASSERT_TRUE(s.formation->formed_at) << s.formation->shape_error_final;
  EXPECT_LT(*s.formation->formed_at, 40);
  EXPECT_LT(s.formation->shape_error_final, 0.01);
  EXPECT_LT(s.formation->tracking_error_final, 0.01);
}

TEST(Convergence, VirtualStructureFormsBelowOneCentimetre) {
  const auto s = open_field("controller: {type: virtual_structure, goal_gain: 0.05, leader_feedback: 1}\n");
  ASSERT_TRUE(s.formation->formed_at) << s.formation->shape_error_final;
  EXPECT_LT(*s.formation->formed_at, 40);
  EXPECT_LT(s.formation->shape_error_final, 0.01);
}

TEST(Convergence, ConsensusFormsBelowOneCentimetre) {
  const auto s = open_field("controller: {type: consensus, goal_gain: 0.03, damping: 0.6}\n");
  ASSERT_TRUE(s.formation->formed_at) << s.formation->shape_error_final;
  EXPECT_LT(*s.formation->formed_at, 40);
  EXPECT_LT(s.formation->shape_error_final, 0.01);
}

TEST(Convergence, DistanceFormsUpToRotation) {
  // Distance control converges locally: from the pentagon turned by 50 degrees and each
  // robot up to 1 m off its slot, it forms the pentagon up to rotation (the shape error
  // is minimised over rotation; the heading-referenced tracking error need not vanish).
  // From the scattered start of the other strategies it settles in a wrong equilibrium.
  const World w = world("time: {dt: 0.01, duration: 80}\ngoal: {position: [40, 0], tolerance: 0.5}\nrobots:\n"
                        "  - {name: L, position: [0, 0], leader: true}\n  - {name: a, position: [-1.9, -0.3]}\n"
                        "  - {name: b, position: [-4.1, -1.7]}\n  - {name: c, position: [-1.0, -4.6]}\n"
                        "  - {name: d, position: [1.4, -1.9]}\n"
                        "formation: {shape: circle, spacing: 2.5, formed_tolerance: 0.01}\n"
                        "controller: {type: distance, goal_gain: 0.03, damping: 0.6, formation_gain: 0.1}\n");
  const auto s = formation::run_world(w);
  ASSERT_TRUE(s.formation->formed_at) << s.formation->shape_error_final;
  EXPECT_LT(s.formation->shape_error_final, 0.01);
  EXPECT_GT(s.formation->tracking_error_final, 0.5);  // formed turned, not at the heading's slots
}

TEST(Convergence, ApfHasNoShapeToForm) {
  // The negative control: the paper's law does not make a wedge of its own accord.
  const auto s = open_field("controller: {type: apf, goal_gain: 0.03, damping: 0.6}\n");
  EXPECT_FALSE(s.formation->formed_at);
  EXPECT_GT(s.formation->shape_error_final, 0.5);
}

// ---- determinism -----------------------------------------------------------------------

TEST(Strategies, LargeWorldsGiveTheSameBitsOnAnyThreadCount) {
  for (const char* type : {"leader_follower", "virtual_structure", "consensus", "distance", "behavior"}) {
    const World w = world(std::string("goal: {position: [200, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
                                      "  - {generate: grid, origin: [-80, -40], rows: 50, cols: 60, spacing: 1.3}\n"
                                      "formation: {shape: wedge, spacing: 1.5}\ncontroller: {type: ") + type +
                          (std::string(type) == "consensus" || std::string(type) == "distance" ? ", comm_range: 3" : "") + "}\n");
    State s = State::initial(w);
    for (std::size_t i = 0; i < s.velocity.size(); ++i) s.velocity[i] = Vec2(std::sin(i * 0.7), std::cos(i * 1.3));
    std::vector<Vec2> one, two;
    const int before = formation::detail::threads();
    formation::detail::set_threads(1);
    formation::make_controller(w)->compute(s, one);
    formation::detail::set_threads(2);
    formation::make_controller(w)->compute(s, two);
    formation::detail::set_threads(before);
    ASSERT_EQ(one.size(), 3001u);
    for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << type << " robot " << i;
  }
}

TEST(Behavior, NoiseComesFromTheSeed) {
  // The last state of a noisy unit_center run: the same for the same seed, other for another.
  auto last = [](int seed) {
    const World w = world("seed: " + std::to_string(seed) +
                          "\ntime: {dt: 0.01, duration: 5}\ngoal: {position: [20, 0]}\nrobots:\n"
                          "  - {name: L, position: [0, 0], leader: true}\n  - {name: a, position: [-3, 3]}\n"
                          "formation: {shape: wedge}\n"
                          "controller: {type: behavior, reference: unit_center, noise_weight: 0.5, noise_every: 20}\n");
    std::vector<Vec2> end;
    formation::FunctionRecorder keep([&](const formation::StepView& v) {
      if (v.last) end = v.state.position;
    });
    formation::RunOptions o;
    o.recorders.push_back(&keep);
    formation::run_world(w, o);
    return end;
  };
  EXPECT_EQ(last(4), last(4));
  EXPECT_NE(last(4), last(5));
}

namespace {

// fnv1a of trajectory.csv and formation.csv of a shipped world.
std::pair<std::uint64_t, std::uint64_t> hashes(const std::string& name, std::size_t threaded_robots = 0) {
  using formation::test::fnv1a;
  using formation::test::read;
  const formation::test::TempDir tmp;
  const fs::path& dir = tmp.path();
  formation::RunOptions o;
  o.out_dir = (dir / "o").string();
  o.threaded_robots = threaded_robots;
  formation::run_world(formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/" + name + ".yaml"), o);
  // 0 for formation.csv where the world has no shape (and so no such file).
  const bool shaped = fs::exists(dir / "o" / "formation.csv");
  const auto h = std::make_pair(fnv1a(read(dir / "o" / "trajectory.csv")),
                                shaped ? fnv1a(read(dir / "o" / "formation.csv")) : std::uint64_t{0});
  std::printf("%s fnv1a: trajectory 0x%016llx, formation 0x%016llx\n", name.c_str(),
              static_cast<unsigned long long>(h.first), static_cast<unsigned long long>(h.second));
  return h;
}

}  // namespace

// Update only on purpose (a change of a law), with the values these print; see docs/outputs.md.
const std::pair<const char*, std::pair<std::uint64_t, std::uint64_t>> kGolden[] = {
    {"compare/leader_follower", {0xe47f86bcbf9024bdull, 0x79880495e3677e8full}},
    {"compare/virtual_structure", {0x8bd0b2cb69b0e420ull, 0xe79557ed2a1a111bull}},
    {"compare/consensus", {0x819a6c4399ed34e9ull, 0x85a47497f94136abull}},
    {"compare/distance", {0x69461803f509f4b5ull, 0x297a1a07b2f46195ull}},
    {"compare/behavior", {0xb23db0901b4723ebull, 0xf6bca08bae6a174bull}},
    // The two escapes were rebuilt on purpose (issue 22: detours round the trap, one disc
    // filling it), which moved these two; the laws' five did not move. They moved again
    // when the escapes learnt to bring the whole team out (random_walk holds for
    // followers the trap hides, virtual_obstacle keeps its disc while it holds one).
    {"strategies/trap_random_walk", {0x89efe4bc83ac4555ull, 0}},
    {"strategies/trap_virtual_obstacle", {0xb7141adbcda89f23ull, 0}},
    // Differential-drive robots (docs/robots.md): a Robotarium team, TurtleBots through a
    // gap, and wheels that clip.
    {"compare/robots/leader_follower", {0xf960a6f4d124b1beull, 0xf3b81aeddd5ddcc5ull}},
    {"robots/turtlebot_gap", {0xe105a0152c6b705aull, 0x258267dffb02c225ull}},
    {"robots/wheels_clip", {0x5ed811875f1527efull, 0}},
    // Rooms (docs/rooms.md): walls, one wall round a passage, a door, a map, and a box.
    {"rooms/corridor", {0xeb7675230aa24ce9ull, 0xbc0fe773407c10e8ull}},
    {"rooms/corridor_one_wall", {0x297d69f6f03965fcull, 0x31d82b94faae5bbdull}},
    {"rooms/room_with_door", {0x966ecc8aac42a5a3ull, 0}},
    {"rooms/warehouse", {0x95cf9765f3ae8ab1ull, 0}},
    {"rooms/strategies/consensus", {0x1e89b82fba67b06eull, 0x3e7d7ea634a30844ull}}};

TEST(Strategies, GoldenHashes) {
  for (const auto& [name, want] : kGolden) {
    const auto got = hashes(name);
    EXPECT_EQ(got.first, want.first) << name << " trajectory.csv";
    EXPECT_EQ(got.second, want.second) << name << " formation.csv";
  }
}

// The same bytes when the hashed worlds' loops are split over two threads: these small
// worlds normally keep to one (below kThreadedRobots), so the threshold is lowered to one
// robot for the test (RunOptions::threaded_robots, which FORMATION_THREADED_ROBOTS sets
// for the benchmarks).
TEST(Strategies, GoldenHashesOnTwoThreads) {
  const int before = formation::detail::threads();
  formation::detail::set_threads(2);
  for (const auto& [name, want] : kGolden) {
    const auto got = hashes(name, 1);
    EXPECT_EQ(got.first, want.first) << name << " trajectory.csv on two threads";
    EXPECT_EQ(got.second, want.second) << name << " formation.csv on two threads";
  }
  formation::detail::set_threads(before);
}
