// The JSON writers of a run's world.json and summary.json, apart from the run loop
// (src/run.cpp): the world as compiled, every shape resolved (docs/rooms.md), and the
// summary's metrics.
#include <formation/run.hpp>

#include "output.hpp"
#include "run_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace formation {

namespace {

// Appends a key known to be new (robot names are unique) to an ordered JSON object in
// O(1): operator[] searches the keys linearly, which made 100,000 robots take seconds.
void append_unique(nlohmann::ordered_json& object, const std::string& key, nlohmann::ordered_json value) {
  auto& items = static_cast<std::vector<std::pair<const std::string, nlohmann::ordered_json>>&>(
      object.get_ref<nlohmann::ordered_json::object_t&>());
  items.emplace_back(key, std::move(value));
}

}  // namespace

namespace {
nlohmann::ordered_json sensing_json(const SensingSpec& s) {
  return {{"range", std::isfinite(s.range) ? nlohmann::ordered_json(s.range) : nlohmann::ordered_json(nullptr)},
          {"noise", {{"position", s.position_noise}, {"velocity", s.velocity_noise}}},
          {"delay", s.delay}};
}
}  // namespace

std::string world_json(const World& w) {
  using nlohmann::ordered_json;
  auto vec = [](const Vec2& v) { return ordered_json::array({v.x(), v.y()}); };
  const ControllerParams& c = w.controller;
  ordered_json j;
  j["name"] = w.name;
  j["source"] = w.source;
  if (!w.overrides.empty()) j["overrides"] = w.overrides;
  j["seed"] = w.seed;
  j["time"] = {{"dt", w.time.dt}, {"duration", w.time.duration}, {"steps", w.time.steps},
               {"stop_at_goal", w.time.stop_at_goal}};
  j["arena"] = w.arena ? ordered_json{{"min", vec(w.arena->min)}, {"max", vec(w.arena->max)}} : ordered_json(nullptr);
  j["controller"] = {{"type", controller_name(c)},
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
  if (c.type == ControllerType::Plugin) {
    ordered_json& k = j["controller"];
    k.erase("robot_attraction");
    for (const auto& kv : c.params.values()) std::visit([&](const auto& x) { k[kv.first] = x; }, kv.second);
  } else if (c.type != ControllerType::Apf) {
    const StrategyParams& p = c.strategy;
    ordered_json& k = j["controller"];
    k.erase("robot_attraction");
    if (c.type == ControllerType::Behavior) {
      for (const char* drop : {"obstacle_force", "sigma", "damping", "goal_gain", "robot_repulsion", "obstacle_repulsion"})
        k.erase(drop);
      k["reference"] = p.reference == BehaviorReference::Leader ? "leader" : "unit_center";
      k["velocity_gain"] = p.velocity_gain;
      for (const auto& [name, v] : {std::pair<const char*, double>{"goal_weight", p.goal_weight},
                                    {"formation_weight", p.formation_weight}, {"obstacle_weight", p.obstacle_weight},
                                    {"robot_weight", p.robot_weight}, {"noise_weight", p.noise_weight},
                                    {"goal_slow_radius", p.goal_slow_radius}, {"dead_zone", p.dead_zone},
                                    {"control_zone", p.control_zone}, {"obstacle_sphere", p.obstacle_sphere},
                                    {"obstacle_margin", p.obstacle_margin}, {"robot_sphere", p.robot_sphere},
                                    {"robot_margin", p.robot_margin}})
        k[name] = v;
      k["noise_every"] = p.noise_every;
    } else {
      k["formation_gain"] = p.formation_gain;
      k["velocity_gain"] = p.velocity_gain;
      if (c.type == ControllerType::LeaderFollower || c.type == ControllerType::VirtualStructure)
        k["leader_feedback"] = p.leader_feedback;
      if (c.type == ControllerType::VirtualStructure) k["structure_speed"] = p.structure_speed;
      if (c.type == ControllerType::Consensus || c.type == ControllerType::Distance) {
        k["comm_range"] = std::isfinite(p.comm_range) ? ordered_json(p.comm_range) : ordered_json(nullptr);
        if (p.edges) {
          ordered_json edges = ordered_json::array();
          for (const auto& [a, b] : *p.edges) edges.push_back({w.robots[a].name, w.robots[b].name});
          k["edges"] = edges;
        }
      }
    }
  }
  if (w.formation) {
    const FormationSpec& f = *w.formation;
    ordered_json slots = ordered_json::object();
    for (std::size_t i = 0; i < w.robots.size(); ++i) append_unique(slots, w.robots[i].name, vec(f.slots[i]));
    j["formation"] = {{"shape", f.shape},
                      {"spacing", f.shape == "offsets" ? ordered_json(nullptr) : ordered_json(f.spacing)},
                      {"slots", slots},
                      {"orientation", f.angle ? ordered_json(*f.angle * 180.0 / 3.14159265358979323846) : ordered_json("heading")},
                      {"heading_filter", f.heading_filter},
                      {"heading_min_speed", f.heading_min_speed},
                      {"formed_tolerance", f.formed_tolerance}};
  }
  {
    const StallSpec& st = w.stall;
    const char* esc = st.escape == Escape::None ? "none" : st.escape == Escape::RandomWalk ? "random_walk" : "virtual_obstacle";
    j["stall"] = {{"speed", st.speed}, {"time", st.time}, {"escape", esc}};
    if (st.escape == Escape::RandomWalk) {
      j["stall"]["walk_distance"] = st.walk_distance;
      j["stall"]["walk_time"] = st.walk_time;
    } else if (st.escape == Escape::VirtualObstacle) {
      j["stall"]["obstacle_radius"] = st.obstacle_radius;
      j["stall"]["obstacle_range"] = st.obstacle_range;
      j["stall"]["obstacle_repulsion"] = st.obstacle_repulsion;
      j["stall"]["obstacle_angle"] = st.obstacle_angle * 180.0 / 3.14159265358979323846;
    }
    if (st.escape != Escape::None) j["stall"]["max_escapes"] = st.max_escapes;
  }
  j["goal"] = {{"position", vec(w.goal.position)}, {"tolerance", w.goal.tolerance}};
  if (!w.goal.waypoints.empty()) {
    // With a plan, the path it found at load (docs/paths.md).
    ordered_json points = ordered_json::array();
    for (const Vec2& p : w.goal.waypoints) points.push_back(vec(p));
    j["goal"]["waypoints"] = points;
    j["goal"]["lookahead"] = w.goal.lookahead;
  }
  if (w.plan) {
    ordered_json plan = {{"type", plan_type_name(w.plan->type)}, {"resolution", w.plan->resolution}};
    if (w.plan->clearance) plan["clearance"] = *w.plan->clearance;
    else plan["clearance"] = "auto";
    plan["clearance_used"] = w.planned.clearance;
    plan["narrowed"] = w.planned.narrowed;
    plan["replan"] = w.plan->replan;
    j["plan"] = plan;
  }
  ordered_json robots = ordered_json::array();
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    const Robot& r = w.robots[i];
    robots.push_back({{"name", r.name}, {"leader", i == w.leader}, {"position", vec(r.position)},
                      {"velocity", vec(r.velocity)}, {"radius", r.radius}, {"mass", r.mass}});
    if (r.model.heading()) {
      const RobotModel& m = r.model;
      ordered_json model = {{"type", model_type_name(m.type)}};
      if (!m.preset.empty()) model["preset"] = m.preset;
      model["control_point"] = m.control_point;
      model["max_speed"] = m.max_speed;
      model["max_angular_speed"] = m.max_angular_speed;
      model["max_linear_accel"] = m.max_linear_accel;
      model["max_angular_accel"] = m.max_angular_accel;
      model["reverse"] = m.reverse;
      if (m.type == ModelType::DifferentialDrive) {
        model["wheel_radius"] = m.wheel_radius;
        model["wheel_base"] = m.wheel_base;
        model["max_wheel_speed"] = m.max_wheel_speed;
        model["max_wheel_accel"] = m.max_wheel_accel;
        model["wheel_saturation"] = wheel_saturation_name(m.wheel_saturation);
      }
      robots.back()["model"] = model;
      robots.back()["heading"] = r.heading * 180.0 / 3.14159265358979323846;  // degrees, as written
    } else {
      robots.back()["model"] = {{"type", "double_integrator"}};
    }
    if (i < w.sensing.size() && !w.sensing[i].ideal()) robots.back()["sensing"] = sensing_json(w.sensing[i]);
  }
  j["robots"] = robots;
  ordered_json obstacles = ordered_json::array();
  for (const Obstacle& o : w.obstacles) {
    if (o.shape == ShapeKind::Map) continue;  // the map block below stands for its components
    if (o.disc()) {
      obstacles.push_back({{"name", o.name}, {"position", vec(o.position)}, {"radius", o.radius}});
    } else {
      // The shape resolved (docs/rooms.md): world coordinates at the start.
      ordered_json x = {{"name", o.name}, {"shape", shape_name(o.shape)}, {"position", vec(o.position)}};
      ordered_json pts = ordered_json::array();
      if (o.shape == ShapeKind::Wall) {
        pts.push_back(vec(o.position + o.capsules.front().a));
        for (const Capsule& c : o.capsules) pts.push_back(vec(o.position + c.b));
        x["points"] = pts;
        x["thickness"] = o.thickness;
      } else {
        for (const Vec2& v : o.outline) pts.push_back(vec(o.position + v));
        if (o.shape == ShapeKind::Box) {
          x["size"] = {(o.outline[1] - o.outline[0]).norm(), (o.outline[2] - o.outline[1]).norm()};
          x["angle"] = o.angle * 180.0 / 3.14159265358979323846;
        }
        x["vertices"] = pts;  // counter-clockwise
        x["convex_pieces"] = o.pieces.size();
      }
      obstacles.push_back(x);
    }
    if (o.dynamic) {
      obstacles.back()["velocity"] = vec(o.velocity);
      obstacles.back()["present_at_start"] = o.present_at_start;
    }
  }
  if (w.safety.type != SafetyType::None) {
    const SafetySpec& k = w.safety;
    if (k.type == SafetyType::Cbf)
      j["safety"] = {{"type", safety_type_name(k.type)}, {"gain", k.gain}, {"margin", k.margin}, {"range", k.range}};
    else
      j["safety"] = {{"type", safety_type_name(k.type)},          {"time_horizon", k.time_horizon},
                     {"time_horizon_obstacle", k.time_horizon_obstacle}, {"neighbor_dist", k.neighbor_dist},
                     {"max_neighbors", k.max_neighbors}, {"margin", k.margin}};
  }
  j["obstacles"] = obstacles;
  if (w.map) {
    const OccupancyMap& m = *w.map;
    // The image's absolute path: a run folder's page (formation view) finds it from any
    // working folder, as the path the world gave, relative to where the run started, did not.
    std::error_code ec;
    const std::filesystem::path image = std::filesystem::absolute(m.image, ec);
    j["map"] = {{"image", ec ? m.image : image.lexically_normal().string()},
                {"resolution", m.resolution},
                {"origin", vec(m.origin)},
                {"width", m.width},
                {"height", m.height},
                {"occupied_thresh", m.occupied_thresh},
                {"free_thresh", m.free_thresh},
                {"negate", m.negate ? 1 : 0},
                {"unknown", m.unknown_occupied ? "occupied" : "free"},
                {"occupied_cells", m.occupied},
                {"components", m.components},
                {"rectangles", m.rectangles}};
  }
  if (w.arena && w.arena->walls) j["arena"]["wall_thickness"] = w.arena->wall_thickness;
  j["record_every"] = w.record_every;
  {
    const CommunicationSpec& c = w.communication;
    const StrategyParams& p = w.controller.strategy;
    ordered_json k;
    k["modelled"] = c.modelled;
    k["range"] = std::isfinite(p.comm_range) ? ordered_json(p.comm_range) : ordered_json(nullptr);
    if (p.edges) {
      ordered_json edges = ordered_json::array();
      for (const auto& [a, b] : *p.edges) edges.push_back({w.robots[a].name, w.robots[b].name});
      k["edges"] = edges;
    }
    k["delay"] = c.delay;
    k["forget"] = c.forget;
    if (c.loss_model == LossModel::Bernoulli) k["loss"] = c.loss;
    if (c.loss_model == LossModel::Burst)
      k["burst"] = {{"p_good_bad", c.p_good_bad}, {"p_bad_good", c.p_bad_good}, {"loss_bad", c.loss_bad}};
    j["communication"] = k;
  }
  j["leadership"] = {{"succession", succession_name(w.succession)}};
  ordered_json events = ordered_json::array();
  for (const Event& e : w.events) {
    ordered_json x = {{"at", e.at}, {"step", e.step}};
    switch (e.kind) {
      case EventKind::Fail:
        x["fail"] = w.robots[e.robot].name;
        x["mode"] = fail_mode_name(e.mode);
        break;
      case EventKind::Goal: x["goal"] = vec(e.value); break;
      case EventKind::Push: x["push"] = {{"robot", w.robots[e.robot].name}, {"impulse", vec(e.value)}}; break;
      case EventKind::Sensor: x["sensor"] = sensing_json(e.sensing); x["sensor"]["robot"] = w.robots[e.robot].name; break;
      case EventKind::AddObstacle: x["add_obstacle"] = w.obstacles[e.obstacle].name; break;
      case EventKind::RemoveObstacle: x["remove_obstacle"] = w.obstacles[e.obstacle].name; break;
      case EventKind::LinkDown: x["link_down"] = {w.robots[e.robot].name, w.robots[e.other].name}; break;
      case EventKind::LinkUp: x["link_up"] = {w.robots[e.robot].name, w.robots[e.other].name}; break;
    }
    events.push_back(x);
  }
  j["events"] = events;
  return j.dump(2) + "\n";
}

