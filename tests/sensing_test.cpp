// Sensing (src/control/sensing.hpp): the range as an exact cut, delay as an exact shift,
// errors from the seed on any thread count, the shape error against the error's size,
// sensor events, and the loader's checks.
#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "control/sensing.hpp"
#include "parallel.hpp"

#include "test_files.hpp"

#include <algorithm>
#include <cmath>

using formation::State;
using formation::Vec2;
using formation::World;
using formation::test::error_of;
using testing::HasSubstr;

namespace {

World world(const std::string& yaml) { return formation::load_world_string(yaml, "w.yaml"); }

std::vector<Vec2> commands(const World& w) {
  std::vector<Vec2> u;
  formation::make_controller(w)->compute(State::initial(w), u);
  return u;
}

std::vector<State> states_of(const World& w) {
  std::vector<State> out;
  formation::FunctionRecorder rec([&](const formation::StepView& v) { out.push_back(v.state); });
  formation::RunOptions o;
  o.recorders = {&rec};
  formation::run_world(w, o);
  return out;
}

// apf, the leader alone near a rock at clearance `gap` (robot radius 0.5, rock radius 1).
std::string near_rock(double gap, const std::string& sensing) {
  const double x = 1.5 + gap;
  return "controller: {type: apf, obstacle_range: 2}\ngoal: {position: [0, 30]}\nrobots:\n"
         "  - {name: L, position: [0, 0], leader: true}\nobstacles:\n  - {name: rock, position: [" + std::to_string(x) +
         ", 0], radius: 1}\n" + sensing;
}

}  // namespace

TEST(Sensing, ABodyJustBeyondRangeHasNoEffectAndJustInsideTheExactForce) {
  const std::string range = "sensing: {range: 1.0}\n";
  // Inside (0.99 m): the same force as sensing everything; beyond (1.01 m): as without the rock.
  EXPECT_EQ(commands(world(near_rock(0.99, range)))[0], commands(world(near_rock(0.99, "")))[0]);
  const World beyond = world(near_rock(1.01, range));
  const Vec2 u = commands(beyond)[0];
  EXPECT_NE(u, commands(world(near_rock(1.01, "")))[0]);  // the rock does push at 1.01 m when sensed
  World alone = beyond;
  alone.obstacles.clear();
  EXPECT_EQ(u, commands(alone)[0]);
  // Robots too: apf's attraction and repulsion only from robots within range.
  const std::string pair = "controller: {type: apf}\ngoal: {position: [0, 30]}\nrobots:\n"
                           "  - {name: L, position: [0, 0], leader: true}\n  - {name: f, position: [2.5, 0]}\n";
  const auto in = commands(world(pair + "sensing: {range: 1.6}\n")), ideal = commands(world(pair));
  EXPECT_EQ(in[0], ideal[0]);  // clearance 1.5 <= 1.6
  const auto out = commands(world(pair + "sensing: {range: 1.4}\n"));
  World lone = world("controller: {type: apf}\ngoal: {position: [0, 30]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n");
  EXPECT_EQ(out[0], commands(lone)[0]);
}

TEST(Sensing, DelayShiftsTheReactionExactly) {
  // L drives past B and senses nothing of it (range 0.001 m); B starts at rest far from L,
  // feels only L's repulsion (no attraction), and senses L k steps late. Then B's motion
  // with delay k is its undelayed motion k steps later, bit for bit.
  auto run = [](int k) {
    return states_of(world(
        "time: {dt: 0.01, duration: 12}\ncontroller: {type: apf, robot_attraction: 0, goal_gain: 0.3}\n"
        "goal: {position: [20, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true, sensing: {range: 0.001}}\n"
        "  - {name: B, position: [10, 1.6], sensing: {delay: " + std::to_string(k) + "}}\n"));
  };
  const int k = 30;
  const auto now = run(0), late = run(k);
  for (std::size_t t = 0; t + k < now.size(); t += 3) {
    ASSERT_EQ(late[t + k].position[1], now[t].position[1]) << "step " << t;
    ASSERT_EQ(late[t].position[0], now[t].position[0]) << "step " << t;
  }
  // B did move (L repelled it), so the comparison had something to compare.
  EXPECT_GT((now.back().position[1] - Vec2(10, 1.6)).norm(), 0.1);
  bool differs = false;
  for (std::size_t t = 0; t < now.size(); ++t) differs = differs || late[t].position[1] != now[t].position[1];
  EXPECT_TRUE(differs);
}

