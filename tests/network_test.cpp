// Communication (src/control/network.cpp, src/geometry/graph.cpp): lambda2 against closed
// forms, loss rates against their laws, delay as an exact shift, link events, stale
// leader states, and determinism of the draws.
#include <formation/controller.hpp>
#include <formation/graph.hpp>
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "control/network.hpp"
#include "test_files.hpp"

#include <cmath>
#include "parallel.hpp"

using formation::Edges;
using formation::State;
using formation::Vec2;
using formation::World;
using formation::test::error_of;
using formation::test::fnv1a;
using formation::test::read;
using formation::test::TempDir;
using testing::HasSubstr;

namespace {

constexpr double kPi = 3.14159265358979323846;

World world(const std::string& yaml) { return formation::load_world_string(yaml, "w.yaml"); }

Edges path(std::size_t n) {
  Edges e;
  for (std::size_t i = 0; i + 1 < n; ++i) e.emplace_back(i, i + 1);
  return e;
}
Edges cycle(std::size_t n) {
  Edges e = path(n);
  e.emplace_back(0, n - 1);
  return e;
}
Edges complete(std::size_t n) {
  Edges e;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) e.emplace_back(i, j);
  return e;
}

// Two robots linked by one edge, for counting what arrives.
std::string pair_world(const std::string& comm, std::int64_t seed = 0) {
  return "seed: " + std::to_string(seed) +
         "\ntime: {dt: 0.01, duration: 10}\ncontroller: {type: consensus}\nformation: {shape: line, spacing: 2}\n"
         "goal: {position: [10, 0]}\nrobots:\n  - {name: lead, position: [0, 0], leader: true}\n"
         "  - {name: f, position: [0, 2]}\ncommunication: " + comm + "\n";
}

// The fraction of steps 0..steps-1 in which robot 1's message from robot 0 was lost.
double loss_rate(const World& w, std::int64_t steps) {
  formation::detail::Network net(w, false);
  formation::Team team;
  team.member.assign(2, 1);
  team.count = 2;
  State s = State::initial(w);
  std::int64_t lost = 0;
  for (std::int64_t t = 0; t < steps; ++t) {
    s.step = t;
    net.exchange(s, team, 0.0);
    const auto& heard = net.heard(1);
    if (heard.empty() || heard[0].sent != t) ++lost;
  }
  return static_cast<double>(lost) / static_cast<double>(steps);
}

}  // namespace

TEST(Graph, Lambda2OfPathCycleAndCompleteGraphsMatchTheirClosedForms) {
  for (std::size_t n : {2u, 3u, 5u, 10u, 50u, 300u, 301u, 800u}) {
    const double N = static_cast<double>(n);
    const double tol = n > formation::kDenseLambda2 ? 1e-8 : 1e-10;
    EXPECT_NEAR(formation::algebraic_connectivity(n, path(n)), 2 * (1 - std::cos(kPi / N)), tol) << "path " << n;
    if (n >= 3) {
      EXPECT_NEAR(formation::algebraic_connectivity(n, cycle(n)), 2 * (1 - std::cos(2 * kPi / N)), tol) << "cycle " << n;
    }
    if (n <= 400) {
      EXPECT_NEAR(formation::algebraic_connectivity(n, complete(n)), N, 1e-8 * N) << "complete " << n;
    }
  }
}

TEST(Graph, DisconnectedGraphsHaveLambda2ZeroAndTheirComponentsCounted) {
  Edges two = {{0, 1}, {2, 3}};
  EXPECT_EQ(formation::count_components(4, two), 2);
  EXPECT_EQ(formation::algebraic_connectivity(4, two), 0.0);
  EXPECT_EQ(formation::count_components(5, two), 3);  // node 4 alone
  two.emplace_back(1, 2);
  EXPECT_EQ(formation::count_components(4, two), 1);
  EXPECT_GT(formation::algebraic_connectivity(4, two), 0.0);
  const formation::NetworkStats s = formation::network_stats(4, two);
  EXPECT_EQ(s.nodes, 4);
  EXPECT_EQ(s.edges, 3);
}

