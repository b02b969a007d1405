// Controller and step costs on worlds/crowd.yaml rescaled to N robots at the same
// density. Build with -DFORMATION_BUILD_BENCHMARKS=ON; see docs/performance.md.
#include "median.hpp"
#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/simulation.hpp>
#include <formation/sweep.hpp>
#include <formation/world_loader.hpp>

#include "box2d_bodies.hpp"
#include "control/network.hpp"

#include <benchmark/benchmark.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <tuple>
#include <memory>

namespace {

// The crowd scene with N robots: the region grows with sqrt(N) so density stays fixed,
// obstacles scale with N, and the attraction gain with 1/N so each robot's pull is the same.
// Another strategy keeps the formation the robots start in: each robot's slot is its
// starting offset from the leader (shape: offsets, orientation 0), and consensus and
// distance hear neighbours within a 3 m comm_range, so they use the grid.
std::string crowd_yaml(int n) {
  YAML::Node w = YAML::LoadFile(std::string(FORMATION_WORLDS_DIR) + "/crowd.yaml");
  const double scale = std::sqrt(n / 1000.0);
  auto region = [&](YAML::Node g) {
    g["region"]["min"] = std::vector<double>{4, 0};
    g["region"]["max"] = std::vector<double>{4 + 64 * scale, 64 * scale};
  };
  w["robots"][1]["count"] = n - 1;
  region(w["robots"][1]);
  w["obstacles"][0]["count"] = std::max(1, n / 10);
  region(w["obstacles"][0]);
  w["robots"][0]["position"] = std::vector<double>{2, 32 * scale};
  w["goal"]["position"] = std::vector<double>{8 + 64 * scale, 32 * scale};
  w["arena"]["max"] = std::vector<double>{10 + 64 * scale, 64 * scale};
  w["controller"]["robot_attraction"] = 0.01 / n;
  YAML::Emitter out;
  out << w;
  return out.c_str();
}

formation::World crowd(int n, const std::string& type = "apf", const std::string& extra = "") {
  YAML::Node w = YAML::Load(crowd_yaml(n));
  if (type != "apf") {
    YAML::Emitter plain;
    plain << w;
    const formation::World placed = formation::load_world_string(plain.c_str(), "crowd");
    w["controller"].remove("robot_attraction");
    w["controller"]["type"] = type;
    w["formation"]["shape"] = "offsets";
    w["formation"]["orientation"] = 0;
    const formation::Vec2 lead = placed.robots[placed.leader].position;
    for (std::size_t i = 0; i < placed.robots.size(); ++i)
      if (i != placed.leader) {
        const formation::Vec2 d = placed.robots[i].position - lead;
        w["formation"]["offsets"][placed.robots[i].name] = std::vector<double>{d.x(), d.y()};
      }
    if (type == "consensus" || type == "distance") w["controller"]["comm_range"] = 3.0;
    if (type == "behavior")
      for (const char* k : {"alpha", "beta", "sigma", "damping", "goal_gain", "robot_repulsion", "obstacle_repulsion",
                            "obstacle_force"})
        w["controller"].remove(k);
  }
  YAML::Emitter out;
  out << w;
  if (!extra.empty() && w["controller"]["comm_range"]) {
    w["controller"].remove("comm_range");  // the communication block gives the graph instead
    YAML::Emitter again;
    again << w;
    return formation::load_world_string(std::string(again.c_str()) + "\n" + extra, "crowd-" + type + "-" + std::to_string(n));
  }
  return formation::load_world_string(std::string(out.c_str()) + "\n" + extra, "crowd-" + type + "-" + std::to_string(n));
}

// Imperfect sensing and communication (issue 8's benchmark): a 3 m sensing range with
// errors of 5 cm and 5 cm/s, and messages over a 3 m range with 30 % Bernoulli loss.
const char* kImperfect =
    "sensing: {range: 3, noise: {position: 0.05, velocity: 0.05}}\ncommunication: {range: 3, loss: 0.3}\n";

// The scene after 100 steps of the full simulation, so robots are moving and
// repulsion is active: returned as a world whose initial state is that state.
const formation::World& scene(int n, const std::string& type = "apf", const std::string& extra = "") {
  static std::map<std::tuple<int, std::string, std::string>, std::unique_ptr<formation::World>> cache;
  auto& slot = cache[{n, type, extra}];
  if (!slot) {
    formation::World w = crowd(n, type, extra);
    formation::Simulation sim(w);
    const auto c = formation::make_controller(w);
    std::vector<formation::Vec2> u;
    for (int k = 0; k < 100; ++k) {
      c->compute(sim.state(), u);
      sim.step(u);
    }
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      w.robots[i].position = sim.state().position[i];
      w.robots[i].velocity = sim.state().velocity[i];
    }
    slot = std::make_unique<formation::World>(w);
  }
  return *slot;
}

