#pragma once
// The editable middle stage of loading: what a world file says, each value with the
// place in the file it came from, before validation and generation.

#include <formation/cancel.hpp>

#include <yaml-cpp/exceptions.h>
#include <formation/world.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace formation::detail {

// Where a value given on the command line came from: one `--set KEY=VALUE`.
struct Origin {
  std::string argument;  // KEY=VALUE
  int offset = 0;        // where VALUE starts in it, 0-based
};

// 0-based, as yaml-cpp's Mark; `origin`: set for a value from a --set argument, whose
// column `col` then counts in the argument.
struct Loc {
  int line = 0;
  int col = 0;
  const Origin* origin = nullptr;
};

template <class T>
struct Field {
  T value{};
  Loc at;
  bool set = false;
  const T& operator*() const { return value; }
  T get_or(const T& fallback) const { return set ? value : fallback; }
};

// A sensing: block (the world's, a robot's, or a sensor event's).
struct SensingBlock {
  bool set = false;
  Loc at;
  Field<double> range, position_noise, velocity_noise;
  Field<std::int64_t> delay;
};

// A model: block (robot_defaults' or a robot's), key by key; a robot's keys override
// robot_defaults' (src/loader/model_block.cpp).
struct ModelBlock {
  bool set = false;
  Loc at;
  Field<std::string> type, preset, wheel_saturation;
  Field<double> control_point, max_speed, max_angular_speed, max_linear_accel, max_angular_accel;
  Field<double> wheel_radius, wheel_base, max_wheel_speed, max_wheel_accel;
  Field<bool> reverse;
};

// An obstacle's shape keys (docs/rooms.md): box, polygon or wall, beside radius.
struct ShapeBlock {
  Field<Vec2> box;           // [width, height]
  Field<double> angle;       // degrees
  Field<double> thickness;   // wall
  bool polygon = false, wall = false;
  Loc points_at;             // the polygon: or wall: list
  std::vector<Vec2> points;
  std::vector<Loc> point_at; // each vertex
};

// `map:` (docs/rooms.md "Maps"): a map_server YAML file or the same keys inline.
struct MapBlock {
  bool set = false;
  Loc at;
  std::string file;          // the map's YAML file ("" inline)
  std::string dir;           // where its image path is relative to
  Field<std::string> image, unknown, mode;
  Field<double> resolution, occupied_thresh, free_thresh;
  Field<Vec2> origin;
  Field<double> origin_yaw;
  Field<std::int64_t> negate;
  Loc origin_at;
};

// `safety:` (docs/safety.md).
struct SafetyBlock {
  bool set = false;
  Loc at;
  Field<std::string> type;
  Field<double> gain, margin, range, time_horizon, time_horizon_obstacle, neighbor_dist;
  Field<std::int64_t> max_neighbors;
};

// `goal.waypoints`, `goal.lookahead` and `plan:` (docs/paths.md).
struct PathBlock {
  bool has_waypoints = false;
  Loc waypoints_at;
  std::vector<Vec2> waypoints;
  std::vector<Loc> waypoint_at;
  Field<double> lookahead;
  bool plan = false;
  Loc plan_at;
  Field<std::string> type;
  Field<double> resolution, replan, clearance;  // clearance unset with clearance_auto
  bool clearance_auto = false;
  Loc clearance_at;
};

// One entry of robots: or obstacles: an explicit body.
struct BodySpec {
  Loc at;
  Field<std::string> name;
  Field<Vec2> position;
  Field<Vec2> velocity;
  Field<double> radius;
  Field<double> mass;
  Field<bool> leader;
  SensingBlock sensing;
  ModelBlock model;
  Field<double> heading;  // degrees
  ShapeBlock shape;        // obstacles: box, polygon, wall
};

// One entry of robots: or obstacles: a generator (`generate: grid|ring|random`).
struct GeneratorSpec {
  Loc at;
  Field<std::string> kind;
  Field<std::string> name;  // name prefix
  Field<Vec2> origin, center, region_min, region_max, velocity, spacing;
  Field<std::int64_t> rows, cols, count, max_attempts;
  Field<double> ring_radius, start_angle, min_separation, radius, mass;
  SensingBlock sensing;
  ModelBlock model;
  Field<double> heading;  // degrees
};

struct EntrySpec {
  bool generated = false;
  BodySpec body;
  GeneratorSpec gen;
};

struct NamePair {
  std::string a, b;
  Loc at;
};

struct NamedVec {
  std::string name;
  Vec2 value;
  Loc at;
};

struct FormationBlock {
  bool set = false;
  Loc at;
  Field<std::string> shape;
  Field<double> spacing;
  bool has_offsets = false;
  Loc offsets_at;
  std::vector<NamedVec> offsets;
  Field<std::string> orientation_text;  // "heading"
  Field<double> orientation_deg;
  Field<double> heading_filter, heading_min_speed, formed_tolerance;
};

struct StallBlock {
  Loc at;
  Field<double> speed, time, walk_distance, walk_time, obstacle_radius, obstacle_range, obstacle_repulsion,
      obstacle_angle;
  Field<std::int64_t> max_escapes;
  Field<std::string> escape;
  std::vector<std::pair<std::string, Loc>> keys;  // every key given, for the per-escape check
};

// One entry of events: `at` and exactly one kind of event.
struct EventSpec {
  Loc at;                       // the entry
  Field<double> time;           // at:
  std::string kind;             // fail, goal, push, link_down, link_up
  Loc kind_at;
  Field<std::string> robot;     // fail: NAME, push.robot, a link's first robot
  Field<std::string> other;     // a link's second robot
  Field<std::string> mode;      // fail's mode
  Field<Vec2> value;            // goal: [x, y], push.impulse
  SensingBlock sensing;         // sensor: {robot, range, noise}
  BodySpec obstacle;            // add_obstacle: {name, position, radius, velocity}
};

