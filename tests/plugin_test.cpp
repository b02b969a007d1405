// Controllers registered at run time (plugin.hpp): the schema the loader checks, the
// registration's refusals, the queries a plug-in sees, and runs on the same physics.
#include <formation/plugin.hpp>
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

using namespace formation;
using formation::test::error_of;
using testing::HasSubstr;

namespace {

// Followers head for their slot with gain kp (a proportional pursuit), the leader for the
// goal; `mode: drift` leaves the followers uncontrolled.
class Pursuit final : public CustomController {
 public:
  explicit Pursuit(const World& w) : kp_(w.controller.params.number("kp")), mode_(w.controller.params.text("mode")) {}
  void compute(const ControlView& view, std::vector<Vec2>& u) override {
    const World& w = view.world();
    const State& s = view.state();
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      if (!view.member(i)) continue;
      if (view.leads(i)) u[i] = w.controller.goal_gain * (view.goal() - s.position[i]) - w.controller.damping * s.velocity[i];
      else if (mode_ == "pursue") u[i] = kp_ * (view.reference().slots[i] - s.position[i]) - 2.0 * s.velocity[i];
      u[i] += view.avoidance(i);
    }
  }

 private:
  double kp_;
  std::string mode_;
};

// leader_follower (docs/strategies.md section 2, k_f = 0) through the plug-in API alone.
class OffsetKeeping final : public CustomController {
 public:
  explicit OffsetKeeping(const World&) {}
  void compute(const ControlView& view, std::vector<Vec2>& u) override {
    const World& w = view.world();
    const State& s = view.state();
    const ControllerParams& c = w.controller;
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      if (!view.member(i)) continue;
      Vec2 a = view.leads(i) ? Vec2(c.goal_gain * (view.goal() - s.position[i]) - c.damping * s.velocity[i])
                             : Vec2(1.0 * (view.reference().slots[i] - s.position[i]) +
                                    2.0 * (view.leader_velocity() - s.velocity[i]));
      u[i] = a + view.avoidance(i);
    }
  }
};

// Drives every robot toward the world's origin, through each other: nothing avoids.
class Collide final : public CustomController {
 public:
  explicit Collide(const World&) {}
  void compute(const ControlView& view, std::vector<Vec2>& u) override {
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = Vec2(10, 10) - view.state().position[i];
  }
};

// Commands NaN from step `at` on.
class Broken final : public CustomController {
 public:
  explicit Broken(const World& w) : at_(w.controller.params.integer("at")) {}
  void compute(const ControlView& view, std::vector<Vec2>& u) override {
    if (view.state().step >= at_) u[1] = Vec2(std::nan(""), 0);
  }

 private:
  std::int64_t at_;
};

// Registered once for the whole test program (the registry is process-wide).
void register_test_controllers() {
  static const bool done = [] {
    ControllerPlugin p;
    p.name = "test_pursuit";
    p.help = "followers pursue their slots";
    p.needs_formation = true;
    p.params = {ParamSpec::number("kp", 1.0, 0, 100, "1/s^2", "pursuit gain", true),
                ParamSpec::text("mode", "pursue", {"pursue", "drift"}, "what the followers do"),
                ParamSpec::integer("window", 3, 1, 10, "unused"), ParamSpec::flag("verbose", false, "unused")};
    p.make = [](const World& w) { return std::make_unique<Pursuit>(w); };
    register_controller(p);

    ControllerPlugin o;
    o.name = "test_offsets";
    o.needs_formation = true;
    o.make = [](const World& w) { return std::make_unique<OffsetKeeping>(w); };
    register_controller(o);

    ControllerPlugin c;
    c.name = "test_collide";
    c.shared_keys = false;
    c.make = [](const World& w) { return std::make_unique<Collide>(w); };
    register_controller(c);

    ControllerPlugin b;
    b.name = "test_broken";
    b.params = {ParamSpec::integer("at", 5, 0, 1000000, "step of the first NaN")};
    b.make = [](const World& w) { return std::make_unique<Broken>(w); };
    register_controller(b);
    return true;
  }();
  (void)done;
}

const std::string kTwo =
    "time: {dt: 0.01, duration: 2}\n"
    "goal: {position: [10, 0]}\n"
    "robots:\n"
    "  - {name: leader, position: [0, 0], leader: true}\n"
    "  - {name: f1, position: [0, 3]}\n";


bool registered(const std::string& name) {
  for (const std::string& t : controller_types())
    if (t == name) return true;
  return false;
}

