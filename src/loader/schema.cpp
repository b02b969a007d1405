#include "schema.hpp"

#include <stdexcept>
#include <string>

namespace formation::detail {

const std::vector<SchemaBlock>& world_schema() {
  static const std::vector<SchemaBlock> blocks = {
      {"world",
       {"name", "seed", "time", "arena", "controller", "goal", "robot_defaults", "robots", "obstacles", "record",
        "expect", "formation", "stall", "events", "leadership", "communication", "sensing", "map", "safety", "plan"}},
      {"time", {"dt", "duration", "stop_at_goal"}},
      {"arena", {"min", "max", "walls", "wall_thickness"}},
      {"goal", {"position", "tolerance", "waypoints", "lookahead"}},
      {"plan", {"type", "resolution", "clearance", "replan"}},
      {"controller",
       {"type", "alpha", "beta", "rho0", "sigma", "damping", "max_accel", "max_speed", "obstacle_force", "goal_gain",
        "robot_attraction", "robot_repulsion", "robot_range", "obstacle_repulsion", "obstacle_range", "formation_gain",
        "velocity_gain", "leader_feedback", "structure_speed", "comm_range", "edges", "reference", "goal_weight",
        "formation_weight", "obstacle_weight", "robot_weight", "noise_weight", "noise_every", "goal_slow_radius",
        "dead_zone", "control_zone", "obstacle_sphere", "obstacle_margin", "robot_sphere", "robot_margin"}},
      {"formation",
       {"shape", "spacing", "offsets", "orientation", "heading_filter", "heading_min_speed", "formed_tolerance"}},
      {"robot_defaults", {"radius", "mass", "model"}},
      {"robots[]", {"name", "position", "velocity", "radius", "mass", "leader", "sensing", "model", "heading"}},
      {"robots[] generate",
       {"generate", "name", "origin", "rows", "cols", "spacing", "center", "ring_radius", "start_angle", "count",
        "region", "min_separation", "max_attempts", "radius", "mass", "velocity", "sensing", "model", "heading"}},
      {"model",
       {"type", "preset", "control_point", "max_speed", "max_angular_speed", "max_linear_accel", "max_angular_accel",
        "reverse", "wheel_radius", "wheel_base", "max_wheel_speed", "max_wheel_accel", "wheel_saturation"}},
      {"obstacles[]", {"name", "position", "velocity", "radius", "box", "angle", "polygon", "wall", "thickness"}},
      {"obstacles[] generate",
       {"generate", "name", "origin", "rows", "cols", "spacing", "center", "ring_radius", "start_angle", "count",
        "region", "min_separation", "max_attempts", "radius", "velocity"}},
      {"region", {"min", "max"}},
      {"map", {"image", "resolution", "origin", "occupied_thresh", "free_thresh", "negate", "unknown", "mode"}},
      {"sensing", {"range", "noise", "delay"}},
      {"noise", {"position", "velocity"}},
      {"communication", {"range", "edges", "delay", "loss", "burst", "forget"}},
      {"burst", {"p_good_bad", "p_bad_good", "loss_bad"}},
      {"leadership", {"succession"}},
      {"stall",
       {"speed", "time", "escape", "walk_distance", "walk_time", "obstacle_radius", "obstacle_range",
        "obstacle_repulsion", "obstacle_angle", "max_escapes"}},
      {"events[]",
       {"at", "fail", "mode", "goal", "push", "link_down", "link_up", "sensor", "add_obstacle", "remove_obstacle"}},
      {"push", {"robot", "impulse"}},
      {"sensor", {"robot", "range", "noise"}},
      {"safety",
       {"type", "gain", "margin", "range", "time_horizon", "time_horizon_obstacle", "neighbor_dist", "max_neighbors"}},
      {"record", {"every"}},
      {"expect",
       {"collision_free", "reach_goal_within", "touch_goal_within", "formed_within", "shape_error_below", "stalled", "recovered_within",
        "connected", "leader_after", "connected_at_end", "formed_at_end", "goal_distance_below",
        "follower_distance_below", "formed_after", "contacts_at_most", "safety_infeasible_below"}},
  };
  return blocks;
}

const std::vector<const char*>& schema_keys(std::string_view block) {
  for (const SchemaBlock& b : world_schema())
    if (block == b.name) return b.keys;
  throw std::logic_error("no block '" + std::string(block) + "' in the world schema");
}

}  // namespace formation::detail
