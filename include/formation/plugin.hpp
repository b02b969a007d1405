#pragma once
/// @file plugin.hpp
/// Bring your own controller: a control law added at run time, which a world file names
/// as `controller: {type: my_law, gain: 2}` and which then runs on the same Box2D physics,
/// contact checks, faults, metrics, outputs and figures as the built-in strategies.
///
/// Two ways in, the same registration:
///  - a program linking formation::core calls register_controller() before loading worlds;
///  - a shared library defines FORMATION_PLUGIN { register_controller(...); } and is loaded
///    with load_plugin() (`formation run --plugin ./libmy_law.so world.yaml`).
/// The loader checks the plug-in's parameters against its schema (kind, range, default)
/// with the same `FILE:LINE:COL: error:` diagnostics as every other key.

#include <formation/controller.hpp>
#include <formation/shape.hpp>
#include <formation/state.hpp>
#include <formation/world.hpp>

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

namespace formation {

/// One `controller.KEY` a plug-in reads: its kind, default, range, unit and help.
/// Make one with number(), integer(), flag() or text().
struct ParamSpec {
  enum class Kind { Number, Integer, Flag, Text };
  std::string name;   ///< the key: lower case letters, digits and '_', not a built-in controller key
  Kind kind = Kind::Number;
  ParamValue fallback = 0.0;  ///< taken when the world does not give the key
  double min = -std::numeric_limits<double>::infinity();  ///< Number, Integer: smallest value allowed
  double max = std::numeric_limits<double>::infinity();   ///< Number, Integer: largest value allowed
  bool above_min = false;             ///< Number: min itself is refused (e.g. a positive length)
  std::vector<std::string> choices;   ///< Text: the values allowed (empty: any non-empty text)
  std::string unit;   ///< shown in messages and --help ("m", "1/s^2")
  std::string help;   ///< one line