TEST(Plugin, ARegistrationThatThrowsAnythingIsAPluginErrorAndRegistersNothing) {
  const std::string lib = FORMATION_THROWING_PLUGIN;
  for (const char* how : {"int", "runtime"}) {
    ::setenv("FORMATION_TEST_PLUGIN_THROW", how, 1);
    try {
      load_plugin(lib);
      FAIL() << "a registration that throws (" << how << ") loaded";
    } catch (const PluginError& e) {
      EXPECT_THAT(e.what(), HasSubstr("plug-in '" + lib + "': its registration "));
      if (std::string(how) == "runtime") EXPECT_THAT(e.what(), HasSubstr("the second controller's table is missing"));
      else EXPECT_THAT(e.what(), HasSubstr("not a std::exception"));
    }
    EXPECT_FALSE(registered("test_half_first")) << "the first controller stayed registered (" << how << ")";
  }
  // The control: the same library, registering in full, loads both.
  ::unsetenv("FORMATION_TEST_PLUGIN_THROW");
  EXPECT_NO_THROW(load_plugin(lib));
  EXPECT_TRUE(registered("test_half_first"));
  EXPECT_TRUE(registered("test_half_second"));
}

TEST(Plugin, AFactoryOrComputeThatThrowsANonStandardExceptionIsAPluginError) {
  static const bool done = [] {
    class Throws final : public CustomController {
     public:
      void compute(const ControlView&, std::vector<Vec2>&) override { throw 42; }
    };
    ControllerPlugin m;
    m.name = "test_make_throws";
    m.make = [](const World&) -> std::unique_ptr<CustomController> { throw 42; };
    register_controller(m);
    ControllerPlugin c;
    c.name = "test_compute_throws";
    c.make = [](const World&) { return std::make_unique<Throws>(); };
    register_controller(c);
    return true;
  }();
  (void)done;
  try {
    run_world(load_world_string(kTwo + "controller: {type: test_make_throws}\n", "w.yaml"));
    FAIL() << "the run went on";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("controller 'test_make_throws' could not be made: its factory threw an exception "
                                    "that is not a std::exception"));
  }
  try {
    run_world(load_world_string(kTwo + "controller: {type: test_compute_throws}\n", "w.yaml"));
    FAIL() << "the run went on";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("controller 'test_compute_throws' failed at step 0: it threw an exception that is "
                                    "not a std::exception"));
  }
}

}  // namespace

TEST(Plugin, ParametersAreCheckedAgainstTheSchemaAtTheirLine) {
  register_test_controllers();
  const std::string base = kTwo + "formation: {shape: wedge}\ncontroller:\n  type: test_pursuit\n";
  const World w = load_world_string(base + "  kp: 2.5\n  verbose: true\n", "w.yaml");
  EXPECT_EQ(w.controller.type, ControllerType::Plugin);
  EXPECT_EQ(controller_name(w.controller), "test_pursuit");
  EXPECT_DOUBLE_EQ(w.controller.params.number("kp"), 2.5);
  EXPECT_EQ(w.controller.params.text("mode"), "pursue");  // the default
  EXPECT_EQ(w.controller.params.integer("window"), 3);
  EXPECT_TRUE(w.controller.params.flag("verbose"));
  EXPECT_THROW(w.controller.params.number("mode"), std::out_of_range);
  EXPECT_THROW(w.controller.params.number("nope"), std::out_of_range);

  EXPECT_THAT(error_of(base + "  kp: 0\n"), HasSubstr("w.yaml:9:7: error: controller.kp must be > 0 1/s^2, got 0"));
  EXPECT_THAT(error_of(base + "  kp: 101\n"), HasSubstr("w.yaml:9:7: error: controller.kp must be <= 100 1/s^2, got 101"));
  EXPECT_THAT(error_of(base + "  kp: fast\n"), HasSubstr("w.yaml:9:7: error: controller.kp must be a number, got 'fast'"));
  EXPECT_THAT(error_of(base + "  window: 2.5\n"), HasSubstr("w.yaml:9:11: error: controller.window must be a whole number"));
  EXPECT_THAT(error_of(base + "  window: 0\n"), HasSubstr("w.yaml:9:11: error: controller.window must be >= 1, got 0"));
  EXPECT_THAT(error_of(base + "  verbose: 1\n"), HasSubstr("w.yaml:9:12: error: controller.verbose must be true or false"));
  EXPECT_THAT(error_of(base + "  mode: run\n"),
              HasSubstr("w.yaml:9:9: error: controller.mode must be one of 'pursue', 'drift', got 'run'"));
  // A misspelt key names the plug-in's own keys among the allowed ones.
  EXPECT_THAT(error_of(base + "  kpp: 1\n"), HasSubstr("w.yaml:9:3: error: unknown key 'kpp' in controller"));
  // Another type's key, at its line, naming the plug-in.
  EXPECT_THAT(error_of(base + "  formation_gain: 1\n"),
              HasSubstr("w.yaml:9:3: error: controller.formation_gain is not used by controller type 'test_pursuit'"));
  // Its keys belong to it alone.
  EXPECT_THAT(error_of(kTwo + "controller: {type: apf, kp: 1}\n"), HasSubstr("w.yaml:6:25: error: unknown key 'kp'"));
  // needs_formation.
  EXPECT_THAT(error_of(kTwo + "controller: {type: test_pursuit}\n"),
              HasSubstr("controller type 'test_pursuit' needs a 'formation' block"));
  // shared_keys = false: the shared keys are refused.
  EXPECT_THAT(error_of(kTwo + "controller: {type: test_collide, max_speed: 1}\n"),
              HasSubstr("controller.max_speed is not used by controller type 'test_collide' (its keys: type)"));
  // --set reaches a plug-in's key like any other.
  EXPECT_THAT(error_of(base, {{"controller.kp", "-1"}}), HasSubstr("--set controller.kp=-1:1:15: error: controller.kp must be > 0"));
}

