#pragma once
/// @file world.hpp
/// The world description: everything about a run that never changes while it runs
/// (the MuJoCo mjModel of this project). Built by formation::load_world_file().

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace formation {

/// 2-D vector in metres, metres per second, or metres per second squared.
using Vec2 = Eigen::Vector2d;

/// Which obstacle repulsion docs/model.md section "Accelerations", item 3 uses.
enum class ObstacleForce {
  Paper,    ///< eq 0.14 as printed: radial term scaled by rho_g^sigma.
  Gradient  ///< full negative gradient of eq 0.13: eq 0.14 plus a pull toward the goal.
};

/// The control law, `controller.type` (docs/strategies.md sections 1-6).
enum class ControllerType {
  Apf,               ///< the paper's artificial potential fields (docs/model.md)
  LeaderFollower,    ///< offset keeping behind the leader
  VirtualStructure,  ///< a rigid virtual body that the robots track
  Consensus,         ///< displacement-based consensus with a leader
  Distance,          ///< distance-based gradient control
  Behavior,          ///< motor schemas (Balch and Arkin)
  Plugin             ///< a controller registered at run time (plugin.hpp); ControllerParams::plugin names it
};

/// The `controller.type` spelling of a built-in type ("apf", "leader_follower", ...;
/// "plugin" for Plugin: ask controller_name() for the plug-in's own name).
const char* controller_type_name(ControllerType type);

/// A plug-in controller's parameter value: a number, a whole number, a flag or a text.
using ParamValue = std::variant<double, std::int64_t, bool, std::string>;

/// A plug-in controller's parameters (`controller.KEY`), every one its schema declares:
/// the world's value, or the schema's default. Each getter throws std::out_of_range,
/// naming the key, for a key the schema does not declare with that kind.
class PluginParams {
 public:
  double number(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool flag(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  /// Every parameter, by name.
  const std::map<std::string, ParamValue>& values() const { return values_; }
  void set(const std::string& key, ParamValue value) { values_[key] = std::move(value); }

 private:
  std::map<std::string, ParamValue> values_;
};

/// What `behavior`'s keep-formation schema refers the slots to.
enum class BehaviorReference {
  Leader,     ///< r_i = p_L + R(theta) d_i; the leader alone moves to the goal
  UnitCenter  ///< r_i = p_bar + R(theta)(d_i - d_bar); every robot moves to the goal
};

/// Gains of the strategies other than `apf` (docs/strategies.md). Each type reads only its own.
struct StrategyParams {
  double formation_gain = 1.0;   ///< k_p: 1/s^2 (1/(m^2 s^2) for `distance`), >= 0
  double velocity_gain = 2.0;    ///< k_v, 1/s, >= 0
  double leader_feedback = 0.0;  ///< k_f, 1/m (leader_follower, virtual_structure), >= 0
  double structure_speed = 1.0;  ///< v_c, the virtual body's speed limit, m/s, > 0 (default max_speed / 2)
  /// Neighbours within this centre distance, m, > 0 (consensus, distance); infinity: all robots.
  double comm_range = std::numeric_limits<double>::infinity();
  /// Fixed undirected neighbour pairs, robot indices, a < b; used instead of comm_range when set.
  std::optional<std::vector<std::pair<std::size_t, std::size_t>>> edges;
  // behavior (motor schemas)
  BehaviorReference reference = BehaviorReference::Leader;
  double goal_weight = 0.5;       ///< G_goal, >= 0
  double formation_weight = 1.0;  ///< G_form, >= 0
  double obstacle_weight = 1.0;   ///< G_obs, >= 0
  double robot_weight = 1.0;      ///< G_rob, >= 0
  double noise_weight = 0.0;      ///< G_noise, >= 0
  std::int64_t noise_every = 10;  ///< steps between fresh noise directions, >= 1
  double goal_slow_radius = 1.0;  ///< d_slow, m, > 0
  double dead_zone = 0.05;        ///< z_dead, m, >= 0
  double control_zone = 1.0;      ///< z_ctrl, m, > dead_zone
  double obstacle_sphere = 2.0;   ///< S_o, m, > obstacle_margin (default obstacle_range)
  double obstacle_margin = 0.1;   ///< M_o, m, >= 0
  double robot_sphere = 2.0;      ///< S_r, m, > robot_margin (default robot_range)
  double robot_margin = 0.1;      ///< M_r, m, >= 0
};

/// Gains and limits shared by every strategy (docs/model.md). All values finite.
struct ControllerParams {
  ControllerType type = ControllerType::Apf;
  double alpha = 0.05;   ///< base attraction gain, 1/s^2, >= 0 (default of goal_gain, robot_attraction)
  double beta = 1.0;     ///< base repulsion gain, m^3/s^2, >= 0 (default of robot_repulsion, obstacle_repulsion)
  double rho0 = 2.0;     ///< base influence range, m, > 0 (default of robot_range, obstacle_range)
  double sigma = 1.0;    ///< goal-distance exponent on obstacle repulsion (eq 0.13), >= 0
  double damping = 1.0;  ///< k_d, velocity damping, 1/s, >= 0 (0 = the paper's undamped system)
  double max_accel = 2.0;  ///< a_max, saturation of |u_i|, m/s^2, > 0
  double max_speed = 2.0;  ///< v_max, speed limit on |v_i|, m/s, > 0
  ObstacleForce obstacle_force = ObstacleForce::Paper;
  double goal_gain = 0.05;           ///< alpha_g, leader-to-goal attraction, 1/s^2, >= 0
  double robot_attraction = 0.05;    ///< alpha_r, inter-robot attraction, 1/s^2, >= 0
  double robot_repulsion = 1.0;      ///< beta_r, m^3/s^2, >= 0
  double robot_range = 2.0;          ///< rho0_r, clearance below which robots repel, m, > 0
  double obstacle_repulsion = 1.0;   ///< beta_o, m^(3-sigma)/s^2, >= 0
  double obstacle_range = 2.0;       ///< rho0_o, clearance below which obstacles repel, m, > 0
  StrategyParams strategy;           ///< the other strategies' gains
  std::string plugin;                ///< type Plugin: the plug-in's `controller.type`
  PluginParams params;               ///< type Plugin: its parameters
};

/// The `controller.type` a world gives: the built-in's name, or the plug-in's.
std::string controller_name(const ControllerParams& c);

/// The desired shape (docs/strategies.md "The shape"): one slot per robot in the formation
/// frame (x forward, y left), and how the frame turns.
struct FormationSpec {
  std::string shape;          ///< column, line, wedge, circle or offsets
  double spacing = 2.0;       ///< s, m, > 0
  std::vector<Vec2> slots;    ///< d_i for every robot (World::robots order), m; the leader's is (0, 0)
  std::optional<double> angle;    ///< fixed theta, rad; none: follow the heading
  double heading_filter = 1.0;    ///< tau, s, > 0
  double heading_min_speed = 0.05;  ///< v_h, m/s, >= 0
  double formed_tolerance = 0.25;   ///< shape error that counts as formed, m, > 0
};

/// How a stall (the APF local minimum) is escaped.
enum class Escape {
  None,            ///< detect and report only
  RandomWalk,      ///< a random detour (Barraquand and Latombe's randomized path planner)
  VirtualObstacle  ///< a repulsive virtual obstacle left where the stall happened
};

/// Stall detection and escape (top-level `stall:`).
struct StallSpec {
  double speed = 0.02;  ///< v_stall: the reference body is slower than this, m/s, > 0
  double time = 5.0;    ///< t_stall: for this long, s, > 0
  Escape escape = Escape::None;
  double walk_distance = 10.0;  ///< random_walk: the detour's target lies this far from the stall, m, > 0
  double walk_time = 10.0;      ///< random_walk: how long the detour lasts at most, s, > 0
  double obstacle_radius = 2.0; ///< virtual_obstacle: radius of each virtual disc, m, > 0
  double obstacle_range = 3.0;  ///< virtual_obstacle: clearance within which it repels, m, > 0
  double obstacle_repulsion = 5.0;  ///< virtual_obstacle: beta_v, m^3/s^2, > 0
  double obstacle_angle = 0.7853981633974483;  ///< virtual_obstacle: disc placed this far right of the goal direction, rad, -pi/2..pi/2
  std::int64_t max_escapes = 20;    ///< escapes tried at most, >= 1
};

/// How a robot turns its command into motion (`model.type`; docs/robots.md).
enum class ModelType {
  DoubleIntegrator,  ///< docs/model.md: the force m u on a disc that does not turn
  Unicycle,          ///< drives along its heading and turns; u is its control point's acceleration
  DifferentialDrive  ///< a unicycle through two wheels, each with its speed and acceleration limits
};

/// How differential_drive fits wheel speeds past max_wheel_speed (`model.wheel_saturation`).
enum class WheelSaturation {
  Scale,  ///< both wheels scaled by one factor: the curvature is kept
  Clip    ///< each wheel clamped on its own (as Robotarium does): the curvature changes
};

/// A robot's model, resolved from its preset and keys (`model:` in robot_defaults or a robot).
struct RobotModel {
  ModelType type = ModelType::DoubleIntegrator;
  std::string preset;               ///< the preset it started from (gritsbot, turtlebot3_burger, e_puck), or empty
  double control_point = 0;         ///< d: the point a distance d ahead of the centre that the law drives, m, > 0
  double max_speed = 0;             ///< |v| at most, m/s
  double max_angular_speed = 0;     ///< |omega| at most, rad/s
  double max_linear_accel = 0;      ///< |dv/dt| at most, m/s^2
  double max_angular_accel = 0;     ///< |domega/dt| at most, rad/s^2
  bool reverse = true;              ///< whether v may be negative
  double wheel_radius = 0;          ///< differential_drive: r_w, m
  double wheel_base = 0;            ///< differential_drive: L, the axle track, m
  double max_wheel_speed = 0;       ///< differential_drive: |w_L|, |w_R| at most, rad/s
  double max_wheel_accel = 0;       ///< differential_drive: a wheel's speed changes by at most this, rad/s^2
  WheelSaturation wheel_saturation = WheelSaturation::Scale;
  /// Whether it has a heading (unicycle or differential_drive).
  bool heading() const { return type != ModelType::DoubleIntegrator; }
};

/// One robot: a dynamic disc. Indices into World::robots identify robots everywhere.
struct Robot {
  std::string name;   ///< unique among robots and obstacles
  Vec2 position;      ///< initial centre, m
  Vec2 velocity;      ///< initial velocity, m/s (along the heading for a heading model)
  double radius;      ///< m, > 0
  double mass;        ///< kg, > 0
  RobotModel model;   ///< double_integrator unless `model:` says otherwise
  double heading = 0; ///< initial theta, rad (heading models; `heading:` in degrees)

  /// The radius the law and the safety filter see, m: the body's, grown by the control
  /// point's offset for a heading model (docs/robots.md), which the law drives.
  double control_radius() const { return radius + (model.heading() ? model.control_point : 0.0); }
};

/// What an obstacle is (docs/rooms.md).
enum class ShapeKind {
  Disc,     ///< `radius` about `position`
  Box,      ///< `box: [width, height]` about `position`, turned by `angle`
  Polygon,  ///< `polygon:` a simple polygon, convex or not
  Wall,     ///< `wall:` a polyline of capsules `thickness` wide
  Map       ///< one 8-connected component of occupied cells of the world's `map:`
};

/// The one primitive every shape is made of: the points within `radius` of the segment
/// [a, b] (a disc when a = b). Coordinates relative to Obstacle::position, m.
struct Capsule {
  Vec2 a;
  Vec2 b;
  double radius = 0;  ///< m, >= 0
};

/// One obstacle: static, or moving at a constant velocity (a kinematic body, which
/// translates and never turns). Every term measures to its nearest point (docs/rooms.md).
struct Obstacle {
  std::string name;   ///< unique among robots and obstacles
  Vec2 position;      ///< reference point, m (at the start, or when an event adds it): a disc's or box's
                      ///< centre, the centre of a polygon's or wall's bounding box, a map's origin
  double radius;      ///< disc: its radius; other shapes: the largest distance of the shape from position, m
  Vec2 velocity = Vec2::Zero();  ///< m/s; non-zero: it moves, whatever it meets
  bool present_at_start = true;  ///< false for an obstacle an `add_obstacle` event brings
  /// It moves, or an event adds or removes it: its place is in State, not here.
  bool dynamic = false;
  /// An escape's virtual disc only: where a robot inside it is pushed (a unit vector, out
  /// of the trap it fills); zero pushes it straight out from the centre.
  Vec2 expel = Vec2::Zero();
  ShapeKind shape = ShapeKind::Disc;
  /// The boundary as capsules, relative to position: a disc's one (a = b = 0), a box's or
  /// polygon's edges (radius 0), a wall's segments, a map component's boundary edges
  /// (collinear ones merged). Empty for a disc built in code: `radius` then is the shape.
  std::vector<Capsule> capsules{};
  /// Box and polygon: the outline, relative to position, counter-clockwise; its interior is
  /// inside the obstacle (clearance negative there).
  std::vector<Vec2> outline{};
  /// Box and polygon: the convex pieces (at most 8 vertices each, counter-clockwise,
  /// relative to position) Box2D holds; map: the merged rectangles of its cells, as 4 corners.
  std::vector<std::vector<Vec2>> pieces{};
  double angle = 0;      ///< box: its turn, rad
  double thickness = 0;  ///< wall: its width, m
  std::size_t component = 0;  ///< map: which component of World::map (1-based label)

  /// Whether this is a plain disc (the shape every term of the first model knew).
  bool disc() const { return shape == ShapeKind::Disc; }
};

/// An occupancy grid from a ROS `map_server` map (docs/rooms.md "Maps").
struct OccupancyMap {
  std::string image;        ///< the image file it came from
  double resolution = 0.05; ///< m per cell, > 0
  Vec2 origin = Vec2::Zero();  ///< world position of the image's bottom-left corner, m
  int width = 0;            ///< cells per row (image columns)
  int height = 0;           ///< rows (image rows)
  double occupied_thresh = 0.65, free_thresh = 0.196;
  bool negate = false;
  bool unknown_occupied = true;  ///< `unknown: occupied` (default) or `free`
  /// Per cell, row-major from the image's top row: 0 free, else the 1-based label of its
  /// 8-connected component of occupied cells.
  std::vector<std::uint32_t> label;
  std::size_t components = 0;  ///< how many components (each an Obstacle of kind Map)
  std::size_t occupied = 0;    ///< occupied cells
  std::size_t rectangles = 0;  ///< merged rectangles Box2D holds
  std::size_t first_obstacle = 0;  ///< index into World::obstacles of component 1

  /// The label of the cell holding world point p (0 outside the image or free).
  std::uint32_t label_at(const Vec2& p) const;
};

/// The goal the leader is attracted to.
struct Goal {
  Vec2 position;          ///< m
  double tolerance = 0.5; ///< leader centre within this distance counts as reached, m, > 0
  /// The path's inner vertices (docs/paths.md), m: the leader follows start -> waypoints ->
  /// position. Written by hand (`goal.waypoints`) or planned (`plan:`); empty: no path,
  /// the goal term pulls straight at the goal.
  std::vector<Vec2> waypoints;
  double lookahead = 1.0; ///< the carrot's lead along the path, m, > 0
};

/// How a path is found (`plan:`, docs/paths.md).
enum class PlanType {
  GridAstar  ///< 8-connected A* with the octile heuristic on a grid, then string pulling
};

/// `plan:` (docs/paths.md): the planner the loader runs, and the run again every `replan` s.
struct PathPlan {
  PlanType type = PlanType::GridAstar;
  double resolution = 0.1;          ///< grid cell side, m, > 0
  std::optional<double> clearance;  ///< m, >= 0; none: `auto`, the formation's radius
  double replan = 0;                ///< plan again every this many s from the leader; 0: never
};

/// What the loader's planner found (docs/paths.md); the path is Goal::waypoints.
struct PlanResult {
  double length = 0;     ///< start -> waypoints -> goal, m
  double clearance = 0;  ///< the clearance the path was found with, m
  bool narrowed = false; ///< none at `auto`: found at the leader's radius plus one cell
  std::size_t cells = 0; ///< cells the search expanded
  std::size_t grid_cells = 0;  ///< cells of the grid
  double seconds = 0;    ///< wall-clock planning time (summary.json `timing` only), s
};

/// Fixed-step time line.
struct TimeSpec {
  double dt = 0.01;          ///< step h, s, > 0
  double duration = 60.0;    ///< s, > 0
  bool stop_at_goal = false; ///< end at the first state whose leader is within goal tolerance
  std::int64_t steps = 6000; ///< round(duration/dt), >= 1
};

/// Axis-aligned region of interest (figures, generators). Bodies start inside it.
struct Arena {
  Vec2 min;  ///< lower-left corner, m
  Vec2 max;  ///< upper-right corner, m
  bool walls = false;          ///< `walls: true`: a wall obstacle "arena" with its inner faces on the border
  double wall_thickness = 0.2; ///< `wall_thickness`, m, > 0
};

/// What a failed robot does (`events[].mode`).
enum class FailMode {
  Stop,   ///< brakes at max_accel and stays, a body the others must avoid
  Drift,  ///< no control: keeps its velocity, a body the others must avoid
  Remove  ///< leaves the world: no body, no contact
};

/// What an event does (`events:`).
enum class EventKind {
  Fail,      ///< `fail: ROBOT`, `mode`: the robot leaves the formation
  Goal,      ///< `goal: [x, y]`: the goal moves
  Push,      ///< `push: {robot, impulse: [x, y]}`: an impulse through Box2D, N s
  LinkDown,  ///< `link_down: [A, B]`: the two robots cannot exchange messages
  LinkUp,    ///< `link_up: [A, B]`: they can again
  Sensor,    ///< `sensor: {robot, range, noise}`: the robot's sensing changes
  AddObstacle,    ///< `add_obstacle: {name, position, radius, velocity}`: an obstacle appears
  RemoveObstacle  ///< `remove_obstacle: NAME`: it is gone
};

/// What a robot senses of the other bodies (`sensing:`, per world and per robot). The
/// defaults sense everything exactly and at once.
struct SensingSpec {
  /// Bodies farther than this, surface to surface, are not sensed, m, > 0 (infinity: all).
  double range = std::numeric_limits<double>::infinity();
  double position_noise = 0;  ///< sigma of each sensed relative position's Gaussian error, per axis, m, >= 0
  double velocity_noise = 0;  ///< sigma of each sensed velocity's Gaussian error, per axis, m/s, >= 0
  std::int64_t delay = 0;     ///< the robot acts on what it sensed this many steps ago, >= 0

  /// Senses everything exactly and at once.
  bool ideal() const {
    return range == std::numeric_limits<double>::infinity() && position_noise == 0 && velocity_noise == 0 &&
           delay == 0;
  }
};

/// One scheduled event, applied before step `step`, the first whose start time
/// `step * dt` is at or after `at`.
struct Event {
  EventKind kind = EventKind::Fail;
  double at = 0;              ///< s, as written, 0 <= at <= duration
  std::int64_t step = 0;      ///< ceil(at / dt), to within 1e-9 of a step
  std::size_t robot = 0;      ///< the robot it concerns (fail, push; link: the first)
  std::size_t other = 0;      ///< link: the second robot
  std::size_t obstacle = 0;   ///< add_obstacle, remove_obstacle: an index into World::obstacles
  FailMode mode = FailMode::Stop;  ///< fail
  Vec2 value = Vec2::Zero();  ///< goal: the new goal, m; push: the impulse, N s
  SensingSpec sensing;        ///< sensor: the robot's sensing from then on (delay unchanged)
};

/// Packet loss on every link (`communication.loss` or `communication.burst`).
enum class LossModel {
  None,       ///< every message arrives
  Bernoulli,  ///< each message is lost with probability `loss`, independently
  Burst       ///< Gilbert-Elliott: a two-state chain per link, lossy in its bad state
};

/// How robots exchange states (`communication:`). The graph itself (a range or fixed
/// edges) is StrategyParams::comm_range / edges, which this block sets.
struct CommunicationSpec {
  /// A communication block was given: states travel as messages, with delay and loss,
  /// along the graph. Without it every robot knows the states it needs at once.
  bool modelled = false;
  std::int64_t delay = 0;   ///< steps from sending to receiving, >= 0
  double forget = 5.0;      ///< a robot's last message is kept this long after its link left the graph, s, >= 0
  LossModel loss_model = LossModel::None;
  double loss = 0;          ///< Bernoulli: probability a message is lost, 0..1
  double p_good_bad = 0;    ///< Burst: per message, probability the link turns bad, 0..1
  double p_bad_good = 1;    ///< Burst: per message, probability it turns good again, 0..1
  double loss_bad = 1;      ///< Burst: loss probability in the bad state, 0..1
};

/// Who leads when the leader fails (`leadership.succession`).
enum class Succession {
  NextInOrder,    ///< the first surviving robot after the leader in world order, wrapping
  NearestToGoal,  ///< the surviving robot nearest the goal (the lower index on a tie)
  Virtual         ///< a virtual leader continues to the goal from where the leader was
};

/// What a run must show; checked by `formation run` and `formation check`.
struct Expect {
  std::optional<bool> collision_free;       ///< true: no contact may begin; false: one must
  std::optional<double> reach_goal_within;  ///< leader within tolerance by this time, s, and within it at the end
  std::optional<double> touch_goal_within;  ///< leader within tolerance by this time, s (it may leave after)
  std::optional<double> formed_within;      ///< shape error within formed_tolerance by this time, s
  std::optional<double> shape_error_below;  ///< every recorded shape error after forming below this, m
  std::optional<bool> stalled;              ///< true: a stall must be detected; false: none may be
  std::optional<double> recovered_within;   ///< after every fault the shape error is back within formed_tolerance within this many s
  std::optional<bool> connected;            ///< true: the communication graph is connected in every recorded state
  std::optional<std::string> leader_after;  ///< the robot leading at the end ("virtual": a virtual leader)
  std::optional<bool> connected_at_end;     ///< the communication graph is connected (true) or split (false) in the last recorded state
  std::optional<bool> formed_at_end;        ///< the shape error is (true) or is not (false) within formed_tolerance at the end
  std::optional<double> formed_after;       ///< the shape first forms at this time or later, s (a slow law stays slow)
  std::optional<double> goal_distance_below;      ///< the leader ends closer to the goal than this, m
  std::optional<double> follower_distance_below;  ///< every follower ends closer to the leader than this, m
  std::optional<std::int64_t> contacts_at_most;   ///< at most this many contacts begin (robot-robot and robot-obstacle)
  std::optional<std::int64_t> safety_infeasible_below;  ///< fewer robot-steps than this where the safety filter found no feasible command

  /// Whether the world states any expectation at all.
  bool any() const {
    return collision_free.has_value() || reach_goal_within.has_value() || touch_goal_within.has_value() ||
           formed_within.has_value() ||
           shape_error_below.has_value() || stalled.has_value() || recovered_within.has_value() ||
           connected.has_value() || leader_after.has_value() || connected_at_end.has_value() ||
           formed_at_end.has_value() || formed_after.has_value() || goal_distance_below.has_value() ||
           follower_distance_below.has_value() || contacts_at_most.has_value() ||
           safety_infeasible_below.has_value();
  }
};

/// Which safety filter runs between the law and the robots (docs/safety.md).
enum class SafetyType {
  None,  ///< the law's commands as they are
  Cbf,   ///< decentralized double-integrator barrier certificates (Wang, Ames, Egerstedt 2017)
  Orca   ///< optimal reciprocal collision avoidance, as RVO2 2.0 builds it
};

/// `safety:` (docs/safety.md).
struct SafetySpec {
  SafetyType type = SafetyType::None;
  double gain = 1.0;     ///< cbf: gamma, s/m^2, > 0
  double margin = 0.05;  ///< both: added to the sum of radii (cbf) or to every radius (orca), m, >= 0
  double range = 2.0;    ///< cbf: clearance within which a body constrains a robot, m, > 0
  double time_horizon = 2.0;           ///< orca: tau for robots, s, > 0
  double time_horizon_obstacle = 1.0;  ///< orca: tau for obstacles, s, > 0
  double neighbor_dist = 5.0;          ///< orca: centre distance within which robots are neighbours, m, > 0
  std::int64_t max_neighbors = 10;     ///< orca: the nearest this many, >= 0
};

/// An immutable world, compiled from a validated world file.
struct World {
  std::string name;
  std::string source;        ///< file it was loaded from ("<string>" for inline text)
  std::vector<std::string> overrides;  ///< the --set KEY=VALUE changes applied to it, in order
  std::uint64_t seed = 0;    ///< seeds the generators
  TimeSpec time;
  std::optional<Arena> arena;
  ControllerParams controller;
  Goal goal;
  std::vector<Robot> robots;
  std::size_t leader = 0;    ///< index into robots of the one leader
  std::vector<Obstacle> obstacles;  ///< every obstacle of the run, those events add at the end
  std::vector<std::size_t> dynamic_obstacles;  ///< indices of the dynamic ones, in order
  std::optional<OccupancyMap> map;  ///< `map:`; its components are obstacles of kind Map
  std::optional<FormationSpec> formation;  ///< the desired shape; required by every type but apf
  StallSpec stall;
  std::int64_t record_every = 1;  ///< trajectory.csv keeps every k-th state, >= 1
  CommunicationSpec communication;
  std::vector<SensingSpec> sensing;  ///< per robot: the world's `sensing` block with the robot's own overrides
  std::vector<Event> events;      ///< in the order they apply (by step, then as written)
  Succession succession = Succession::NextInOrder;
  SafetySpec safety;
  std::optional<PathPlan> plan;  ///< `plan:`; Goal::waypoints then holds its path
  PlanResult planned;            ///< with `plan`: what the planner found at load
  Expect expect;
  /// What the loader warns about, each "FILE:LINE:COL: warning: MESSAGE" (slots closer
  /// than the robots' discs allow, ...); the world runs as written. Not in world.json.
  std::vector<std::string> warnings;

  /// Largest robot radius, m (0 with no robots).
  double max_robot_radius() const;
  /// Whether any robot has a heading model (unicycle or differential_drive).
  bool has_heading_models() const;
  /// Largest obstacle radius, m (0 with no obstacles).
  double max_obstacle_radius() const;
};

/// The spellings world files use and world.json, summary.json and the CSV files write,
/// in one place: a robot model's type, its wheel saturation, an obstacle's shape, a
/// safety filter, a fault's mode and a succession rule.
const char* model_type_name(ModelType t);
const char* wheel_saturation_name(WheelSaturation s);
const char* shape_name(ShapeKind k);
const char* safety_type_name(SafetyType t);  ///< "none", "cbf" or "orca"
const char* fail_mode_name(FailMode m);
const char* succession_name(Succession s);
const char* plan_type_name(PlanType t);  ///< "grid_astar"

}  // namespace formation
