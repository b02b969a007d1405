#include "registry.hpp"

namespace formation {

std::unique_ptr<Controller> make_controller(const World& world) {
  if (world.controller.type == ControllerType::Plugin) return detail::make_plugin(world);
  return detail::strategy(world.controller.type).make(world);
}

const char* controller_type_name(ControllerType type) {
  return type == ControllerType::Plugin ? "plugin" : detail::strategy(type).name;
}

namespace detail {

const std::vector<Strategy>& strategies() {
  static const std::vector<Strategy> table = {
      {ControllerType::Apf, "apf", true, {"robot_attraction"}, make_apf},
      {ControllerType::LeaderFollower, "leader_follower", true,
       {"formation_gain", "velocity_gain", "leader_feedback"}, make_leader_follower},
      {ControllerType::VirtualStructure, "virtual_structure", true,
       {"formation_gain", "velocity_gain", "leader_feedback", "structure_speed"}, make_virtual_structure},
      {ControllerType::Consensus, "consensus", true, {"formation_gain", "velocity_gain", "comm_range", "edges"},
       make_consensus},
      {ControllerType::Distance, "distance", true, {"formation_gain", "velocity_gain", "comm_range", "edges"},
       make_distance},
      {ControllerType::Behavior, "behavior", false,
       {"rho0", "max_accel", "max_speed", "robot_range", "obstacle_range", "velocity_gain", "reference",
        "goal_weight", "formation_weight", "obstacle_weight", "robot_weight", "noise_weight", "noise_every",
        "goal_slow_radius", "dead_zone", "control_zone", "obstacle_sphere", "obstacle_margin", "robot_sphere",
        "robot_margin"},
       make_behavior},
  };
  return table;
}

const Strategy& strategy(ControllerType type) {
  for (const Strategy& s : strategies())
    if (s.type == type) return s;
  return strategies().front();
}

std::vector<std::string> controller_keys(ControllerType type) {
  const Strategy& s = strategy(type);
  std::vector<std::string> keys = {"type"};
  if (s.shared_keys)
    keys.insert(keys.end(), {"alpha", "beta", "rho0", "sigma", "damping", "max_accel", "max_speed", "obstacle_force",
                             "goal_gain", "robot_repulsion", "robot_range", "obstacle_repulsion", "obstacle_range"});
  keys.insert(keys.end(), s.keys.begin(), s.keys.end());
  return keys;
}

}  // namespace detail
}  // namespace formation