TEST(Plugin, RegistrationRefusesWhatTheLoaderCouldNotServe) {
  register_test_controllers();
  auto make = [](const World& w) -> std::unique_ptr<CustomController> { return std::make_unique<Collide>(w); };
  auto refused = [&](ControllerPlugin p) -> std::string {
    if (!p.make) p.make = make;
    try {
      register_controller(p);
    } catch (const PluginError& e) {
      return e.what();
    }
    return "registered";
  };
  ControllerPlugin p;
  p.name = "Bad-Name";
  EXPECT_THAT(refused(p), HasSubstr("lower case letters"));
  p.name = "apf";
  EXPECT_THAT(refused(p), HasSubstr("a built-in controller has that name"));
  p.name = "test_pursuit";
  EXPECT_THAT(refused(p), HasSubstr("is registered already"));
  p.name = "test_refused";
  p.params = {ParamSpec::number("beta", 1, 0, 2, "", "")};
  EXPECT_THAT(refused(p), HasSubstr("'beta' is a built-in controller key"));
  p.params = {ParamSpec::integer("noise_every", 1, 1, 2, "")};  // one strategy's own key (behavior)
  EXPECT_THAT(refused(p), HasSubstr("'noise_every' is a built-in controller key"));
  p.params = {ParamSpec::number("k", 5, 0, 2, "", "")};
  EXPECT_THAT(refused(p), HasSubstr("its default is outside its own range"));
  p.params = {ParamSpec::number("k", 0, 0, 2, "", "", true)};
  EXPECT_THAT(refused(p), HasSubstr("its default is outside its own range"));
  p.params = {ParamSpec::text("k", "c", {"a", "b"}, "")};
  EXPECT_THAT(refused(p), HasSubstr("its default is not one of its choices"));
  p.params = {ParamSpec::flag("k", true, ""), ParamSpec::flag("k", false, "")};
  EXPECT_THAT(refused(p), HasSubstr("'k' is declared twice"));
  ParamSpec wrong = ParamSpec::number("k", 1, 0, 2, "", "");
  wrong.fallback = std::string("one");
  p.params = {wrong};
  EXPECT_THAT(refused(p), HasSubstr("the default of a number must be a double"));
  p.params = {};
  p.make = nullptr;
  EXPECT_THROW(register_controller(p), PluginError);
  // None of the refused ones is known.
  EXPECT_EQ(find_controller_plugin("test_refused"), nullptr);
  const std::vector<std::string> types = controller_types();
  EXPECT_EQ(types.front(), "apf");
  EXPECT_NE(std::find(types.begin(), types.end(), "test_pursuit"), types.end());
}