std::string summary_json(const Summary& s) {
  using nlohmann::ordered_json;
  auto opt = [](const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); };
  ordered_json j;
  j["world"] = s.world;
  j["controller"] = s.controller;
  j["steps"] = s.steps;
  j["sim_time"] = s.sim_time;
  j["dt"] = s.dt;
  j["reached_goal"] = s.reached_goal;
  j["at_goal_at_end"] = s.at_goal_at_end;
  j["time_to_goal"] = opt(s.time_to_goal);
  j["final_goal_distance"] = s.final_goal_distance;
  j["leader_at_end"] = s.leader_at_end;
  j["collision_free"] = s.contacts_robot_robot + s.contacts_robot_obstacle == 0;
  j["contacts"] = {{"robot_robot", s.contacts_robot_robot}, {"robot_obstacle", s.contacts_robot_obstacle}};
  j["min_clearance"] = {{"robot_robot", opt(s.min_clearance_robot_robot)},
                        {"robot_obstacle", opt(s.min_clearance_robot_obstacle)}};
  ordered_json paths = ordered_json::object();
  for (const auto& [name, len] : s.path_length) append_unique(paths, name, len);
  j["path_length"] = paths;
  j["max_follower_distance"] = opt(s.max_follower_distance);
  j["path_length_total"] = s.path_length_total;
  j["control_effort"] = s.control_effort;
  if (s.formation) {
    const FormationSummary& f = *s.formation;
    ordered_json reformed = ordered_json::array();
    for (const auto& [at, duration] : f.reformed) reformed.push_back({{"at", at}, {"duration", duration}});
    j["formation"] = {{"shape", f.shape},
                      {"formed_at", opt(f.formed_at)},
                      {"shape_error",
                       {{"final", f.shape_error_final},
                        {"max_after_formed", opt(f.shape_error_max_after_formed)},
                        {"mean", f.shape_error_mean}}},
                      {"tracking_error_final", f.tracking_error_final},
                      {"reformed", reformed}};
  }
  if (s.stall)
    j["stall"] = {{"at", s.stall->at},
                  {"position", ordered_json::array({s.stall->position.x(), s.stall->position.y()})},
                  {"stalls", s.stall->stalls},
                  {"escapes", s.stall->escapes}};
  else
    j["stall"] = nullptr;
  ordered_json held = ordered_json::array();
  for (const RobotStall& r : s.robot_stalls)
    held.push_back({{"robot", r.robot}, {"at", r.at}, {"position", ordered_json::array({r.position.x(), r.position.y()})}});
  j["robot_stalls"] = held;
  ordered_json events = ordered_json::array();
  for (const EventSummary& e : s.events)
    events.push_back({{"at", e.at}, {"event", e.event}, {"subject", e.subject}, {"detail", e.detail},
                      {"recovered_at", opt(e.recovered_at)}, {"worst_shape_error", opt(e.worst_shape_error)}});
  j["events"] = events;
  ordered_json models = ordered_json::object();
  for (const ModelSummary& m : s.models) {
    ordered_json one = {{"robots", m.robots}};
    if (m.type != "double_integrator") {
      const Saturation& k = m.saturated;
      one["saturated"] = {{"linear_accel", k.linear_accel}, {"angular_accel", k.angular_accel}, {"speed", k.speed},
                          {"angular_speed", k.angular_speed}};
      if (m.type == "differential_drive") {
        one["saturated"]["wheel_speed"] = k.wheel_speed;
        one["saturated"]["wheel_accel"] = k.wheel_accel;
      }
    }
    models[m.type] = one;
  }
  j["models"] = models;
  if (s.safety) {
    const SafetySummary& k = *s.safety;
    j["safety"] = {{"type", k.type},
                   {"interventions", k.interventions},
                   {"infeasible", k.infeasible},
                   {"max_correction", k.max_correction},
                   {"min_barrier", opt(k.min_barrier)},
                   {"over_max_accel", k.over_max_accel}};
  } else {
    j["safety"] = nullptr;
  }
  j["network"] = {{"lambda2_min", s.network.lambda2_min},
                  {"components_max", s.network.components_max},
                  {"longest_disconnected", s.network.longest_disconnected},
                  {"first_disconnected_at", opt(s.network.first_disconnected_at)},
                  {"connected_at_end", s.network.connected_at_end}};
  if (s.plan) {
    const PathSummary& p = *s.plan;
    ordered_json block = {{"type", p.type}, {"length", p.length}, {"waypoints", p.waypoints}};
    if (p.clearance) {
      block["clearance"] = *p.clearance;
      block["narrowed"] = p.narrowed;
      block["cells"] = p.cells;
    }
    block["replans"] = p.replans;
    block["replans_failed"] = p.replans_failed;
    j["plan"] = block;
  }
  j["wall_seconds"] = s.wall_seconds;
  j["steps_per_second"] = s.steps_per_second;
  // Wall-clock figures beyond the run's own (docs/outputs.md): sweeps and pages leave them out.
  if (s.plan) j["timing"] = {{"plan_wall_seconds", s.plan->seconds}};
  j["expect"] = {{"passed", s.expect_passed}, {"failures", s.expect_failures}};
  return j.dump(2) + "\n";
}

}  // namespace formation