void per_robot(benchmark::State& st, int n) {
  st.counters["robots"] = n;
  st.counters["ns_per_robot"] =
      benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// One strategy's controller on its scene (the apf scene for apf): the commands of one
// step. Stateful strategies advance their heading or body each iteration, as in a run.
void controller_cost(benchmark::State& st, const std::string& type, const std::string& extra = "") {
  const int n = static_cast<int>(st.range(0));
  const formation::World& w = scene(n, type, extra);
  formation::State s = formation::State::initial(w);
  const auto c = formation::make_controller(w);
  std::vector<formation::Vec2> u;
  for (auto _ : st) {
    c->compute(s, u);
    s.step += 1;  // messages and sensing keep a history keyed by step
    benchmark::DoNotOptimize(u.data());
  }
  per_robot(st, n);
}

const char* kSensedOnly = "sensing: {range: 3, noise: {position: 0.05, velocity: 0.05}}\n";
const char* kLossyOnly = "communication: {range: 3, loss: 0.3}\n";

// The same controllers with imperfect sensing and communication on.
void BM_ConsensusSensed(benchmark::State& st) { controller_cost(st, "consensus", kSensedOnly); }
void BM_ConsensusLossy(benchmark::State& st) { controller_cost(st, "consensus", kLossyOnly); }
void BM_ApfSensed(benchmark::State& st) { controller_cost(st, "apf", kImperfect); }
void BM_ConsensusSensedLossy(benchmark::State& st) { controller_cost(st, "consensus", kImperfect); }
void BM_LeaderFollowerSensedLossy(benchmark::State& st) { controller_cost(st, "leader_follower", kImperfect); }

// The message exchange alone (3 m range, 30 % loss): who hears whom, the draws, the inboxes.
void BM_Exchange(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const formation::World& w = scene(n, "consensus", kLossyOnly);
  formation::detail::Network net(w, false);
  const formation::Team team = formation::Team::whole(w.robots.size(), w.leader);
  formation::State s = formation::State::initial(w);
  for (auto _ : st) {
    net.exchange(s, team, 0.0);
    s.step += 1;
  }
  per_robot(st, n);
}

// lambda2 and the components of the 3 m communication graph, as on a recorded step.
void BM_NetworkStats(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const formation::World& w = scene(n, "consensus", kImperfect);
  const formation::State s = formation::State::initial(w);
  const auto c = formation::make_controller(w);
  for (auto _ : st) benchmark::DoNotOptimize(c->network_stats(s));
  per_robot(st, n);
}

void BM_Controller(benchmark::State& st) { controller_cost(st, "apf"); }
void BM_LeaderFollower(benchmark::State& st) { controller_cost(st, "leader_follower"); }
void BM_VirtualStructure(benchmark::State& st) { controller_cost(st, "virtual_structure"); }
void BM_Consensus(benchmark::State& st) { controller_cost(st, "consensus"); }
void BM_Distance(benchmark::State& st) { controller_cost(st, "distance"); }
void BM_Behavior(benchmark::State& st) { controller_cost(st, "behavior"); }

// The exact clearances every run measures each step.
void BM_Clearances(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const formation::World& w = scene(n);
  const formation::State s = formation::State::initial(w);
  formation::ClearanceMeter meter(w);
  for (auto _ : st) benchmark::DoNotOptimize(meter.measure(s));
  per_robot(st, n);
}

void BM_ControllerNaive(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const formation::World& w = scene(n);
  const formation::State s = formation::State::initial(w);
  std::vector<formation::Vec2> u;
  for (auto _ : st) {
    formation::compute_controls_naive(w, s, u);
    benchmark::DoNotOptimize(u.data());
  }
  per_robot(st, n);
}

// b2World::Step alone on the same bodies, moving at the scene's velocities.
void BM_BareBox2DStep(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const formation::World& w = scene(n);
  b2World b2(b2Vec2(0, 0));
  formation::detail::configure(b2);
  formation::detail::add_bodies(b2, w);
  const auto dt = static_cast<float>(w.time.dt);
  for (auto _ : st) b2.Step(dt, 8, 3);
  per_robot(st, n);
}

// The adapter alone: forces m*u (fixed u from the scene's first state), Box2D step,
// contact recording, state read-back.
void BM_SimulationStep(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const formation::World& w = scene(n);
  formation::Simulation sim(w);
  std::vector<formation::Vec2> u;
  formation::make_controller(w)->compute(sim.state(), u);
  for (auto _ : st) sim.step(u);
  per_robot(st, n);
}

// What formation run does each step: controller, clearances, forces, Box2D step,
// contact recording, state read-back.
void full_step(benchmark::State& st, const formation::World& w, int n) {
  formation::Simulation sim(w);
  const auto c = formation::make_controller(w);
  formation::ClearanceMeter meter(w);
  std::vector<formation::Vec2> u;
  for (auto _ : st) {
    c->compute(sim.state(), u);
    benchmark::DoNotOptimize(meter.measure(sim.state()));
    sim.step(u);
  }
  per_robot(st, n);
}

void BM_FullStep(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  full_step(st, scene(n), n);
}

// consensus over a 3 m graph with 30 % loss, sensing within 3 m with errors: the
// whole step, as BM_FullStep (its target: 0.6x BM_BareBox2DStep at N = 10,000).
void BM_FullStepSensedLossy(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  full_step(st, scene(n, "consensus", kImperfect), n);
}

// formation::run_world itself on the scene, 200 steps an iteration, no outputs: the
// controller, then Box2D's step with the clearances, metrics and recorders beside it on
// the second thread, as `formation run` does. Per step (us_per_step), against
// BM_BareBox2DStep of the same run.
constexpr int kRunSteps = 200;

// The scene as a run of kRunSteps steps that does not stop at the goal.
formation::World run_of(const formation::World& scene_world) {
  formation::World w = scene_world;
  w.time.steps = kRunSteps;
  w.time.duration = kRunSteps * w.time.dt;
  w.time.stop_at_goal = false;
  return w;
}

void run_steps(benchmark::State& st, const formation::World& scene_world) {
  constexpr int kSteps = kRunSteps;
  const formation::World w = run_of(scene_world);
  for (auto _ : st) benchmark::DoNotOptimize(formation::run_world(w));
  st.counters["us_per_step"] =
      benchmark::Counter(kSteps * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_RunSteps(benchmark::State& st) { run_steps(st, scene(static_cast<int>(st.range(0)))); }

// The same for consensus with imperfect sensing and lossy messages (issue 8's target:
// 0.6x BM_BareBox2DStep at N = 10,000).
void BM_RunStepsSensedLossy(benchmark::State& st) {
  run_steps(st, scene(static_cast<int>(st.range(0)), "consensus", kImperfect));
}

using formation::bench::median;

// A controller that replays the commands another run recorded (by step), computing
// nothing, and one that records what the world's own controller commands.
class Replay final : public formation::Controller {
 public:
  Replay(const formation::World& w, const std::vector<std::vector<formation::Vec2>>& u) : Controller(w), u_(u) {}

 protected:
  void commands(const formation::State& s, std::vector<formation::Vec2>& u) override {
    u = u_[static_cast<std::size_t>(s.step)];
  }

 private:
  const std::vector<std::vector<formation::Vec2>>& u_;
};

class Recorder final : public formation::Controller {
 public:
  Recorder(const formation::World& w, std::vector<std::vector<formation::Vec2>>& u)
      : Controller(w), inner_(formation::make_controller(w)), u_(u) {}

 protected:
  void commands(const formation::State& s, std::vector<formation::Vec2>& u) override {
    inner_->compute(s, u);
    u_.push_back(u);
  }

 private:
  std::unique_ptr<formation::Controller> inner_;
  std::vector<std::vector<formation::Vec2>>& u_;
};

// The run against bare Box2D, paired in time: each iteration builds a b2World of the
// scene's bodies (untimed, as BM_BareBox2DStep does once), times its first 100 steps,
// run_world for 200 steps (as run_steps), then that world's next 100 steps, so a slow
// spell of this shared machine falls on both sides of the ratio alike and both sides
// start from the scene's state. Reports the median over iterations of bare / run per
// step (ratio; 1 = as fast as bare Box2D) and the medians of each side. The bare side
// moves the scene's bodies at their velocities with no forces, so it is the bare step
// of *this* scene's motion: the consensus scene's is cheaper than apf's (slower, fewer
// contacts).
//
// With `ceiling`, also what any controller could reach at best: the commands of one
// run, recorded before the iterations, replayed right after each timed run by a
// controller that computes nothing, so the same forces give Box2D the same motion
// (checked by every path length and the control effort) and run_world does all it
// does but think. The replay drops the sensing and communication blocks: it neither
// senses nor hears. Reports the median of bare / replay (ceiling) and the replay's time
// per step.
void paired_with_bare(benchmark::State& st, const formation::World& scene_world, bool ceiling) {
  constexpr int kSteps = kRunSteps;
  const formation::World w = run_of(scene_world);
  formation::World bodies_only = w;
  bodies_only.sensing.assign(w.robots.size(), formation::SensingSpec{});
  bodies_only.communication = formation::CommunicationSpec{};
  std::vector<std::vector<formation::Vec2>> recorded;
  formation::RunOptions replay;
  replay.controller = [&](const formation::World& at) { return std::make_unique<Replay>(at, recorded); };
  if (ceiling) {
    formation::RunOptions record;
    record.controller = [&](const formation::World& at) { return std::make_unique<Recorder>(at, recorded); };
    const formation::Summary a = formation::run_world(w, record);
    const formation::Summary b = formation::run_world(bodies_only, replay);
    if (a.path_length != b.path_length || a.control_effort != b.control_effort) {
      st.SkipWithError("the replay did not move the bodies as the run did");
      return;
    }
  }
  const auto dt = static_cast<float>(w.time.dt);
  using clock = std::chrono::steady_clock;
  auto seconds = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  std::vector<double> ratio, best, bare_us, run_us, replay_us;
  for (auto _ : st) {
    st.PauseTiming();
    auto b2 = std::make_unique<b2World>(b2Vec2(0, 0));
    formation::detail::configure(*b2);
    formation::detail::add_bodies(*b2, scene_world);
    st.ResumeTiming();
    auto bare = [&] {
      const auto t = clock::now();
      for (int k = 0; k < kSteps / 2; ++k) b2->Step(dt, 8, 3);
      return seconds(t);
    };
    double t_bare = bare();
    auto t = clock::now();
    benchmark::DoNotOptimize(formation::run_world(w));
    const double t_run = seconds(t);
    double t_replay = 0;
    if (ceiling) {
      t = clock::now();
      benchmark::DoNotOptimize(formation::run_world(bodies_only, replay));
      t_replay = seconds(t);
    }
    t_bare += bare();
    ratio.push_back(t_bare / t_run);
    bare_us.push_back(t_bare / kSteps * 1e6);
    run_us.push_back(t_run / kSteps * 1e6);
    if (ceiling) {
      best.push_back(t_bare / t_replay);
      replay_us.push_back(t_replay / kSteps * 1e6);
    }
  }
  st.counters["ratio"] = median(ratio);
  st.counters["bare_us_per_step"] = median(bare_us);
  st.counters["run_us_per_step"] = median(run_us);
  if (ceiling) {
    st.counters["ceiling"] = median(best);
    st.counters["replay_us_per_step"] = median(replay_us);
  }
}

void BM_RunVsBare(benchmark::State& st) { paired_with_bare(st, scene(static_cast<int>(st.range(0))), false); }
void BM_RunVsBareSensedLossy(benchmark::State& st) {
  paired_with_bare(st, scene(static_cast<int>(st.range(0)), "consensus", kImperfect), false);
}
void BM_RunCeiling(benchmark::State& st) { paired_with_bare(st, scene(static_cast<int>(st.range(0))), true); }
void BM_RunCeilingSensedLossy(benchmark::State& st) {
  paired_with_bare(st, scene(static_cast<int>(st.range(0)), "consensus", kImperfect), true);
}

// summary.json for N robots (its path lengths are an object keyed by robot name).
void BM_SummaryJson(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  formation::Summary s;
  for (int i = 0; i < n; ++i) s.path_length.emplace_back("robot" + std::to_string(i), i * 0.5);
  for (auto _ : st) benchmark::DoNotOptimize(formation::summary_json(s));
  per_robot(st, n);
}

// Sweeps (issue 9): 40 runs of worlds/sweeps/random_field.yaml cut to 10 s (1,000 steps
// of the paper's 4 robots among 12 obstacles), 4 beta values x 10 trials, into a fresh
// folder each iteration, on -j 1 or 2 threads. Against BM_SweepRunAlone (one such run,
// loaded from the same text and run), it gives the per-run overhead of the sweep.
std::string sweep_dir() {
  static const std::string dir = [] {
    std::string t = (std::filesystem::temp_directory_path() / "formation_sweep_bench_XXXXXX").string();
    return std::string(::mkdtemp(t.data()));
  }();
  return dir;
}

const formation::Sweep& bench_sweep() {
  static const formation::Sweep s = [] {
    const std::string path = sweep_dir() + "/bench_sweep.yaml";
    std::ofstream(path) << "base: " << FORMATION_WORLDS_DIR << "/sweeps/random_field.yaml\nvary:\n"
                        << "  controller.beta: [0.5, 1, 2, 4]\n  time.duration: [10]\n  time.stop_at_goal: [false]\n"
                        << "trials: 10\n";
    return formation::load_sweep_file(path);
  }();
  return s;
}

void BM_Sweep(benchmark::State& st) {
  const formation::Sweep& s = bench_sweep();
  formation::SweepOptions o;
  o.out_dir = sweep_dir() + "/out";
  o.jobs = static_cast<int>(st.range(0));
  o.force = true;
  for (auto _ : st) benchmark::DoNotOptimize(formation::run_sweep(s, o));
  st.counters["runs_per_second"] = benchmark::Counter(static_cast<double>(s.runs()), benchmark::Counter::kIsIterationInvariantRate);
  st.counters["s_per_run"] = benchmark::Counter(static_cast<double>(s.runs()),
                                                benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_SweepRunAlone(benchmark::State& st) {
  const formation::Sweep& s = bench_sweep();
  std::ifstream in(s.base);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::int64_t id = 0;
  for (auto _ : st) {
    const formation::World w = formation::load_world_string(text, s.base, {}, s.overrides(id));
    benchmark::DoNotOptimize(formation::run_world(w));
    id = (id + 1) % s.runs();
  }
  st.counters["s_per_run"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Issue 11, item 14: `formation run` itself, a process per iteration, on the apf crowd of
// N robots for 1,000 steps (10 s) from rest, loading and all; with range(1) = 1 it also
// writes --out (20 recorded states). Per step against BM_BareBox2DStep of the same run.
void BM_CommandRun(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const bool out = st.range(1) != 0;
  const std::string dir = sweep_dir();
  const std::string world = dir + "/crowd_" + std::to_string(n) + ".yaml";
  YAML::Node w = YAML::Load(crowd_yaml(n));
  w["time"]["duration"] = 10;
  w.remove("expect");
  YAML::Emitter text;
  text << w;
  std::ofstream(world) << text.c_str() << "\n";
  const std::string cmd = std::string(FORMATION_BINARY) + " run " + world + " -q" +
                          (out ? " --out " + dir + "/command_out --force" : "") + " > /dev/null";
  for (auto _ : st)
    if (std::system(cmd.c_str()) != 0) st.SkipWithError(("failed: " + cmd).c_str());
  st.counters["us_per_step"] =
      benchmark::Counter(1000 * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_CommandRun)->Args({10000, 0})->Args({10000, 1})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_Sweep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SweepRunAlone)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SummaryJson)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BareBox2DStep)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Controller)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Clearances)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_LeaderFollower)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_VirtualStructure)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Consensus)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Distance)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Behavior)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_SimulationStep)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_FullStep)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_ApfSensed)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_ConsensusSensed)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_ConsensusLossy)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_ConsensusSensedLossy)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_LeaderFollowerSensedLossy)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Exchange)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_NetworkStats)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_FullStepSensedLossy)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RunSteps)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RunStepsSensedLossy)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RunVsBare)->Arg(10000)->Iterations(9)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RunVsBareSensedLossy)->Arg(10000)->Iterations(9)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RunCeiling)->Arg(10000)->Iterations(9)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RunCeilingSensedLossy)->Arg(10000)->Iterations(9)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ControllerNaive)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();

BENCHMARK_MAIN();
