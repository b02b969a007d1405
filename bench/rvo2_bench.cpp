// Our orca filter against RVO2 2.0's own RVOSimulator::doStep, in one process, on the
// safety benchmark's scene without discs (RVO2 has none): 10,000 agents (radius 0.4 m,
// margin 0.05 m, neighbor_dist 5 m, max_neighbors 10, time_horizon 2 s,
// time_horizon_obstacle 1 s, max_speed 1.5 m/s, step 0.02 s), preferred velocities
// v + h u_hat. Each round times --steps doStep calls of a fresh simulator, --steps orca
// filter calls on the same state, and --steps bare Box2D steps of the same bodies.
// Also reports how far our first new velocities lie from RVO2's (single precision).
//
// Built only when configured with -DFORMATION_RVO2_SOURCE=DIR (a checkout of RVO2 2.0,
// whose src/ is compiled in); nothing else in the project uses RVO2:
//
//     cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DFORMATION_BUILD_BENCHMARKS=ON \
//       -DFORMATION_RVO2_SOURCE=/path/to/RVO2
//     cmake --build build-bench -j2 --target formation_rvo2_bench
//     build-bench/bench/formation_rvo2_bench [--n 10000] [--rounds 7] [--steps 20]
#include "median.hpp"
#include "safety_scene.hpp"

#include <formation/safety.hpp>
#include <formation/world_loader.hpp>

#include "box2d_bodies.hpp"

#include <RVOSimulator.h>
#include <Vector2.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

using formation::State;
using formation::Vec2;
using formation::World;
using formation::bench::median;

namespace {

// RVO2's number type: float in RVO2 2.0 (a copy built with double shows that the
// differences in `agreement` are its rounding).
using Real = std::remove_cv_t<std::remove_reference_t<decltype(std::declval<RVO::Vector2>().x())>>;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::unique_ptr<RVO::RVOSimulator> rvo2(const World& w, const State& s, const std::vector<Vec2>& u_hat) {
  // Each agent's radius is ours plus half the margin: orca adds the margin once to the
  // sum of two robots' radii (docs/safety.md), RVO2 sums the agents' radii.
  auto sim = std::make_unique<RVO::RVOSimulator>();
  const double h = w.time.dt;
  sim->setTimeStep(static_cast<Real>(h));
  const formation::SafetySpec& k = w.safety;
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const RVO::Vector2 p(static_cast<Real>(s.position[i].x()), static_cast<Real>(s.position[i].y()));
    const RVO::Vector2 v(static_cast<Real>(s.velocity[i].x()), static_cast<Real>(s.velocity[i].y()));
    sim->addAgent(p, static_cast<Real>(k.neighbor_dist), static_cast<std::size_t>(k.max_neighbors),
                  static_cast<Real>(k.time_horizon), static_cast<Real>(k.time_horizon_obstacle),
                  static_cast<Real>(w.robots[i].radius + k.margin / 2), static_cast<Real>(w.controller.max_speed), v);
    const Vec2 pref = s.velocity[i] + h * u_hat[i];
    sim->setAgentPrefVelocity(i, RVO::Vector2(static_cast<Real>(pref.x()), static_cast<Real>(pref.y())));
  }
  return sim;
}