TEST(Network, BernoulliLossRateWithinThreeSigma) {
  const std::int64_t T = 200000;
  const double p = 0.3, sigma = std::sqrt(p * (1 - p) / static_cast<double>(T));
  EXPECT_NEAR(loss_rate(world(pair_world("{edges: [[lead, f]], loss: 0.3}")), T), p, 3 * sigma);
  EXPECT_EQ(loss_rate(world(pair_world("{edges: [[lead, f]]}")), 1000), 0.0);
}

TEST(Network, GilbertElliottLongRunLossWithinThreeSigma) {
  // With loss_bad = 1 a message is lost exactly when the chain is bad: a two-state chain
  // of stationary probability pi = p_gb / (p_gb + p_bg) and eigenvalue lambda = 1 - p_gb - p_bg,
  // whose mean over T steps has variance pi (1 - pi) (1 + lambda) / ((1 - lambda) T).
  const double gb = 0.05, bg = 0.2, pi = gb / (gb + bg), lambda = 1 - gb - bg;
  const std::int64_t T = 400000;
  const double sigma = std::sqrt(pi * (1 - pi) * (1 + lambda) / ((1 - lambda) * static_cast<double>(T)));
  const double rate =
      loss_rate(world(pair_world("{edges: [[lead, f]], burst: {p_good_bad: 0.05, p_bad_good: 0.2, loss_bad: 1}}")), T);
  EXPECT_NEAR(rate, pi, 3 * sigma);
  // loss_bad scales it: p_gb loss_bad / (p_gb + p_bg) (a looser bound: the extra coin adds variance).
  const double half =
      loss_rate(world(pair_world("{edges: [[lead, f]], burst: {p_good_bad: 0.05, p_bad_good: 0.2, loss_bad: 0.5}}")), T);
  EXPECT_NEAR(half, 0.5 * pi, 4 * sigma);
}

TEST(Network, BurstsComeInRunsAndBernoulliDoesNot) {
  // Same mean loss, 0.2: the mean run of losses is 1 / p_bg = 5 steps in bursts, 1 / (1 - p) = 1.25 alone.
  auto mean_run = [](const World& w) {
    formation::detail::Network net(w, false);
    formation::Team team;
    team.member.assign(2, 1);
    team.count = 2;
    State s = State::initial(w);
    std::int64_t runs = 0, lost = 0;
    bool in_run = false;
    for (std::int64_t t = 0; t < 100000; ++t) {
      s.step = t;
      net.exchange(s, team, 0.0);
      const bool l = net.heard(1)[0].sent != t;
      lost += l;
      if (l && !in_run) ++runs;
      in_run = l;
    }
    return static_cast<double>(lost) / static_cast<double>(runs);
  };
  EXPECT_NEAR(mean_run(world(pair_world("{edges: [[lead, f]], burst: {p_good_bad: 0.05, p_bad_good: 0.2}}"))), 5.0, 0.4);
  EXPECT_NEAR(mean_run(world(pair_world("{edges: [[lead, f]], loss: 0.2}"))), 1.25, 0.05);
}

TEST(Network, DelayShiftsTheFollowerExactly) {
  // The leader never feels the follower (6 m apart, robot_range 2) and the formation's
  // angle is fixed, so a follower that hears the leader k steps late moves exactly as
  // the undelayed one did k steps earlier (it starts in its slot, at rest).
  auto run = [](int delay) {
    const World w = world(
        "time: {dt: 0.01, duration: 20}\ncontroller: {type: leader_follower, goal_gain: 0.5}\n"
        "formation: {shape: column, spacing: 6, orientation: 0}\ngoal: {position: [20, 0]}\n"
        "robots:\n  - {name: lead, position: [0, 0], leader: true}\n  - {name: f, position: [-6, 0]}\n"
        "communication: {edges: [[lead, f]], delay: " + std::to_string(delay) + "}\n");
    std::vector<State> states;
    formation::FunctionRecorder rec([&](const formation::StepView& v) { states.push_back(v.state); });
    formation::RunOptions o;
    o.recorders = {&rec};
    formation::run_world(w, o);
    return states;
  };
  const int k = 25;
  const auto now = run(0), late = run(k);
  ASSERT_EQ(now.size(), late.size());
  for (std::size_t t = 0; t + k < now.size(); t += 7) {
    EXPECT_EQ(late[t + k].position[1], now[t].position[1]) << "step " << t;
    EXPECT_EQ(late[t].position[0], now[t].position[0]) << "step " << t;  // the leader is the same
  }
  EXPECT_NE(late[500].position[1], now[500].position[1]);  // and the delay did change something
}