// A plug-in controller's key, parsed by the kind its schema declares (range checked later).
struct PluginValueSpec {
  std::string key;
  ParamValue value;
  Loc at;
};

struct WorldSpec {
  std::string file;
  std::shared_ptr<const std::vector<Origin>> origins;  // what Loc::origin points into
  Loc root;
  Field<std::string> name;
  Field<std::int64_t> seed;
  Loc time_at;
  Field<double> dt, duration;
  Field<bool> stop_at_goal;
  bool has_arena = false;
  Loc arena_at;
  Field<Vec2> arena_min, arena_max;
  Field<bool> arena_walls;
  Field<double> arena_wall_thickness;
  MapBlock map;
  Field<std::string> controller_type, obstacle_force;
  Field<double> alpha, beta, rho0, sigma, damping, max_accel, max_speed, goal_gain,
      robot_attraction, robot_repulsion, robot_range, obstacle_repulsion, obstacle_range;
  // The other strategies' keys (docs/strategies.md); which are allowed depends on the type.
  Field<double> formation_gain, velocity_gain, leader_feedback, structure_speed, comm_range, goal_weight,
      formation_weight, obstacle_weight, robot_weight, noise_weight, goal_slow_radius, dead_zone, control_zone,
      obstacle_sphere, obstacle_margin, robot_sphere, robot_margin;
  Field<std::int64_t> noise_every;
  Field<std::string> reference;
  bool has_edges = false;
  Loc edges_at;
  std::vector<NamePair> edges;
  std::vector<std::pair<std::string, Loc>> controller_keys;  // every key given, for the per-type check
  std::vector<PluginValueSpec> plugin_values;  // a plug-in type's own keys, as given
  FormationBlock formation;
  StallBlock stall;
  Loc goal_at;
  bool has_goal = false;
  Field<Vec2> goal_position;
  Field<double> goal_tolerance;
  Field<double> default_radius, default_mass;
  ModelBlock default_model;
  bool has_robots = false;
  Loc robots_at;
  std::vector<EntrySpec> robots;
  Loc obstacles_at;
  std::vector<EntrySpec> obstacles;
  Field<std::int64_t> record_every;
  Field<bool> expect_collision_free;
  Field<double> expect_reach_goal_within, expect_touch_goal_within, expect_formed_within, expect_shape_error_below;
  Field<bool> expect_stalled;
  Field<double> expect_recovered_within;
  Field<bool> expect_connected;
  Field<std::string> expect_leader_after;
  Field<bool> expect_connected_at_end, expect_formed_at_end;
  Field<double> expect_goal_distance_below, expect_follower_distance_below, expect_formed_after;
  Field<std::int64_t> expect_contacts_at_most;
  Field<std::int64_t> expect_safety_infeasible_below;
  SafetyBlock safety;
  PathBlock path;
  SensingBlock sensing;
  // communication:
  bool has_communication = false;
  Loc communication_at;
  Field<double> comm_block_range, forget, loss, p_good_bad, p_bad_good, loss_bad;
  Field<std::int64_t> comm_delay;
  bool has_burst = false;
  Loc burst_at;
  bool has_comm_edges = false;
  Loc comm_edges_at;
  std::vector<NamePair> comm_edges;
  Loc events_at;
  std::vector<EventSpec> events;
  Field<std::string> succession;
};

// Raises LoadError at `at` in `file` (or in the --set argument it came from).
[[noreturn]] void fail(const std::string& file, Loc at, const std::string& message);
// "FILE:LINE:COL: warning: MESSAGE" (or "--set KEY=VALUE:1:COL: warning: ..."), 1-based.
std::string warning_text(const std::string& file, Loc at, const std::string& message);

// What went wrong in yaml-cpp's parse, as a message: "not valid YAML: ...", or that the
// text nests deeper than yaml-cpp reads (which yaml-cpp itself calls "bad file").
std::string yaml_problem(const YAML::Exception& e);

// The message for a controller.type that is neither built in nor a registered plug-in.
std::string unknown_controller_type(const std::string& name);

// The bytes of the file at `path` (the `what`, "world file" say, in messages), read with
// POSIX calls: at most `limit` bytes (LoadError past it, ending with `hint`, so an endless
// /dev/zero ends), a directory refused, and a blocked read of a FIFO stopped by
// `cancelled` (Cancelled). Every file the project reads goes through it.
std::string read_file(const std::string& path, const std::string& what, const CancelCheck& cancelled,
                      std::size_t limit, const std::string& hint = "");
// The same for a file that must be a regular file (or a link to one): a map, its image.
// A FIFO, a device (/dev/zero) or a folder is refused at once, without waiting on it, and
// so is a file over `limit` bytes, by its size before any byte is read.
std::string read_regular_file(const std::string& path, const std::string& what, std::size_t limit);

// Raises LoadError at the first node of `text` past `limit` nodes (kMaxYamlNodes for a
// world), each alias counted as the nodes it repeats, and at an alias inside its own
// anchor's node, before any tree is built; returns when there are at most `limit` and no
// cycle. `base` is where the text starts (a --set value's column in its argument). It
// reads the first YAML document, as YAML::Load does; with `one_document` it always runs
// and also refuses a second document.
void check_node_count(const std::string& text, const std::string& file, const CancelCheck& cancelled,
                      std::int64_t limit, Loc base = {}, const char* what = "the world file",
                      bool one_document = false);

// Validation and generation: spec -> World (world_compiler.cpp); `cancelled` is asked
// every few thousand bodies.
World compile(const WorldSpec& spec, const CancelCheck& cancelled);

}  // namespace formation::detail
