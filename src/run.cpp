#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/simulation.hpp>

#include "metrics.hpp"
#include "output.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <memory>

namespace formation {
namespace {

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// The Simulation refuses a non-finite start, so each state is checked once, after its step.
void check_state(const World& w, const State& s) {
  for (std::size_t i = 0; i < w.robots.size(); ++i)
    if (!finite(s.position[i]) || !finite(s.velocity[i]))
      throw SimulationError("non-finite position or velocity of robot '" + w.robots[i].name + "' at step " +
                            std::to_string(s.step));
}

void check_commands(const World& w, const State& s, const std::vector<Vec2>& u) {
  for (std::size_t i = 0; i < w.robots.size(); ++i)
    if (!finite(u[i]))
      throw SimulationError("non-finite command for robot '" + w.robots[i].name + "' at step " +
                            std::to_string(s.step));
}

}  // namespace

Summary run_world(const World& world, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<detail::OutputDir> out;
  std::unique_ptr<detail::TrajectoryWriter> trajectory;
  std::unique_ptr<detail::ClearanceWriter> clearance_rows;
  std::FILE* summary_file = nullptr;
  std::FILE* contacts_file = nullptr;
  if (!options.out_dir.empty()) {
    out = std::make_unique<detail::OutputDir>(options.out_dir, options.force);
    summary_file = out->open("summary.json");
    const std::string compiled = world_json(world);
    std::fwrite(compiled.data(), 1, compiled.size(), out->open("world.json"));
    trajectory = std::make_unique<detail::TrajectoryWriter>(out->open("trajectory.csv"), world);
    contacts_file = out->open("contacts.csv");
    clearance_rows = std::make_unique<detail::ClearanceWriter>(out->open("clearances.csv"));
  }

  Simulation sim(world);
  Controller controller(world);
  detail::Metrics metrics(world);
  std::vector<Vec2> u;
  Clearances clearances;
  const std::int64_t planned = world.time.steps;

  for (;;) {
    const State& s = sim.state();
    controller.compute(s, u, &clearances);
    check_commands(world, s, u);
    metrics.observe(s, clearances);
    const bool done = s.step == planned || (world.time.stop_at_goal && metrics.leader_at_goal(s));
    if (trajectory && (done || s.step % world.record_every == 0)) {
      trajectory->write(s, u);
      clearance_rows->write(s, clearances);
    }
    if (options.observe) options.observe(s, done);
    if (done) break;
    metrics.applied(u);
    sim.step(u);
    check_state(world, sim.state());
    if (options.progress) options.progress(sim.state().step, planned);
    if (options.cancelled && options.cancelled())
      throw RunCancelled("stopped at step " + std::to_string(sim.state().step) + " of " + std::to_string(planned));
  }
  sim.detect_contacts();

  Summary summary = metrics.finish(sim.state(), sim.contacts());
  detail::evaluate_expectations(world, sim.contacts(), summary);
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.steps_per_second = summary.wall_seconds > 0 ? static_cast<double>(summary.steps) / summary.wall_seconds : 0;

  if (out) {
    const std::string json = summary_json(summary);
    std::fwrite(json.data(), 1, json.size(), summary_file);
    const std::string contacts = detail::contacts_csv(world, sim.contacts());
    std::fwrite(contacts.data(), 1, contacts.size(), contacts_file);
    out->commit();
  }
  return summary;
}

std::string world_json(const World& w) {
  using nlohmann::ordered_json;
  auto vec = [](const Vec2& v) { return ordered_json::array({v.x(), v.y()}); };
  const ControllerParams& c = w.controller;
  ordered_json j;
  j["name"] = w.name;
  j["source"] = w.source;
  j["seed"] = w.seed;
  j["time"] = {{"dt", w.time.dt}, {"duration", w.time.duration}, {"steps", w.time.steps},
               {"stop_at_goal", w.time.stop_at_goal}};
  j["arena"] = w.arena ? ordered_json{{"min", vec(w.arena->min)}, {"max", vec(w.arena->max)}} : ordered_json(nullptr);
  j["controller"] = {{"type", "apf"},
                     {"obstacle_force", c.obstacle_force == ObstacleForce::Paper ? "paper" : "gradient"},
                     {"sigma", c.sigma},
                     {"damping", c.damping},
                     {"max_accel", c.max_accel},
                     {"max_speed", c.max_speed},
                     {"goal_gain", c.goal_gain},
                     {"robot_attraction", c.robot_attraction},
                     {"robot_repulsion", c.robot_repulsion},
                     {"robot_range", c.robot_range},
                     {"obstacle_repulsion", c.obstacle_repulsion},
                     {"obstacle_range", c.obstacle_range}};
  j["goal"] = {{"position", vec(w.goal.position)}, {"tolerance", w.goal.tolerance}};
  ordered_json robots = ordered_json::array();
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    const Robot& r = w.robots[i];
    robots.push_back({{"name", r.name}, {"leader", i == w.leader}, {"position", vec(r.position)},
                      {"velocity", vec(r.velocity)}, {"radius", r.radius}, {"mass", r.mass}});
  }
  j["robots"] = robots;
  ordered_json obstacles = ordered_json::array();
  for (const Obstacle& o : w.obstacles)
    obstacles.push_back({{"name", o.name}, {"position", vec(o.position)}, {"radius", o.radius}});
  j["obstacles"] = obstacles;
  j["record_every"] = w.record_every;
  return j.dump(2) + "\n";
}

std::string summary_json(const Summary& s) {
  using nlohmann::ordered_json;
  auto opt = [](const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); };
  ordered_json j;
  j["world"] = s.world;
  j["steps"] = s.steps;
  j["sim_time"] = s.sim_time;
  j["dt"] = s.dt;
  j["reached_goal"] = s.reached_goal;
  j["time_to_goal"] = opt(s.time_to_goal);
  j["final_goal_distance"] = s.final_goal_distance;
  j["collision_free"] = s.contacts_robot_robot + s.contacts_robot_obstacle == 0;
  j["contacts"] = {{"robot_robot", s.contacts_robot_robot}, {"robot_obstacle", s.contacts_robot_obstacle}};
  j["min_clearance"] = {{"robot_robot", opt(s.min_clearance_robot_robot)},
                        {"robot_obstacle", opt(s.min_clearance_robot_obstacle)}};
  ordered_json paths = ordered_json::object();
  for (const auto& [name, len] : s.path_length) paths[name] = len;
  j["path_length"] = paths;
  j["max_follower_distance"] = opt(s.max_follower_distance);
  j["control_effort"] = s.control_effort;
  j["wall_seconds"] = s.wall_seconds;
  j["steps_per_second"] = s.steps_per_second;
  j["expect"] = {{"passed", s.expect_passed}, {"failures", s.expect_failures}};
  return j.dump(2) + "\n";
}

}  // namespace formation