TEST(Network, SameSeedSameBytesOtherSeedOtherBytes) {
  auto bytes = [](std::int64_t seed) {
    TempDir tmp;
    formation::RunOptions o;
    o.out_dir = (tmp / "o").string();
    formation::run_world(world(pair_world("{range: 5, loss: 0.5, delay: 3}", seed)), o);
    return read(tmp / "o" / "trajectory.csv");
  };
  EXPECT_EQ(fnv1a(bytes(1)), fnv1a(bytes(1)));
  EXPECT_NE(fnv1a(bytes(1)), fnv1a(bytes(2)));
}

TEST(Network, LinkEventsSplitAndRejoinTheGraph) {
  TempDir tmp;
  const World w = world(
      "time: {dt: 0.01, duration: 6}\ncontroller: {type: consensus}\nformation: {shape: column, spacing: 2}\n"
      "goal: {position: [10, 0]}\nrobots:\n  - {name: a, position: [0, 0], leader: true}\n"
      "  - {name: b, position: [-2, 0]}\n  - {name: c, position: [-4, 0]}\n"
      "communication: {edges: [[a, b], [b, c]]}\n"
      "events:\n  - {at: 2, link_down: [b, c]}\n  - {at: 4, link_up: [c, b]}\n"
      "record: {every: 100}\nexpect: {connected: false}\n");
  formation::RunOptions o;
  o.out_dir = (tmp / "o").string();
  const formation::Summary s = formation::run_world(w, o);
  const std::string csv = read(tmp / "o" / "network.csv");
  EXPECT_THAT(csv, HasSubstr("\n100,1,2,1,0.9999999999999998\n"));  // a path of three: lambda2 = 2(1 - cos(pi/3)) = 1, rounded
  EXPECT_THAT(csv, HasSubstr("\n200,2,1,2,0\n"));     // cut before step 200
  EXPECT_THAT(csv, HasSubstr("\n400,4,2,1,0.9999999999999998\n"));     // and back
  EXPECT_TRUE(s.expect_passed);
  EXPECT_EQ(s.network.components_max, 2);
  EXPECT_DOUBLE_EQ(*s.network.first_disconnected_at, 2.0);
  EXPECT_DOUBLE_EQ(s.network.longest_disconnected, 2.0);
  EXPECT_THAT(read(tmp / "o" / "events.csv"), HasSubstr("200,2,link_down,b,with=c\n"));
}

TEST(Network, ConnectedExpectationFailsWhenTheGraphSplits) {
  const std::string y =
      "time: {dt: 0.01, duration: 3}\ncontroller: {type: consensus}\nformation: {shape: line, spacing: 2}\n"
      "goal: {position: [10, 0]}\nrobots:\n  - {name: a, position: [0, 0], leader: true}\n  - {name: b, position: [0, 2]}\n"
      "communication: {edges: [[a, b]]}\nexpect: {connected: true}\n";
  EXPECT_TRUE(formation::run_world(world(y)).expect_passed);
  const formation::Summary s = formation::run_world(world(y + "events: [{at: 1, link_down: [a, b]}]\n"));
  EXPECT_FALSE(s.expect_passed);
  EXPECT_THAT(s.expect_failures.at(0), HasSubstr("split into 2 components at t=1 s"));
}

TEST(Network, AFollowerOutOfRangeKeepsTheLastLeaderStateItKnew) {
  // f is 50 m from everyone with a 5 m range: it only ever knows where the leader
  // started, so it settles in its slot about that point; g, in range, follows to the goal.
  const World w = world(
      "time: {dt: 0.01, duration: 40}\ncontroller: {type: leader_follower, goal_gain: 0.5}\n"
      "formation: {shape: column, spacing: 2, orientation: 0}\ngoal: {position: [20, 0]}\n"
      "robots:\n  - {name: lead, position: [0, 0], leader: true}\n  - {name: g, position: [-2, 0]}\n"
      "  - {name: f, position: [-50, 30]}\ncommunication: {range: 5}\n");
  std::vector<State> states;
  formation::FunctionRecorder rec([&](const formation::StepView& v) { states.push_back(v.state); });
  formation::RunOptions o;
  o.recorders = {&rec};
  formation::run_world(w, o);
  EXPECT_LT((states.back().position[2] - Vec2(-4, 0)).norm(), 0.05);  // slot 2 about (0, 0)
  EXPECT_LT((states.back().position[1] - Vec2(18, 0)).norm(), 0.5);   // g behind the leader at the goal
}

