// The safety filters' cost (docs/safety.md, docs/performance.md), run on purpose:
// N robots (1,000 and 10,000) on a jittered lattice 2 m apart (the crowd scene's density,
// one robot per 4 m^2), 0.4 m radius, random
// velocities and commands, among discs (one per 100 robots); per step, in each of
// --rounds rounds: the bare Box2D step of the same bodies (b2World::Step, as
// Simulation takes it), then cbf, then orca, on the same state. Reported: each one's
// median time and the median of the per-round ratio to the bare step.
// Targets at N = 10,000: cbf at most 30% of the bare step, orca at most 40%.
//
//     build-bench/bench/formation_safety_bench [--rounds 5] [--steps 20]
#include "median.hpp"
#include "safety_scene.hpp"
#include <formation/safety.hpp>

#include "box2d_bodies.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using formation::State;
using formation::Vec2;
using formation::World;

using formation::bench::median;
using formation::bench::scene;

int main(int argc, char** argv) {
  int rounds = 5, steps = 20;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--rounds") rounds = std::atoi(argv[i + 1]);
    else if (std::string(argv[i]) == "--steps") steps = std::atoi(argv[i + 1]);
  }
  for (int n : {1000, 10000}) {
    // The discs sit at the centres of lattice squares, between four robots.
    const World cbf = scene(n, "cbf"), orca = scene(n, "orca");
    const State s = State::initial(cbf);
    const std::vector<Vec2> u_hat = formation::bench::commands(s.position.size());
    std::vector<double> tb, tc, to, rc, ro;
    std::int64_t changed_c = 0, changed_o = 0, infeasible_c = 0, infeasible_o = 0;
    for (int r = 0; r < rounds; ++r) {
      b2World b2(b2Vec2(0, 0));
      formation::detail::configure(b2);
      formation::detail::add_bodies(b2, cbf, nullptr);
      auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < steps; ++k) b2.Step(static_cast<float>(cbf.time.dt), 8, 3);
      const double bare = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
      formation::SafetyFilter fc(cbf), fo(orca);
      std::vector<Vec2> u;
      double sc = 0, so = 0;
      for (int k = 0; k < steps; ++k) {
        u = u_hat;
        t0 = std::chrono::steady_clock::now();
        const formation::SafetyStep c = fc.filter(s, u);
        sc += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        u = u_hat;
        t0 = std::chrono::steady_clock::now();
        const formation::SafetyStep o = fo.filter(s, u);
        so += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        changed_c = c.interventions, changed_o = o.interventions, infeasible_c = c.infeasible, infeasible_o = o.infeasible;
      }
      tb.push_back(bare);
      tc.push_back(sc / steps);
      to.push_back(so / steps);
      rc.push_back(sc / steps / bare);
      ro.push_back(so / steps / bare);
      std::fprintf(stderr, "N=%d round %d: bare %.3f ms, cbf %.3f ms, orca %.3f ms\n", n, r + 1, bare * 1e3, sc / steps * 1e3,
                   so / steps * 1e3);
    }
    std::printf("N = %d (cbf changed %lld, infeasible %lld; orca changed %lld, infeasible %lld of %d):\n", n,
                static_cast<long long>(changed_c), static_cast<long long>(infeasible_c), static_cast<long long>(changed_o),
                static_cast<long long>(infeasible_o), n);
    std::printf("  bare Box2D step %.3f ms; cbf %.3f ms (%.0f%% of it); orca %.3f ms (%.0f%%)\n", median(tb) * 1e3,
                median(tc) * 1e3, median(rc) * 100, median(to) * 1e3, median(ro) * 100);
  }
  return 0;
}