TEST(Sensing, ErrorsComeFromTheSeedAndNotTheThreadCount) {
  auto last = [](int seed, int threads) {
    const int before = formation::detail::threads();
    formation::detail::set_threads(threads);
    const auto s = states_of(world(
        "seed: " + std::to_string(seed) +
        "\ntime: {dt: 0.01, duration: 0.2}\ncontroller: {type: leader_follower}\nformation: {shape: wedge, spacing: 1.5}\n"
        "goal: {position: [200, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
        "  - {generate: grid, origin: [-80, -40], rows: 50, cols: 42, spacing: 1.3}\n"
        "sensing: {range: 3, noise: {position: 0.1, velocity: 0.1}}\n"));
    formation::detail::set_threads(before);
    return s.back().position;
  };
  const auto a = last(1, 1);
  EXPECT_EQ(a, last(1, 2));
  EXPECT_NE(a, last(2, 1));
}

namespace gauss {

// Kolmogorov-Smirnov distance of the samples z to the standard normal.
double ks_distance(std::vector<double> z) {
  std::sort(z.begin(), z.end());
  const double n = static_cast<double>(z.size());
  double d = 0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double phi = 0.5 * std::erfc(-z[k] / std::sqrt(2.0));
    d = std::max({d, (k + 1) / n - phi, phi - k / n});
  }
  return d;
}

double mean(const std::vector<double>& z) {
  double m = 0;
  for (double x : z) m += x;
  return m / z.size();
}

double covariance(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = mean(a), mb = mean(b);
  double c = 0;
  for (std::size_t k = 0; k < a.size(); ++k) c += (a[k] - ma) * (b[k] - mb);
  return c / a.size();
}

}  // namespace gauss

// Each sensed position and velocity is off by a Gaussian of the stated sigma per axis:
// four observers sense one still body for 20,000 steps, and each error over its sigma
// has mean 0 and variance 1 within four standard errors, no correlation between axes
// or between position and velocity, and a Kolmogorov-Smirnov distance to the standard
// normal below its 1 % critical value. The same test rejects a sigma 5 % off.
TEST(Sensing, ErrorsAreGaussianWithTheStatedSigmas) {
  const World w = world(
      "controller: {type: apf}\ngoal: {position: [50, 0]}\nrobots:\n"
      "  - {name: B, position: [0, 0], leader: true}\n  - {name: a, position: [2, 0]}\n"
      "  - {name: b, position: [0, 2]}\n  - {name: c, position: [-2, 0]}\n  - {name: d, position: [0, -2]}\n"
      "sensing: {range: 5, noise: {position: 0.2, velocity: 0.1}}\n");
  formation::detail::Sensing sensing(w);
  State s = State::initial(w);
  std::vector<double> px, py, vx, vy;
  for (std::int64_t step = 0; step < 20000; ++step) {
    s.step = step;
    sensing.update(s);
    for (std::size_t i = 1; i <= 4; ++i) {
      Vec2 p, v;
      ASSERT_TRUE(sensing.sense(i, 0, p, v));
      px.push_back(p.x() / 0.2);
      py.push_back(p.y() / 0.2);
      vx.push_back(v.x() / 0.1);
      vy.push_back(v.y() / 0.1);
    }
  }
  const double n = static_cast<double>(px.size());
  for (const auto* z : {&px, &py, &vx, &vy}) {
    EXPECT_LT(std::fabs(gauss::mean(*z)), 4 / std::sqrt(n));
    EXPECT_LT(std::fabs(gauss::covariance(*z, *z) - 1), 4 * std::sqrt(2 / n));
    EXPECT_LT(gauss::ks_distance(*z), 1.628 / std::sqrt(n));
  }
  EXPECT_LT(std::fabs(gauss::covariance(px, py)), 4 / std::sqrt(n));
  EXPECT_LT(std::fabs(gauss::covariance(px, vx)), 4 / std::sqrt(n));
  EXPECT_LT(std::fabs(gauss::covariance(vx, vy)), 4 / std::sqrt(n));
  // The negative control: the same samples as if sigma were 5 % larger.
  std::vector<double> off = px;
  for (double& x : off) x /= 1.05;
  EXPECT_GT(gauss::ks_distance(off), 1.628 / std::sqrt(n));
  EXPECT_GT(std::fabs(gauss::covariance(off, off) - 1), 4 * std::sqrt(2 / n));
}