// Agreement among obstacles: `scenes` random scenes of 30 agents round a box and a
// concave L (RVO2's obstacle vertices and ours from the same polygons), the first new
// velocities compared.
void obstacle_agreement(int scenes) {
  double worst = 0;
  long agents = 0, above = 0;
  for (int sc = 0; sc < scenes; ++sc) {
    std::mt19937 rng(static_cast<unsigned>(sc));
    std::uniform_real_distribution<double> u(-8, 8), vel(-1, 1);
    // Positions and velocities as Box2D keeps them (single precision), for both.
    auto f = [](double x) { return static_cast<double>(static_cast<float>(x)); };
    std::vector<Vec2> pos, v, pref;
    auto clear_of_obstacles = [](const Vec2& p) {
      return !(p.x() > -3.5 && p.x() < 0.5 && p.y() > -3.5 && p.y() < 0.5) &&
             !(p.x() > 1.5 && p.x() < 6.5 && p.y() > 1.5 && p.y() < 6.5);
    };
    for (int k = 0; pos.size() < 30 && k < 100000; ++k) {
      const Vec2 p(f(u(rng)), f(u(rng)));
      bool ok = clear_of_obstacles(p);
      for (const Vec2& q : pos) ok = ok && (p - q).norm() > 0.85;
      const Vec2 vv(f(vel(rng)), f(vel(rng))), pp(vel(rng) * 1.4, vel(rng) * 1.4);
      if (!ok) continue;
      pos.push_back(p);
      v.push_back(vv);
      pref.push_back(pp);
    }
    std::ostringstream y;
    y.precision(17);
    y << "time: {dt: 0.02, duration: 1}\ngoal: {position: [50, 50]}\n"
         "controller: {type: apf, max_speed: 1.5, max_accel: 1000}\nrobot_defaults: {radius: 0.4}\n"
         "safety: {type: orca, time_horizon: 2, time_horizon_obstacle: 1, neighbor_dist: 5, max_neighbors: 10, "
         "margin: 0}\nrobots:\n";
    for (std::size_t i = 0; i < pos.size(); ++i)
      y << "  - {name: r" << i << ", position: [" << pos[i].x() << ", " << pos[i].y() << "], velocity: [" << v[i].x()
        << ", " << v[i].y() << "]" << (i == 0 ? ", leader: true" : "") << "}\n";
    const std::vector<std::vector<Vec2>> polygons = {{{-3, -3}, {0, -3}, {0, 0}, {-3, 0}},
                                                     {{2, 2}, {6, 2}, {6, 3}, {3, 3}, {3, 6}, {2, 6}}};
    y << "obstacles:\n";
    for (std::size_t k = 0; k < polygons.size(); ++k) {
      y << "  - {name: p" << k << ", polygon: [";
      for (std::size_t m = 0; m < polygons[k].size(); ++m)
        y << (m ? ", " : "") << "[" << polygons[k][m].x() << ", " << polygons[k][m].y() << "]";
      y << "]}\n";
    }
    const World w = formation::load_world_string(y.str(), "rvo2_obstacles.yaml");
    const State s = State::initial(w);
    RVO::RVOSimulator sim;
    sim.setTimeStep(static_cast<Real>(0.02));
    for (std::size_t i = 0; i < pos.size(); ++i) {
      sim.addAgent(RVO::Vector2(static_cast<Real>(pos[i].x()), static_cast<Real>(pos[i].y())), 5, 10, 2, 1,
                   static_cast<Real>(0.4), static_cast<Real>(1.5),
                   RVO::Vector2(static_cast<Real>(v[i].x()), static_cast<Real>(v[i].y())));
      sim.setAgentPrefVelocity(i, RVO::Vector2(static_cast<Real>(pref[i].x()), static_cast<Real>(pref[i].y())));
    }
    for (const auto& poly : polygons) {
      std::vector<RVO::Vector2> vs;
      for (const Vec2& q : poly) vs.emplace_back(static_cast<Real>(q.x()), static_cast<Real>(q.y()));
      sim.addObstacle(vs);
    }
    sim.processObstacles();
    sim.doStep();
    std::vector<Vec2> uu(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) uu[i] = (pref[i] - s.velocity[i]) / 0.02;
    formation::SafetyFilter filter(w);
    filter.filter(s, uu);
    for (std::size_t i = 0; i < pos.size(); ++i) {
      const RVO::Vector2 theirs = sim.getAgentVelocity(i);
      const double d = (Vec2(s.velocity[i] + 0.02 * uu[i]) - Vec2(theirs.x(), theirs.y())).norm();
      worst = std::max(worst, d);
      above += d > 1e-5;
      ++agents;
    }
  }
  std::printf("agreement among a box and a concave L: %ld agents in %d scenes, worst |v_ours - v_rvo2| %.3g m/s, %ld "
              "above 1e-5 m/s\n",
              agents, scenes, worst, above);
}

}  // namespace