TEST(Network, LoaderRefusesContradictionsAndBadProbabilities) {
  const std::string base = pair_world("");
  auto with = [&](const std::string& comm) { return pair_world(comm); };
  EXPECT_THAT(error_of(with("{range: 3, edges: [[lead, f]]}")), HasSubstr("range or communication.edges, not both"));
  EXPECT_THAT(error_of(with("{loss: 1.5}")), HasSubstr("communication.loss must be a probability from 0 to 1"));
  EXPECT_THAT(error_of(with("{loss: -0.1}")), HasSubstr("must be a probability"));
  EXPECT_THAT(error_of(with("{loss: 0.1, burst: {p_good_bad: 0.1}}")), HasSubstr("loss or communication.burst, not both"));
  EXPECT_THAT(error_of(with("{burst: {p_bad_good: 0.1}}")), HasSubstr("burst needs 'p_good_bad'"));
  EXPECT_THAT(error_of(with("{burst: {p_good_bad: 0, p_bad_good: 0}}")), HasSubstr("must be > 0"));
  EXPECT_THAT(error_of(with("{delay: -1}")), HasSubstr("communication.delay must be from 0 to 10000"));
  EXPECT_THAT(error_of(with("{range: -2}")), HasSubstr("communication.range must be > 0"));
  EXPECT_THAT(error_of(with("{edges: [[lead, nobody]]}")), HasSubstr("no robot is named 'nobody'"));
  EXPECT_THAT(error_of(with("{speed: 3}")), HasSubstr("unknown key 'speed' in communication"));
  std::string both = pair_world("{range: 3}");
  both.replace(both.find("{type: consensus}"), 17, "{type: consensus, comm_range: 2}");
  EXPECT_THAT(error_of(both), HasSubstr("controller.comm_range and a communication block both give the graph"));
  std::string no_block = pair_world("{}");
  no_block.replace(no_block.find("communication: {}"), 17, "events: [{at: 1, link_down: [lead, f]}]");
  EXPECT_THAT(error_of(no_block), HasSubstr("link_down needs a 'communication' block"));
  EXPECT_THAT(error_of(with("{range: 3}\nevents: [{at: 1, link_up: [lead, f]}]")), HasSubstr("is not down"));
  EXPECT_THAT(error_of(with("{range: 3}\nevents: [{at: 1, link_down: [lead, f]}, {at: 2, link_down: [f, lead]}]")),
              HasSubstr("is already down"));
  EXPECT_THAT(error_of(with("{range: 3}\nevents: [{at: 1, link_down: [f, f]}]")), HasSubstr("with itself"));
  (void)base;
}

TEST(Network, LossAndRelayGiveTheSameBitsOnAnyThreadCount) {
  // 2,101 robots: the exchange runs on every thread (from 2,048 receivers).
  for (const char* type : {"consensus", "leader_follower"}) {
    auto last = [&](int threads) {
      const int before = formation::detail::threads();
      formation::detail::set_threads(threads);
      std::vector<State> states;
      formation::FunctionRecorder rec([&](const formation::StepView& v) {
        if (v.last) states.push_back(v.state);
      });
      formation::RunOptions o;
      o.recorders = {&rec};
      formation::run_world(
          world(std::string("time: {dt: 0.01, duration: 0.2}\ncontroller: {type: ") + type +
                "}\nformation: {shape: wedge, spacing: 1.5}\ngoal: {position: [200, 0]}\nrobots:\n"
                "  - {name: L, position: [0, 0], leader: true}\n"
                "  - {generate: grid, origin: [-80, -40], rows: 50, cols: 42, spacing: 1.3}\n"
                "communication: {range: 3, delay: 2, burst: {p_good_bad: 0.2, p_bad_good: 0.3, loss_bad: 0.9}}\n"),
          o);
      formation::detail::set_threads(before);
      return states.back().position;
    };
    EXPECT_EQ(last(1), last(2)) << type;
  }
}