TEST(Plugin, RunsOnTheSamePhysicsAndMetrics) {
  register_test_controllers();
  const std::string world = kTwo + "formation: {shape: column, spacing: 2}\n"
                                   "controller: {type: test_pursuit, kp: 2}\n";
  const Summary pursue = run_world(load_world_string(world, "w.yaml"));
  EXPECT_EQ(pursue.controller, "test_pursuit");
  ASSERT_TRUE(pursue.formation.has_value());
  // The follower starts 3.6 m from its slot 2 m behind the leader and pursues it ...
  EXPECT_LT(pursue.formation->tracking_error_final, 1.0);
  // ... where a drifting follower stays put (the negative control).
  const Summary drift = run_world(load_world_string(world, "w.yaml", {}, {{"controller.mode", "drift"}}));
  EXPECT_GT(drift.formation->tracking_error_final, 2.0);
  // The commands are limited like every controller's: at max_speed 0.1 m/s the leader
  // covers at most 0.2 m in 2 s, where it covers about 1 m unlimited.
  EXPECT_GT(pursue.path_length.front().second, 0.5);
  const Summary slow = run_world(load_world_string(world, "w.yaml", {}, {{"controller.max_speed", "0.1"}}));
  EXPECT_LE(slow.path_length.front().second, 0.2 + 1e-6);
}

TEST(Plugin, SeesWhatTheBuiltInStrategiesSee) {
  register_test_controllers();
  // leader_follower through the plug-in API gives leader_follower's run.
  const std::string path = std::string(FORMATION_WORLDS_DIR) + "/compare/leader_follower.yaml";
  const std::vector<Override> common = {{"controller.leader_feedback", "null"}, {"time.duration", "40"}};
  const World builtin = load_world_file(path, {}, common);
  std::vector<Override> as_plugin = common;
  for (const char* key : {"formation_gain", "velocity_gain"}) as_plugin.push_back({std::string("controller.") + key, "null"});
  as_plugin.push_back({"controller.type", "test_offsets"});
  const World plugin = load_world_file(path, {}, as_plugin);

  struct Positions final : Recorder {
    std::vector<std::vector<Vec2>> p;
    void step(const StepView& v) override { p.push_back(v.state.position); }
  } a, b;
  RunOptions oa, ob;
  oa.recorders = {&a};
  ob.recorders = {&b};
  const Summary sa = run_world(builtin, oa), sb = run_world(plugin, ob);
  ASSERT_EQ(a.p.size(), b.p.size());
  double worst = 0;
  for (std::size_t k = 0; k < a.p.size(); ++k)
    for (std::size_t i = 0; i < a.p[k].size(); ++i) worst = std::max(worst, (a.p[k][i] - b.p[k][i]).norm());
  // The avoidance terms are summed in another order, so the bits may differ; the paths do not.
  EXPECT_LT(worst, 1e-6) << "worst " << worst;
  EXPECT_GT(sa.steps, 3000);
  EXPECT_EQ(sa.contacts_robot_obstacle, sb.contacts_robot_obstacle);
  EXPECT_NEAR(sa.formation->shape_error_final, sb.formation->shape_error_final, 1e-6);
}

TEST(Plugin, ContactsOfAPluginAreCaught) {
  register_test_controllers();
  const std::string world =
      "time: {dt: 0.01, duration: 5}\n"
      "goal: {position: [10, 10]}\n"
      "robots:\n"
      "  - {name: a, position: [5, 10], leader: true}\n"
      "  - {name: b, position: [15, 10]}\n"
      "controller: {type: test_collide}\n"
      "expect: {collision_free: true}\n";
  const Summary s = run_world(load_world_string(world, "w.yaml"));
  EXPECT_GT(s.contacts_robot_robot, 0);
  EXPECT_FALSE(s.expect_passed);
}

TEST(Plugin, ANonFiniteCommandEndsTheRunAndWritesNothing) {
  register_test_controllers();
  const std::filesystem::path out = std::filesystem::path(testing::TempDir()) / "plugin_nan";
  std::filesystem::remove_all(out);
  RunOptions o;
  o.out_dir = out.string();
  const World w = load_world_string(kTwo + "controller: {type: test_broken, at: 7}\n", "w.yaml");
  try {
    run_world(w, o);
    FAIL() << "the run went on";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("controller 'test_broken' commanded a non-finite acceleration (nan, 0) for robot "
                                    "'f1' at step 7"));
  }
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json"));
  // Commands that stay finite run through (the negative control).
  EXPECT_NO_THROW(run_world(load_world_string(kTwo + "controller: {type: test_broken, at: 1000000}\n", "w.yaml")));
}

TEST(Plugin, LoadingALibraryThatIsNoPluginFails) {
  EXPECT_THROW(load_plugin("/nonexistent/libnothing.so"), PluginError);
  try {
    load_plugin("/lib/x86_64-linux-gnu/libm.so.6");
    FAIL() << "libm loaded as a plug-in";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is not a formation plug-in"));
  }
  try {
    load_plugin(std::string(FORMATION_WORLDS_DIR) + "/paper.yaml");
    FAIL() << "a YAML file loaded as a plug-in";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot be loaded"));
  }
}