  /// A finite number in [min, max] (or (min, max] with above_min).
  static ParamSpec number(std::string name, double fallback, double min, double max, std::string unit,
                          std::string help, bool above_min = false);
  /// A whole number in [min, max].
  static ParamSpec integer(std::string name, std::int64_t fallback, std::int64_t min, std::int64_t max,
                           std::string help);
  /// true or false.
  static ParamSpec flag(std::string name, bool fallback, std::string help);
  /// A text, one of `choices` if any are given.
  static ParamSpec text(std::string name, std::string fallback, std::vector<std::string> choices, std::string help);
};

/// What a plug-in controller sees at one step: the snapshot all commands come from, the
/// formation, and the queries the built-in strategies use. Valid during compute() only.
class ControlView {
 public:
  virtual ~ControlView();
  virtual const World& world() const = 0;
  /// The snapshot: positions, velocities, step and time. A robot with a heading model
  /// (unicycle, differential_drive) is its control point here: its position, velocity
  /// and the radius world() gives it are the control point's (docs/robots.md).
  virtual const State& state() const = 0;
  /// Robot i's heading (rad), forward speed (m/s) and yaw rate (rad/s): its model's, or a
  /// double integrator's velocity direction (0 at rest), |v| and 0.
  double heading(std::size_t i) const;
  double speed(std::size_t i) const;
  double angular_velocity(std::size_t i) const;
  /// Who is in the formation after the faults so far, who leads, each member's slot d_i.
  virtual const Team& team() const = 0;
  /// The slots r_i = p_L + R(theta) d_i placed around the leader (or virtual leader), with
  /// the heading filter of docs/strategies.md "Orientation"; slots are empty without a
  /// `formation` block. This is what the shape error and the figures measure against.
  virtual const Reference& reference() const = 0;
  /// The point the goal term aims at now (the world's goal, as events and escapes moved it), m.
  virtual const Vec2& goal() const = 0;
  /// The leader's position (m) and velocity (m/s): the robot leader's, or the virtual leader's.
  virtual Vec2 leader_position() const = 0;
  virtual Vec2 leader_velocity() const = 0;
  /// Robot i is in the formation (not failed): only members are controlled.
  virtual bool member(std::size_t i) const = 0;
  /// Robot i is the formation's leader (false for everyone while a virtual leader leads).
  virtual bool leads(std::size_t i) const = 0;
  /// The avoidance the built-in strategies add, m/s^2: repulsion of member i from the
  /// robots and obstacles it senses (docs/model.md items 2 and 3, with the world's
  /// robot_repulsion, robot_range, obstacle_repulsion, obstacle_range and sensing), and
  /// from the stall escape's virtual obstacles.
  virtual Vec2 avoidance(std::size_t i) const = 0;
  /// The present robots j != i whose centres lie within `within` m of robot i's, in
  /// ascending index (true positions; sensing does not apply). `within` >= 0.
  virtual void neighbours(std::size_t i, double within, std::vector<std::size_t>& out) const = 0;
  /// With a path (docs/paths.md): the carrot the built-in laws' goal term points at this
  /// step, m; none without a path, on its last lookahead, or while an escape steers. A law
  /// that should follow the path pulls toward it with its goal term. (Appended last, so
  /// plug-ins built before it keep working.)
  virtual std::optional<Vec2> carrot() const = 0;
};

/// A control law written outside this library. One is made per run; compute() is called
/// once per step, in step order, from step 0, so it may keep its own state.
class CustomController {
 public:
  virtual ~CustomController();
  /// Fills u[i], m/s^2, for the member robots (u has one zero entry per robot). Every
  /// member's command is then saturated to max_accel and limited so |v + dt u| <=
  /// max_speed (docs/model.md steps 2-3); failed robots get what Controller::compute says.
  /// A non-finite command, or an exception, ends the run with an error and no outputs.
  virtual void compute(const ControlView& view, std::vector<Vec2>& u) = 0;
};

/// A controller type added at run time.
struct ControllerPlugin {
  std::string name;          ///< its `controller.type`: [a-z][a-z0-9_]*, not a built-in's or another plug-in's
  std::string help;          ///< one line, shown by `formation validate --controllers`
  /// It also reads the shared keys of docs/model.md (max_accel, max_speed, damping, goal_gain,
  /// robot_repulsion, robot_range, obstacle_repulsion, obstacle_range, ...), which the
  /// limits and avoidance() use; false: they keep their defaults and a world may not set them.
  bool shared_keys = true;
  bool needs_formation = false;  ///< a world without a `formation` block is refused
  std::vector<ParamSpec> params;  ///< its own keys
  /// Makes the controller for one run; the world (with `controller.params` filled) outlives it.
  std::function<std::unique_ptr<CustomController>(const World&)> make;
};

/// A plug-in that cannot be registered or loaded. what() names it and the reason.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Registers a controller type for every world loaded afterwards. Throws PluginError for a
/// name that is malformed or taken, a parameter that is malformed, repeated or a built-in
/// key, a default outside its own range, or no factory. Thread-safe.
void register_controller(ControllerPlugin plugin);

/// A Controller that runs `law` on `world` as a plug-in's controller runs (the same view,
/// limits and checks), whatever world.controller.type says: for RunOptions::controller
/// and for bindings to other languages. `world` must outlive it; `name` appears in errors.
std::unique_ptr<Controller> make_custom_controller(const World& world, std::unique_ptr<CustomController> law,
                                                   const std::string& name = "custom");

/// Every `controller.type` known now: the built-ins, then the plug-ins in registration order.
std::vector<std::string> controller_types();

/// The registered plug-in called `name`, or nullptr. The pointer stays valid.
const ControllerPlugin* find_controller_plugin(const std::string& name);

/// Loads a plug-in library: dlopen(path), then its FORMATION_PLUGIN function, which
/// registers its controllers. A library already loaded is not loaded again. Throws
/// PluginError when the file cannot be opened, is not a plug-in, was built for another
/// plug-in ABI, or its registration fails.
void load_plugin(const std::string& path);

/// The plug-in libraries loaded so far (absolute paths, in load order).
std::vector<std::string> loaded_plugins();

/// Changes whenever the classes a plug-in sees change incompatibly.
#define FORMATION_PLUGIN_ABI 1

/// Defines a plug-in library's entry point: `FORMATION_PLUGIN { formation::register_controller(...); }`.
#define FORMATION_PLUGIN                                                 \
  extern "C" int formation_plugin_abi() { return FORMATION_PLUGIN_ABI; } \
  extern "C" void formation_plugin_register()

}  // namespace formation