int main(int argc, char** argv) {
  int n = 10000, rounds = 7, steps = 20;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--n") n = std::atoi(argv[i + 1]);
    else if (a == "--rounds") rounds = std::atoi(argv[i + 1]);
    else if (a == "--steps") steps = std::atoi(argv[i + 1]);
  }
  const World w = formation::bench::scene(n, "orca", false);
  const State s = State::initial(w);
  const std::vector<Vec2> u_hat = formation::bench::commands(s.position.size());
  const double h = w.time.dt;

  // Agreement: the first new velocities, ours against RVO2's.
  {
    auto sim = rvo2(w, s, u_hat);
    sim->doStep();
    formation::SafetyFilter f(w);
    std::vector<Vec2> u = u_hat;
    f.filter(s, u);
    double worst = 0, worst_same = 0;
    long above = 0, other_neighbours = 0;
    const double nd2 = w.safety.neighbor_dist * w.safety.neighbor_dist;
    const std::size_t most = static_cast<std::size_t>(w.safety.max_neighbors);
    for (std::size_t i = 0; i < u.size(); ++i) {
      const RVO::Vector2 theirs = sim->getAgentVelocity(i);
      const double d = (Vec2(s.velocity[i] + h * u[i]) - Vec2(theirs.x(), theirs.y())).norm();
      worst = std::max(worst, d);
      if (d <= 1e-5) continue;
      ++above;
      // Did RVO2 keep other neighbours? Its distances are single precision, so two at
      // nearly the same distance can swap at the last place kept.
      std::vector<std::pair<double, std::size_t>> all;
      for (std::size_t j = 0; j < u.size(); ++j) {
        const double d2 = (s.position[j] - s.position[i]).squaredNorm();
        if (j != i && d2 < nd2) all.emplace_back(d2, j);
      }
      std::sort(all.begin(), all.end());
      all.resize(std::min(all.size(), most));
      std::vector<std::size_t> ours, rvo;
      for (const auto& a : all) ours.push_back(a.second);
      for (std::size_t k = 0; k < sim->getAgentNumAgentNeighbors(i); ++k) rvo.push_back(sim->getAgentAgentNeighbor(i, k));
      std::sort(ours.begin(), ours.end());
      std::sort(rvo.begin(), rvo.end());
      if (ours != rvo) ++other_neighbours;
      else worst_same = std::max(worst_same, d);
    }
    std::printf("agreement: %zu agents, worst |v_ours - v_rvo2| %.3g m/s; %ld above 1e-5 m/s, of which %ld where RVO2 "
                "kept other neighbours (worst of the rest %.3g m/s)\n",
                u.size(), worst, above, other_neighbours, worst_same);
  }

  obstacle_agreement(200);

  std::vector<double> tb, to, tr, r_orca_bare, r_orca_rvo2, r_rvo2_bare;
  for (int r = 0; r < rounds; ++r) {
    auto sim = rvo2(w, s, u_hat);
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) sim->doStep();
    const double rvo = seconds_since(t0) / steps;

    formation::SafetyFilter f(w);
    double orca = 0;
    for (int k = 0; k < steps; ++k) {
      std::vector<Vec2> u = u_hat;
      t0 = std::chrono::steady_clock::now();
      f.filter(s, u);
      orca += seconds_since(t0);
    }
    orca /= steps;

    b2World b2(b2Vec2(0, 0));
    formation::detail::configure(b2);
    formation::detail::add_bodies(b2, w, nullptr);
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) b2.Step(static_cast<Real>(h), 8, 3);
    const double bare = seconds_since(t0) / steps;

    tb.push_back(bare);
    to.push_back(orca);
    tr.push_back(rvo);
    r_orca_bare.push_back(orca / bare);
    r_orca_rvo2.push_back(orca / rvo);
    r_rvo2_bare.push_back(rvo / bare);
    std::fprintf(stderr, "round %d: bare %.3f ms, orca %.3f ms, RVO2 doStep %.3f ms\n", r + 1, bare * 1e3, orca * 1e3,
                 rvo * 1e3);
  }
  std::printf("N = %d: bare Box2D step %.3f ms; orca %.3f ms; RVO2 doStep %.3f ms\n", n, median(tb) * 1e3,
              median(to) * 1e3, median(tr) * 1e3);
  std::printf("  medians of per-round ratios: orca / bare %.2f, orca / RVO2 %.2f, RVO2 / bare %.2f\n",
              median(r_orca_bare), median(r_orca_rvo2), median(r_rvo2_bare));
  return 0;
}