// The sensed scans skip a body whose true position lies farther than a term's reach by
// more than Sensing::kSigmas sigma, so no error may be longer: the longest draw (the
// smallest first uniform, at every angle) stays within it, and is longer than 6.76 sigma,
// so a gate of 6 sigma (as it once was) would miss bodies that do come within reach.
TEST(Sensing, NoErrorIsLongerThanTheScansLookFor) {
  using formation::detail::KeyedGauss;
  using formation::detail::Sensing;
  double longest = 0;
  for (std::uint64_t high = 0; high < 4; ++high)
    for (std::uint64_t low = 0; low < 4096; ++low) {
      const std::uint64_t z = (high << 32) | (low * 1048573ull % 0x100000000ull);
      longest = std::max(longest, KeyedGauss::from_bits(z).norm());
    }
  EXPECT_LE(longest, Sensing::kSigmas);
  EXPECT_GT(longest, 6.76);
  EXPECT_NEAR(longest, std::sqrt(-2.0 * std::log(0x1.0p-33)), 1e-12);
}

TEST(Sensing, TheShapeErrorGrowsWithTheError) {
  double previous = -1;
  for (const char* level : {"low", "mid", "high"}) {
    const auto s =
        formation::run_world(formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/sensing/noise_" + level + ".yaml"));
    EXPECT_GT(s.formation->shape_error_mean, previous) << level;
    previous = s.formation->shape_error_mean;
  }
}

TEST(Sensing, SensorEventBlindsARobot) {
  // The leader drives at a rock on its way; sensing it, it is pushed round without contact.
  const std::string y = "time: {dt: 0.01, duration: 12}\ncontroller: {type: apf, goal_gain: 0.2, obstacle_repulsion: 3}\n"
                        "goal: {position: [20, 0.3]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
                        "obstacles:\n  - {name: rock, position: [10, 0], radius: 1}\n";
  EXPECT_EQ(formation::run_world(world(y)).contacts_robot_obstacle, 0);
  const auto blind = formation::run_world(world(y + "events: [{at: 1, sensor: {robot: L, range: 0.001}}]\n"));
  EXPECT_GE(blind.contacts_robot_obstacle, 1);
  ASSERT_EQ(blind.events.size(), 1u);
  EXPECT_EQ(blind.events[0].detail, "range=0.001 noise_position=0 noise_velocity=0");
}

TEST(Sensing, LoaderChecksEveryKeyAtItsLine) {
  const std::string base = "goal: {position: [10, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n";
  EXPECT_THAT(error_of(base + "sensing: {range: 0}\n"), HasSubstr("w.yaml:4:18: error: sensing.range must be > 0 m"));
  EXPECT_THAT(error_of(base + "sensing: {noise: {position: -1}}\n"), HasSubstr("sensing.noise.position must be from 0 to 1000"));
  EXPECT_THAT(error_of(base + "sensing: {delay: 10001}\n"), HasSubstr("sensing.delay must be from 0 to 10000 steps"));
  EXPECT_THAT(error_of(base + "sensing: {noise: {acceleration: 1}}\n"), HasSubstr("unknown key 'acceleration'"));
  EXPECT_THAT(error_of("goal: {position: [10, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true, sensing: {range: -3}}\n"),
              HasSubstr("w.yaml:3:64: error: robots: 'L': sensing.range must be > 0 m"));
  EXPECT_THAT(error_of(base + "events: [{at: 1, sensor: {robot: L}}]\n"), HasSubstr("changes nothing"));
  EXPECT_THAT(error_of(base + "events: [{at: 1, sensor: {range: 2}}]\n"), HasSubstr("needs 'robot: NAME'"));
  EXPECT_THAT(error_of(base + "events: [{at: 1, sensor: {robot: L, delay: 2}}]\n"), HasSubstr("unknown key 'delay'"));
  EXPECT_THAT(error_of(base + "events: [{at: 1, sensor: {robot: X, range: 2}}]\n"), HasSubstr("no robot is named 'X'"));
  EXPECT_EQ(error_of(base + "sensing: {range: 5, noise: {position: 0.1, velocity: 0.2}, delay: 3}\n"), "(no error)");
}