TEST(Network, RangeLinksAreExactlyThePairsWithinRangeAsRobotsMove) {
  // 400 robots whose positions are moved by hand, 4 cm a step in directions of their own,
  // so they cross the candidate lists' skin (a quarter of the range) many times over: at
  // every step the entries linked now must be exactly the brute-force pairs within range.
  const World w = world(
      "time: {dt: 0.01, duration: 10}\ncontroller: {type: consensus}\nformation: {shape: wedge, spacing: 1}\n"
      "goal: {position: [100, 0]}\nrobots:\n  - {name: L, position: [-1, -1], leader: true}\n"
      "  - {generate: grid, origin: [0, 0], rows: 20, cols: 20, spacing: 1.1}\n"
      "communication: {range: 2}\n");
  formation::detail::Network net(w, false);
  formation::Team team;
  const std::size_t n = w.robots.size();
  team.member.assign(n, 1);
  team.count = n;
  team.leader = w.leader;
  State s = State::initial(w);
  std::size_t links = 0;
  for (std::int64_t t = 0; t < 300; ++t) {
    s.step = t;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = 2.399963 * static_cast<double>(i) + 0.002 * static_cast<double>(t * (i % 7));
      s.position[i] += 0.04 * Vec2(std::cos(a), std::sin(a));
    }
    net.exchange(s, team, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<std::size_t> got, want;
      for (const auto& h : net.heard(i))
        if (h.linked == t) got.push_back(h.from);
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && (s.position[j] - s.position[i]).squaredNorm() <= 4.0) want.push_back(j);
      ASSERT_EQ(got, want) << "robot " << i << " at step " << t;
      links += got.size();
    }
  }
  EXPECT_GT(links, 100000u);  // the graph is not trivially empty
}

// The leader's state relayed hop by hop (docs/sensing.md): a message sent at step tau
// carries the sender's state then and what the sender knew of the leader before that
// step's messages. So on the chain L - a - b - c with delay d, a robot h hops from the
// leader holds, at step t, the leader's state of step t - (h d + h - 1): a t - d, b
// t - 1 - 2d, c t - 2 - 3d. The control is the chain itself: each hop adds d + 1 steps,
// so a relay that passed on the sender's knowledge one step late or early, or a delay
// counted once per path instead of per hop, gives another age at some hop.
TEST(Network, ARelayedLeaderStateAgesByDelayPlusOneStepPerHop) {
  for (int d : {0, 1, 3}) {
    const World w = world(
        "time: {dt: 0.01, duration: 10}\ncontroller: {type: leader_follower}\n"
        "formation: {shape: column, spacing: 2}\ngoal: {position: [20, 0]}\n"
        "robots:\n  - {name: L, position: [0, 0], leader: true}\n  - {name: a, position: [-2, 0]}\n"
        "  - {name: b, position: [-4, 0]}\n  - {name: c, position: [-6, 0]}\n"
        "communication: {edges: [[L, a], [a, b], [b, c]], delay: " + std::to_string(d) + "}\n");
    formation::detail::Network net(w, true);
    const formation::Team team = formation::Team::whole(4, 0);
    State s = State::initial(w);
    for (std::int64_t t = 0; t < 40; ++t) {
      s.step = t;
      s.position[0] = Vec2(0.01 * static_cast<double>(t), 0);  // the leader's state tells its step
      net.exchange(s, team, 0.0);
      for (std::size_t hop = 1; hop <= 3; ++hop) {
        const auto& info = net.leader_info(hop);
        const std::int64_t age = static_cast<std::int64_t>(hop) * (d + 1) - 1;
        if (t < age) {
          // Before any message could come this far: the leader's initial state, from before step 0.
          EXPECT_LT(info.stamp, 0) << "d " << d << " hop " << hop << " step " << t;
          EXPECT_EQ(info.p, Vec2(0, 0));
          continue;
        }
        EXPECT_EQ(info.stamp, t - age) << "d " << d << " hop " << hop << " step " << t;
        EXPECT_EQ(info.p, Vec2(0.01 * static_cast<double>(t - age), 0)) << "d " << d << " hop " << hop << " step " << t;
      }
    }
  }
}
