#pragma once
// The strategies: one source file each, one row each in the table of registry.cpp.
// Adding a strategy: a file defining its factory, its ControllerType, and one row.

#include <formation/controller.hpp>

#include <memory>
#include <string>
#include <vector>

namespace formation::detail {

using Factory = std::unique_ptr<Controller> (*)(const World&);

struct Strategy {
  ControllerType type;
  const char* name;                // controller.type
  bool shared_keys;                // reads docs/model.md's shared keys (goal_gain, damping, repulsion ...)
  std::vector<std::string> keys;   // its own keys, beyond the shared ones
  Factory make;
};

// Every strategy, in the order `controller.type` lists them.
const std::vector<Strategy>& strategies();
const Strategy& strategy(ControllerType type);
// The controller keys `type` reads: `type`, the shared ones if it takes them, and its own.
std::vector<std::string> controller_keys(ControllerType type);

std::unique_ptr<Controller> make_apf(const World& w);
std::unique_ptr<Controller> make_leader_follower(const World& w);
std::unique_ptr<Controller> make_virtual_structure(const World& w);
std::unique_ptr<Controller> make_consensus(const World& w);
std::unique_ptr<Controller> make_distance(const World& w);
std::unique_ptr<Controller> make_behavior(const World& w);
// A registered plug-in (plugin.cpp), named by world.controller.plugin.
std::unique_ptr<Controller> make_plugin(const World& w);

}  // namespace formation::detail
