// Stage one of loading: YAML text -> WorldSpec, checking structure, keys and types.
#include <formation/world_loader.hpp>

#include "world_spec.hpp"
#include "loader/expect_block.hpp"
#include "loader/map_block.hpp"
#include "loader/model_block.hpp"
#include "loader/path_block.hpp"
#include "loader/safety_block.hpp"
#include "loader/shape_block.hpp"
#include "loader/reader.hpp"

#include <formation/plugin.hpp>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <filesystem>
#include <unistd.h>
#include <initializer_list>
#include <map>
#include <set>
#include <istream>
#include <sstream>
#include <streambuf>

namespace formation {

namespace {

// One readable line of bounded length: control characters as \xNN (a newline as \n), and
// a long text cut in its middle, so that its end (what was expected) stays.
std::string printable(const std::string& text, std::size_t most) {
  std::string out;
  for (unsigned char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (out.size() <= most) return out;
  const std::size_t tail = most / 3;
  return out.substr(0, most - tail - 3) + "..." + out.substr(out.size() - tail);
}

}  // namespace

LoadError::LoadError(std::string file, int line, int column, std::string message)
    : std::runtime_error(printable(file, 200) + ":" + std::to_string(line) + ":" + std::to_string(column) +
                         ": error: " + printable(message, 400)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(printable(message, 400)) {}

namespace detail {

std::string yaml_problem(const YAML::Exception& e) {
  // yaml-cpp 0.7 gives its depth limit the message "bad file".
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e))
    return "not valid YAML here: lists or mappings nest " + std::to_string(deep->depth()) +
           " deep, deeper than yaml-cpp reads";
  return "not valid YAML: " + e.msg;
}

void fail(const std::string& file, Loc at, const std::string& message) {
  if (at.origin) throw LoadError("--set " + at.origin->argument, at.line + 1, at.col + 1, message);
  throw LoadError(file, at.line + 1, at.col + 1, message);
}

std::string warning_text(const std::string& file, Loc at, const std::string& message) {
  return printable(at.origin ? "--set " + at.origin->argument : file, 200) + ":" + std::to_string(at.line + 1) + ":" +
         std::to_string(at.col + 1) + ": warning: " + printable(message, 400);
}

namespace {

class Parser : public Reader {
 public:
  using Reader::Reader;

  void parse(const YAML::Node& root, WorldSpec& w) const {
    w.root = loc(root);
    // A sweep file (base:, vary:) given where a world belongs: say what it is, at its base key.
    if (root.IsMap() && root["base"] && (root["vary"] || root["trials"]) && !root["robots"])
      for (const auto& kv : root)
        if (kv.first.IsScalar() && kv.first.Scalar() == "base")
          error(kv.first, "this is a sweep file (it has 'base' and '" + std::string(root["vary"] ? "vary" : "trials") +
                              "'), not a world: run it with `formation sweep " + file_ + "`");
    // A ROS map_server map file (image:, resolution:, origin:) given where a world belongs.
    if (root.IsMap() && root["image"] && root["resolution"] && !root["robots"])
      for (const auto& kv : root)
        if (kv.first.IsScalar() && kv.first.Scalar() == "image")
          error(kv.first, "this is a ROS map_server map file (image, resolution, origin), not a world: name it in a "
                          "world's map key, `map: " + file_ + "` (docs/rooms.md)");
    for (auto& [key, v] : keys(root, "the world", schema_keys("world"))) {
      if (key == "name") set(w.name, v, [&](auto& n) { return name(n, "name"); });
      else if (key == "seed") set(w.seed, v, [&](auto& n) { return integer(n, "seed"); });
      else if (key == "time") parse_time(v, w);
      else if (key == "arena") parse_arena(v, w);
      else if (key == "controller") parse_controller(v, w);
      else if (key == "goal") parse_goal(v, w);
      else if (key == "formation") parse_formation(v, w);
      else if (key == "stall") parse_stall(v, w);
      else if (key == "events") parse_events(v, w);
      else if (key == "communication") parse_communication(v, w);
      else if (key == "sensing") parse_sensing(v, "sensing", w.sensing, true);
      else if (key == "leadership") {
        for (auto& [k, x] : keys(v, "leadership", schema_keys("leadership")))
          if (k == "succession") set(w.succession, x, [&](auto& n) { return string(n, "leadership.succession"); });
      }
      else if (key == "robot_defaults") parse_defaults(v, w);
      else if (key == "map") parse_map(*this, v, file_, w.map);
      else if (key == "safety") parse_safety(*this, v, w.safety);
      else if (key == "plan") parse_plan(*this, v, w.path);
      else if (key == "robots") {
        w.has_robots = true;
        w.robots_at = loc(v);
        parse_entries(v, "robots", true, w.robots);
      } else if (key == "obstacles") {
        w.obstacles_at = loc(v);
        parse_entries(v, "obstacles", false, w.obstacles);
      } else if (key == "record") {
        for (auto& [k, x] : keys(v, "record", schema_keys("record")))
          if (k == "every") set(w.record_every, x, [&](auto& n) { return integer(n, "record.every"); });
      } else if (key == "expect") {
        parse_expect(*this, v, w);
      }
    }
  }

 private:
  void parse_time(const YAML::Node& v, WorldSpec& w) const {
    w.time_at = loc(v);
    for (auto& [k, x] : keys(v, "time", schema_keys("time"))) {
      if (k == "dt") set(w.dt, x, [&](auto& n) { return number(n, "time.dt"); });
      else if (k == "duration") set(w.duration, x, [&](auto& n) { return number(n, "time.duration"); });
      else set(w.stop_at_goal, x, [&](auto& n) { return boolean(n, "time.stop_at_goal"); });
    }
  }

  void parse_arena(const YAML::Node& v, WorldSpec& w) const {
    w.has_arena = true;
    w.arena_at = loc(v);
    for (auto& [k, x] : keys(v, "arena", schema_keys("arena"))) {
      if (k == "min") set(w.arena_min, x, [&](auto& n) { return vec2(n, "arena.min"); });
      else if (k == "max") set(w.arena_max, x, [&](auto& n) { return vec2(n, "arena.max"); });
      else if (k == "walls") set(w.arena_walls, x, [&](auto& n) { return boolean(n, "arena.walls"); });
      else set(w.arena_wall_thickness, x, [&](auto& n) { return number(n, "arena.wall_thickness"); });
    }
    if (!w.arena_min.set) error(v, "arena needs 'min: [x, y]'");
    if (!w.arena_max.set) error(v, "arena needs 'max: [x, y]'");
  }

  void parse_controller(const YAML::Node& v, WorldSpec& w) const {
    struct Num {
      const char* key;
      Field<double>* field;
    };
    const Num nums[] = {{"alpha", &w.alpha},
                        {"beta", &w.beta},
                        {"rho0", &w.rho0},
                        {"sigma", &w.sigma},
                        {"damping", &w.damping},
                        {"max_accel", &w.max_accel},
                        {"max_speed", &w.max_speed},
                        {"goal_gain", &w.goal_gain},
                        {"robot_attraction", &w.robot_attraction},
                        {"robot_repulsion", &w.robot_repulsion},
                        {"robot_range", &w.robot_range},
                        {"obstacle_repulsion", &w.obstacle_repulsion},
                        {"obstacle_range", &w.obstacle_range},
                        {"formation_gain", &w.formation_gain},
                        {"velocity_gain", &w.velocity_gain},
                        {"leader_feedback", &w.leader_feedback},
                        {"structure_speed", &w.structure_speed},
                        {"comm_range", &w.comm_range},
                        {"goal_weight", &w.goal_weight},
                        {"formation_weight", &w.formation_weight},
                        {"obstacle_weight", &w.obstacle_weight},
                        {"robot_weight", &w.robot_weight},
                        {"noise_weight", &w.noise_weight},
                        {"goal_slow_radius", &w.goal_slow_radius},
                        {"dead_zone", &w.dead_zone},
                        {"control_zone", &w.control_zone},
                        {"obstacle_sphere", &w.obstacle_sphere},
                        {"obstacle_margin", &w.obstacle_margin},
                        {"robot_sphere", &w.robot_sphere},
                        {"robot_margin", &w.robot_margin}};
    const auto places = key_places(v);
    std::vector<const char*> allowed = schema_keys("controller");
    // A plug-in's type brings its own keys, parsed by the kind its schema gives them.
    const ControllerPlugin* plugin = nullptr;
    if (v.IsMap() && v["type"] && v["type"].IsScalar()) {
      const YAML::Node type = v["type"];
      plugin = find_controller_plugin(type.Scalar());
      // An unknown type first: its keys would otherwise be reported as unknown instead.
      const std::vector<std::string> types = controller_types();
      if (std::find(types.begin(), types.end(), type.Scalar()) == types.end())
        error(type, unknown_controller_type(type.Scalar()));
    }
    if (plugin)
      for (const ParamSpec& p : plugin->params) allowed.push_back(p.name.c_str());
    for (auto& [k, x] : keys(v, "controller", allowed)) {
      w.controller_keys.emplace_back(k, places.at(k));
      const ParamSpec* own = nullptr;
      if (plugin)
        for (const ParamSpec& p : plugin->params)
          if (p.name == k) own = &p;
      if (own) {
        const std::string key = "controller." + k;
        PluginValueSpec pv{k, {}, loc(x)};
        switch (own->kind) {
          case ParamSpec::Kind::Number: pv.value = number(x, key); break;
          case ParamSpec::Kind::Integer: pv.value = integer(x, key); break;
          case ParamSpec::Kind::Flag: pv.value = boolean(x, key); break;
          case ParamSpec::Kind::Text: pv.value = string(x, key); break;
        }
        w.plugin_values.push_back(std::move(pv));
      }
      else if (k == "type") set(w.controller_type, x, [&](auto& n) { return string(n, "controller.type"); });
      else if (k == "obstacle_force")
        set(w.obstacle_force, x, [&](auto& n) { return string(n, "controller.obstacle_force"); });
      else if (k == "reference") set(w.reference, x, [&](auto& n) { return string(n, "controller.reference"); });
      else if (k == "noise_every") set(w.noise_every, x, [&](auto& n) { return integer(n, "controller.noise_every"); });
      else if (k == "edges") {
        w.has_edges = true;
        w.edges_at = loc(x);
        parse_edges(x, "controller.edges", w.edges);
      }
      else {
        const std::string key = "controller." + k;  // a lambda may not capture a structured binding (C++17)
        for (const Num& num : nums)
          if (k == num.key) set(*num.field, x, [&](auto& n) { return number(n, key); });
      }
    }
  }

  void parse_edges(const YAML::Node& v, const std::string& where, std::vector<NamePair>& out) const {
    if (!v.IsSequence()) error(v, where + " must be a list of name pairs such as [[leader, f1], [f1, f2]], got " + kind_of(v));
    for (std::size_t i = 0; i < v.size(); ++i) {
      const YAML::Node e = v[i];
      const std::string key = where + "[" + std::to_string(i) + "]";
      if (!e.IsSequence() || e.size() != 2) error(e, key + " must be a pair of robot names [a, b], got " + kind_of(e));
      out.push_back(NamePair{string(e[0], key + "[0]"), string(e[1], key + "[1]"), loc(e)});
    }
  }

  // {range: m, noise: {position: m, velocity: m/s}, delay: steps}; a sensor event has no delay.
  // A sensor event names its robot in the same mapping (`robot`).
  void parse_sensing(const YAML::Node& v, const std::string& where, SensingBlock& b, bool with_delay,
                     Field<std::string>* robot = nullptr) const {
    b.set = true;
    b.at = loc(v);
    if (v.IsNull() && !robot) return;
    const auto ks = with_delay ? keys(v, where, schema_keys("sensing")) : keys(v, where, schema_keys("sensor"));
    for (auto& [k, x] : ks) {
      const std::string key = where + "." + k;
      if (k == "robot") set(*robot, x, [&](auto& n) { return string(n, key); });
      else if (k == "range") set(b.range, x, [&](auto& n) { return number(n, key); });
      else if (k == "delay") set(b.delay, x, [&](auto& n) { return integer(n, key); });
      else {
        for (auto& [nk, nx] : keys(x, key, schema_keys("noise"))) {
          const std::string nkey = key + "." + nk;
          set(nk == "position" ? b.position_noise : b.velocity_noise, nx, [&](auto& n) { return number(n, nkey); });
        }
      }
    }
  }

  void parse_communication(const YAML::Node& v, WorldSpec& w) const {
    w.has_communication = true;
    w.communication_at = loc(v);
    if (v.IsNull()) return;
    for (auto& [k, x] : keys(v, "communication", schema_keys("communication"))) {
      const std::string key = "communication." + k;
      if (k == "range") set(w.comm_block_range, x, [&](auto& n) { return number(n, key); });
      else if (k == "delay") set(w.comm_delay, x, [&](auto& n) { return integer(n, key); });
      else if (k == "forget") set(w.forget, x, [&](auto& n) { return number(n, key); });
      else if (k == "loss") set(w.loss, x, [&](auto& n) { return number(n, key); });
      else if (k == "edges") {
        w.has_comm_edges = true;
        w.comm_edges_at = loc(x);
        parse_edges(x, key, w.comm_edges);
      } else {
        w.has_burst = true;
        w.burst_at = loc(x);
        for (auto& [bk, bx] : keys(x, key, schema_keys("burst"))) {
          const std::string bkey = key + "." + bk;
          Field<double>& f = bk == "p_good_bad" ? w.p_good_bad : bk == "p_bad_good" ? w.p_bad_good : w.loss_bad;
          set(f, bx, [&](auto& n) { return number(n, bkey); });
        }
      }
    }
  }

  void parse_formation(const YAML::Node& v, WorldSpec& w) const {
    FormationBlock& f = w.formation;
    f.set = true;
    f.at = loc(v);
    for (auto& [k, x] : keys(v, "formation", schema_keys("formation"))) {
      const std::string key = "formation." + k;
      if (k == "shape") set(f.shape, x, [&](auto& n) { return string(n, key); });
      else if (k == "spacing") set(f.spacing, x, [&](auto& n) { return number(n, key); });
      else if (k == "heading_filter") set(f.heading_filter, x, [&](auto& n) { return number(n, key); });
      else if (k == "heading_min_speed") set(f.heading_min_speed, x, [&](auto& n) { return number(n, key); });
      else if (k == "formed_tolerance") set(f.formed_tolerance, x, [&](auto& n) { return number(n, key); });
      else if (k == "orientation") {
        if (x.IsScalar() && x.Scalar() == "heading") set(f.orientation_text, x, [&](auto& n) { return n.Scalar(); });
        else if (x.IsScalar() && !x.Scalar().empty() && (std::isdigit(static_cast<unsigned char>(x.Scalar()[0])) ||
                                                        x.Scalar()[0] == '-' || x.Scalar()[0] == '+' || x.Scalar()[0] == '.'))
          set(f.orientation_deg, x, [&](auto& n) { return degrees(n, key); });
        else error(x, key + " must be 'heading' or a fixed angle in degrees, got " + kind_of(x));
      } else {
        f.has_offsets = true;
        f.offsets_at = loc(x);
        for (auto& [name, off] : keys_any(x, key)) f.offsets.push_back(NamedVec{name, vec2(off, key + "." + name), loc(off)});
      }
    }
  }

  void parse_stall(const YAML::Node& v, WorldSpec& w) const {
    StallBlock& st = w.stall;
    st.at = loc(v);
    const auto places = key_places(v);
    for (auto& [k, x] : keys(v, "stall", schema_keys("stall"))) {
      const std::string key = "stall." + k;
      st.keys.emplace_back(k, places.at(k));
      if (k == "escape") set(st.escape, x, [&](auto& n) { return string(n, key); });
      else if (k == "max_escapes") set(st.max_escapes, x, [&](auto& n) { return integer(n, key); });
      else {
        Field<double>* f = k == "speed" ? &st.speed
                           : k == "time" ? &st.time
                           : k == "walk_distance" ? &st.walk_distance
                           : k == "walk_time" ? &st.walk_time
                           : k == "obstacle_radius" ? &st.obstacle_radius
                           : k == "obstacle_range" ? &st.obstacle_range
                           : k == "obstacle_angle" ? &st.obstacle_angle
                                                   : &st.obstacle_repulsion;
        set(*f, x, [&](auto& n) { return number(n, key); });
      }
    }
  }

  // events: [{at: S, fail: NAME, mode: stop}, {at: S, goal: [x, y]}, {at: S, push: {robot: NAME, impulse: [x, y]}}]
  void parse_events(const YAML::Node& v, WorldSpec& w) const {
    w.events_at = loc(v);
    if (v.IsNull()) return;
    if (!v.IsSequence()) error(v, "events must be a list such as [{at: 20, fail: follower1, mode: stop}], got " + kind_of(v));
    for (std::size_t i = 0; i < v.size(); ++i) {
      const YAML::Node e = v[i];
      const std::string where = "events[" + std::to_string(i) + "]";
      EventSpec ev;
      ev.at = loc(e);
      for (auto& [k, x] : keys(e, where, schema_keys("events[]"))) {
        const std::string key = where + "." + k;
        if (k == "at") {
          set(ev.time, x, [&](auto& n) { return number(n, key); });
          continue;
        }
        if (k == "mode") {
          set(ev.mode, x, [&](auto& n) { return string(n, key); });
          continue;
        }
        if (!ev.kind.empty()) error(x, where + " gives two events ('" + ev.kind + "' and '" + k + "'); make them two entries");
        ev.kind = k;
        ev.kind_at = loc(x);
        if (k == "fail" || k == "remove_obstacle") set(ev.robot, x, [&](auto& n) { return string(n, key); });
        else if (k == "add_obstacle") {
          if (!x.IsMap()) error(x, key + " must be a mapping such as {name: box, position: [x, y], radius: 1}, got " + kind_of(x));
          parse_body(x, key, false, ev.obstacle);
          if (!ev.obstacle.name.set) error(x, key + " needs 'name' (remove_obstacle refers to it)");
        }
        else if (k == "goal") set(ev.value, x, [&](auto& n) { return vec2(n, key); });
        else if (k == "link_down" || k == "link_up") {
          if (!x.IsSequence() || x.size() != 2) error(x, key + " must be a pair of robot names [a, b], got " + kind_of(x));
          set(ev.robot, x[0], [&](auto& n) { return string(n, key + "[0]"); });
          set(ev.other, x[1], [&](auto& n) { return string(n, key + "[1]"); });
        } else if (k == "sensor") {
          parse_sensing(x, key, ev.sensing, false, &ev.robot);
          if (!ev.robot.set) error(x, key + " needs 'robot: NAME'");
          if (!ev.sensing.range.set && !ev.sensing.position_noise.set && !ev.sensing.velocity_noise.set)
            error(x, key + " changes nothing: give 'range' or 'noise'");
        } else {
          for (auto& [pk, px] : keys(x, key, schema_keys("push"))) {
            if (pk == "robot") set(ev.robot, px, [&](auto& n) { return string(n, key + ".robot"); });
            else set(ev.value, px, [&](auto& n) { return vec2(n, key + ".impulse"); });
          }
          if (!ev.robot.set) error(x, key + " needs 'robot: NAME'");
          if (!ev.value.set) error(x, key + " needs 'impulse: [x, y]' (N s)");
        }
      }
      if (!ev.time.set) error(e, where + " needs 'at: SECONDS'");
      if (ev.kind.empty()) error(e, where + " needs one event: fail, goal, push, link_down, link_up, sensor, add_obstacle or remove_obstacle");
      if (ev.mode.set && ev.kind != "fail") fail(file_, ev.mode.at, where + ".mode is only for 'fail' events");
      w.events.push_back(std::move(ev));
    }
  }

  // A mapping of free names (such as robot names), each once.
  std::vector<std::pair<std::string, YAML::Node>> keys_any(const YAML::Node& map, const std::string& where) const {
    if (!map.IsMap()) error(map, where + " must be a mapping of robot names to [x, y], got " + kind_of(map));
    std::vector<std::pair<std::string, YAML::Node>> out;
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) error(kv.first, "keys in " + where + " must be robot names");
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) error(kv.first, "robot '" + key + "' appears twice in " + where);
      out.emplace_back(key, kv.second);
    }
    return out;
  }

  void parse_goal(const YAML::Node& v, WorldSpec& w) const {
    w.has_goal = true;
    w.goal_at = loc(v);
    for (auto& [k, x] : keys(v, "goal", schema_keys("goal"))) {
      if (k == "position") set(w.goal_position, x, [&](auto& n) { return vec2(n, "goal.position"); });
      else if (k == "tolerance") set(w.goal_tolerance, x, [&](auto& n) { return number(n, "goal.tolerance"); });
      else parse_goal_path(*this, k, x, w.path);
    }
  }

  void parse_defaults(const YAML::Node& v, WorldSpec& w) const {
    for (auto& [k, x] : keys(v, "robot_defaults", schema_keys("robot_defaults"))) {
      if (k == "radius") set(w.default_radius, x, [&](auto& n) { return number(n, "robot_defaults.radius"); });
      else if (k == "model") parse_model(*this, x, "robot_defaults.model", w.default_model);
      else set(w.default_mass, x, [&](auto& n) { return number(n, "robot_defaults.mass"); });
    }
  }

  void parse_entries(const YAML::Node& v, const std::string& list, bool robots, std::vector<EntrySpec>& out) const {
    if (v.IsNull()) return;
    if (!v.IsSequence()) error(v, list + " must be a list, got " + kind_of(v));
    for (std::size_t i = 0; i < v.size(); ++i) {
      const YAML::Node e = v[i];
      const std::string where = list + "[" + std::to_string(i) + "]";
      if (!e.IsMap()) error(e, where + " must be a mapping, got " + kind_of(e));
      EntrySpec entry;
      entry.generated = static_cast<bool>(e["generate"]);
      if (entry.generated) parse_generator(e, where, robots, entry.gen);
      else parse_body(e, where, robots, entry.body);
      out.push_back(std::move(entry));
    }
  }

  void parse_body(const YAML::Node& e, const std::string& where, bool robot, BodySpec& b) const {
    b.at = loc(e);
    const auto ks = robot ? keys(e, where, schema_keys("robots[]"))
                          : keys(e, where, schema_keys("obstacles[]"));
    for (auto& [k, x] : ks) {
      const std::string key = where + "." + k;
      if (k == "name") set(b.name, x, [&](auto& n) { return name(n, key); });
      else if (k == "position") set(b.position, x, [&](auto& n) { return vec2(n, key); });
      else if (k == "velocity") set(b.velocity, x, [&](auto& n) { return vec2(n, key); });
      else if (k == "radius") set(b.radius, x, [&](auto& n) { return number(n, key); });
      else if (k == "mass") set(b.mass, x, [&](auto& n) { return number(n, key); });
      else if (k == "sensing") parse_sensing(x, key, b.sensing, true);
      else if (k == "model") parse_model(*this, x, key, b.model);
      else if (k == "heading") set(b.heading, x, [&](auto& n) { return degrees(n, key); });
      else if (k == "leader") set(b.leader, x, [&](auto& n) { return boolean(n, key); });
      else parse_shape_key(*this, k, x, where, b.shape);
    }
    if (robot && !b.position.set) error(e, where + " needs 'position: [x, y]'");
    if (!robot) check_shape_keys(*this, e, where, b);
  }

  void parse_generator(const YAML::Node& e, const std::string& where, bool robot, GeneratorSpec& g) const {
    g.at = loc(e);
    std::vector<std::pair<std::string, YAML::Node>> ks;
    if (robot)
      ks = keys(e, where, schema_keys("robots[] generate"));
    else
      ks = keys(e, where, schema_keys("obstacles[] generate"));
    for (auto& [k, x] : ks) {
      const std::string key = where + "." + k;
      if (k == "generate") set(g.kind, x, [&](auto& n) { return string(n, key); });
      else if (k == "name") set(g.name, x, [&](auto& n) { return name(n, key); });
      else if (k == "origin") set(g.origin, x, [&](auto& n) { return vec2(n, key); });
      else if (k == "center") set(g.center, x, [&](auto& n) { return vec2(n, key); });
      else if (k == "velocity") set(g.velocity, x, [&](auto& n) { return vec2(n, key); });
      else if (k == "spacing") set(g.spacing, x, [&](auto& n) { return spacing(n, key); });
      else if (k == "rows") set(g.rows, x, [&](auto& n) { return integer(n, key); });
      else if (k == "cols") set(g.cols, x, [&](auto& n) { return integer(n, key); });
      else if (k == "count") set(g.count, x, [&](auto& n) { return integer(n, key); });
      else if (k == "max_attempts") set(g.max_attempts, x, [&](auto& n) { return integer(n, key); });
      else if (k == "ring_radius") set(g.ring_radius, x, [&](auto& n) { return number(n, key); });
      else if (k == "start_angle") set(g.start_angle, x, [&](auto& n) { return degrees(n, key); });
      else if (k == "min_separation") set(g.min_separation, x, [&](auto& n) { return number(n, key); });
      else if (k == "radius") set(g.radius, x, [&](auto& n) { return number(n, key); });
      else if (k == "mass") set(g.mass, x, [&](auto& n) { return number(n, key); });
      else if (k == "sensing") parse_sensing(x, key, g.sensing, true);
      else if (k == "model") parse_model(*this, x, key, g.model);
      else if (k == "heading") set(g.heading, x, [&](auto& n) { return degrees(n, key); });
      else if (k == "region") {
        for (auto& [rk, rx] : keys(x, key, schema_keys("region"))) {
          if (rk == "min") set(g.region_min, rx, [&](auto& n) { return vec2(n, key + ".min"); });
          else set(g.region_max, rx, [&](auto& n) { return vec2(n, key + ".max"); });
        }
        if (!g.region_min.set || !g.region_max.set) error(x, key + " needs both 'min' and 'max'");
      }
    }
  }

};

// Every node of a value from a --set argument, with its place in the argument.
void mark_tree(const YAML::Node& n, const Origin& o, Marks& marks) {
  const YAML::Mark m = n.Mark();
  const int line = std::max(m.line, 0), col = std::max(m.column, 0);
  marks.emplace_back(n, Loc{line, (line == 0 ? o.offset : 0) + col, &o});
  if (n.IsMap()) {
    for (const auto& kv : n) {
      mark_tree(kv.first, o, marks);
      mark_tree(kv.second, o, marks);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) mark_tree(e, o, marks);
  }
}

// Puts the value of one --set argument at its dotted path: a mapping's key, a list's
// entry by index or by its `name` (robots.follower2.mass). Missing mappings on the way
// are made; what it adds is marked as coming from the argument, so that the checks that
// follow point there.
void apply_override(YAML::Node root, const Override& ov, const Origin& o, Marks& marks) {
  auto bad = [&](int col, const std::string& msg) { throw LoadError("--set " + o.argument, 1, col + 1, msg); };
  YAML::Node value;
  check_node_count(ov.value, "--set " + o.argument, {}, kMaxYamlNodes, Loc{0, o.offset, &o}, "the value", true);
  try {
    value = YAML::Load(ov.value);
  } catch (const YAML::Exception& e) {
    bad(o.offset + std::max(e.mark.column, 0), "the value is " + yaml_problem(e));
  }
  // The path's names, each with its column in the argument.
  std::vector<std::pair<std::string, int>> names;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = ov.key.find('.', start);
    const std::string name = ov.key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (name.empty()) bad(static_cast<int>(start), "an empty name in the key '" + ov.key + "'");
    names.emplace_back(name, static_cast<int>(start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node node = root;
  std::string path;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto& [name, col] = names[k];
    const bool last = k + 1 == names.size();
    YAML::Node next;
    if (node.IsSequence()) {
      std::size_t index = node.size();
      const bool numeric = name.find_first_not_of("0123456789") == std::string::npos;
      if (numeric) {
        index = std::strtoull(name.c_str(), nullptr, 10);
        if (index >= node.size())
          bad(col, "'" + path + "' has " + std::to_string(node.size()) + " entries; there is no entry " + name);
      } else {
        const YAML::Node& list = node;  // const lookups add no keys
        for (std::size_t e = 0; e < list.size(); ++e) {
          const YAML::Node entry = list[e];
          if (entry.IsMap() && entry["name"] && entry["name"].IsScalar() && entry["name"].Scalar() == name) {
            index = e;
            break;
          }
        }
        if (index == node.size()) bad(col, "no entry named '" + name + "' in '" + path + "'");
      }
      if (last && value.IsNull()) bad(col, "null removes a key; a list entry cannot be removed this way");
      // Node's operator= writes through to the node referred to; reset() re-points a handle.
      if (last) node[index] = value;
      next.reset(last ? value : node[index]);
    } else {
      if (node.IsScalar() || (node.IsDefined() && !node.IsMap() && !node.IsNull()))
        bad(col, "'" + path + "' is a value, not a mapping: it has no '" + name + "'");
      if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
      const YAML::Node& map = node;  // a const lookup adds no key
      const YAML::Node child = map[name];
      if (last && value.IsNull()) {
        // KEY=null (or ~) removes the key, as in a JSON merge patch: back to its default.
        if (child) node.remove(name);
        return;
      }
      if (last) {
        // A fresh entry, so that a value the key shared through a YAML alias stays as it was.
        if (child) node.remove(name);
        node[name] = value;
        next.reset(value);
      } else if (!child || child.IsNull()) {
        next.reset(YAML::Node(YAML::NodeType::Map));
        node[name] = next;
      } else {
        next.reset(child);
      }
      // The key, as placed in the mapping: a new one points at its name in the argument.
      for (const auto& kv : node)
        if (kv.second.is(next) && kv.first.Mark().line < 0) marks.emplace_back(kv.first, Loc{0, col, &o});
      if (!last && next.Mark().line < 0) marks.emplace_back(next, Loc{0, col, &o});
    }
    path += (path.empty() ? "" : ".") + name;
    node.reset(next);
  }
  mark_tree(value, o, marks);
}

}  // namespace

// The text as a stream that asks `cancelled` every 64 KiB, so that a signal stops
// yaml-cpp's parse too (tens of seconds for a file near the size limit).
class CancellableText final : public std::streambuf {
 public:
  CancellableText(const std::string& text, const CancelCheck& cancelled, const std::string& file)
      : text_(text), cancelled_(cancelled), file_(file) {}

 private:
  int_type underflow() override {
    if (pos_ >= text_.size()) return traits_type::eof();
    // Not on the first chunk: yaml-cpp reads it inside its Stream's constructor, and an
    // exception there skips the destructor that frees the Stream's buffer (LeakSanitizer,
    // from the sweep fuzzer). The next chunk, 64 KiB on, is asked as before.
    if (pos_ > 0 && cancelled_ && cancelled_()) throw Cancelled("stopped while parsing " + file_);
    const std::size_t n = std::min<std::size_t>(1 << 16, text_.size() - pos_);
    char* begin = const_cast<char*>(text_.data()) + pos_;  // read only: setg needs char*
    setg(begin, begin, begin + n);
    pos_ += n;
    return traits_type::to_int_type(*begin);
  }
  const std::string& text_;
  const CancelCheck& cancelled_;
  const std::string& file_;
  std::size_t pos_ = 0;
};

// An istream over CancellableText; its reads rethrow Cancelled instead of setting badbit.
struct CancellableStream {
  CancellableText buffer;
  std::istream in{&buffer};
  CancellableStream(const std::string& text, const CancelCheck& cancelled, const std::string& file)
      : buffer(text, cancelled, file) {
    in.exceptions(std::ios::badbit);
  }
};

namespace {

// More than this many nodes: the node the count passed, to refuse at its line.
struct TooManyNodes {
  YAML::Mark at;
};
// An alias inside the node its anchor names (`&x [*x]`): yaml-cpp would build a cyclic
// graph, and every walk of it would recurse for ever.
struct AliasCycle {
  YAML::Mark at;
};

// Counts a document's nodes from yaml-cpp's events, without building its tree. An alias
// counts as the whole node its anchor names, as every walk of the tree (the checks, the
// --set marks, a sweep's values) visits it again there, so a file of nested aliases that
// would expand to millions of nodes is refused before anything expands it; an alias
// inside its own anchor's node is refused as a cycle.
class NodeCounter final : public YAML::EventHandler {
 public:
  explicit NodeCounter(std::int64_t limit) : limit_(limit) {}
  // Anchors name nodes within their document; the count goes on over every document.
  void OnDocumentStart(const YAML::Mark& m) override {
    open_.clear();
    size_.clear();
    ++documents_;
    document_ = m;
  }
  int documents() const { return documents_; }
  const YAML::Mark& document() const { return document_; }  // where the last one began
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { leaf(m, a); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t a) override {
    for (const Open& o : open_)
      if (o.anchor == a) throw AliasCycle{m};
    const auto it = size_.find(a);
    count(m, it == size_.end() ? 1 : it->second);
  }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a, const std::string&) override { leaf(m, a); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::int64_t first;  // n_ before it
  };
  void leaf(const YAML::Mark& m, YAML::anchor_t a) {
    count(m, 1);
    if (a) size_[a] = 1;
  }
  void open(const YAML::Mark& m, YAML::anchor_t a) {
    open_.push_back(Open{a, n_});
    count(m, 1);
  }
  void close() {
    if (open_.empty()) return;
    const Open o = open_.back();
    open_.pop_back();
    if (o.anchor) size_[o.anchor] = n_ - o.first;
  }
  void count(const YAML::Mark& m, std::int64_t k) {
    n_ += k;
    if (n_ > limit_) throw TooManyNodes{m};
  }
  std::int64_t limit_, n_ = 0;
  int documents_ = 0;
  YAML::Mark document_;
  std::vector<Open> open_;
  std::map<YAML::anchor_t, std::int64_t> size_;
};

// At least the number of nodes in `text`, in one pass over its bytes: each node starts
// a run of non-blank characters outside the indicators, or is a collection or an empty
// value that one of ': - [ {' announces (a mapping and its empty values both hang on a
// colon, hence two for each).
std::int64_t node_bound(const std::string& text) {
  std::int64_t n = 1;
  bool in_run = false;
  for (const char c : text) {
    switch (c) {
      case ':': n += 2; in_run = false; break;
      case '-': case '[': case '{': n += 1; in_run = false; break;
      case ' ': case '\t': case '\n': case '\r': case ',': case ']': case '}': case '#': in_run = false; break;
      default:
        if (!in_run) ++n;
        in_run = true;
    }
  }
  return n;
}

}  // namespace

// Refuses a document of more than `limit` nodes (aliases counted as what they repeat) at
// the line of the first one too many, and an alias cycle at the alias, before yaml-cpp
// builds a tree of them (about 700 bytes a node). The exact count parses the text a
// second time, so it runs only when the byte scan's bound exceeds the limit or the text
// may hold an alias.
void check_node_count(const std::string& text, const std::string& file, const CancelCheck& cancelled,
                      std::int64_t limit, Loc base, const char* what, bool one_document) {
  if (!one_document && node_bound(text) <= limit && text.find('*') == std::string::npos) return;
  auto at = [&](const YAML::Mark& m) {
    Loc l = base;
    const Loc here = loc(m);
    l.line += here.line;
    l.col = here.line == 0 ? base.col + here.col : here.col;
    return l;
  };
  try {
    CancellableStream stream(text, cancelled, file);
    YAML::Parser parser(stream.in);
    NodeCounter counter(limit);
    // The first document: what YAML::Load reads. (Never parse on to the end: on some
    // bytes yaml-cpp 0.7 yields empty documents for ever, which made LoadAll hang.)
    parser.HandleNextDocument(counter);
    // One step more finds a second document, counted too (a bomb may sit there), and
    // refused where only one may be.
    if (one_document && parser.HandleNextDocument(counter) && counter.documents() > 1)
      fail(file, at(counter.document()),
           std::string(what) + " holds more than one YAML document (a line '---' starts another); give one");
  } catch (const TooManyNodes& e) {
    fail(file, at(e.at),
         std::string(what) + " holds more than " + std::to_string(limit) +
             " YAML nodes; write large teams as generators (robots: [{generate: grid, ...}]), not one by one"
             " (an alias counts as the nodes it repeats)");
  } catch (const AliasCycle& e) {
    fail(file, at(e.at), "this alias is inside the node its anchor names: YAML aliases may not form a cycle");
  } catch (const YAML::Exception&) {
    // Not valid YAML: the parse proper reports it, with its line.
  }
}

WorldSpec parse_world(const std::string& text, const std::string& file, const std::vector<Override>& overrides,
                      const CancelCheck& cancelled) {
  WorldSpec spec;
  spec.file = file;
  check_node_count(text, file, cancelled, kMaxYamlNodes, Loc{});
  YAML::Node root;
  try {
    CancellableStream stream(text, cancelled, file);
    root = YAML::Load(stream.in);
  } catch (const YAML::Exception& e) {
    fail(file, loc(e.mark), yaml_problem(e));
  }
  if (!root || root.IsNull()) fail(file, Loc{}, "the world file is empty; it needs at least 'goal' and 'robots'");
  if (!root.IsMap())
    fail(file, loc(root), "the top level must be a mapping with keys such as name, time, goal, robots; got " +
                              kind_of(root));
  auto origins = std::make_shared<std::vector<Origin>>();
  origins->reserve(overrides.size());
  for (const Override& ov : overrides)
    origins->push_back(Origin{ov.key + "=" + ov.value, static_cast<int>(ov.key.size()) + 1});
  spec.origins = origins;
  Marks marks;
  for (std::size_t k = 0; k < overrides.size(); ++k) apply_override(root, overrides[k], (*origins)[k], marks);
  try {
    Parser(file, marks).parse(root, spec);
  } catch (const YAML::Exception& e) {
    fail(file, loc(e.mark), e.msg);
  }
  return spec;
}

}  // namespace detail

Override parse_override(const std::string& argument) {
  const std::size_t eq = argument.find('=');
  if (eq == std::string::npos || eq == 0)
    throw LoadError("--set " + argument, 1, 1, "expected KEY=VALUE, such as controller.beta=2 or goal.position=[60,25]");
  return Override{argument.substr(0, eq), argument.substr(eq + 1)};
}

World load_world_string(const std::string& yaml, const std::string& source_name, const CancelCheck& cancelled,
                        const std::vector<Override>& overrides) {
  return detail::compile(detail::parse_world(yaml, source_name, overrides, cancelled), cancelled);
}

namespace detail {

std::string read_file(const std::string& path, const std::string& what, const CancelCheck& cancelled,
                      std::size_t limit, const std::string& hint) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw LoadError(path, 1, 1, "cannot read the " + what + ": it is a directory");
  // POSIX calls, so that a signal interrupts a blocked open() or read() (of a FIFO, say)
  // and the caller's check can stop it; otherwise an interrupted call is tried again.
  auto stop_if_asked = [&] {
    if (cancelled && cancelled()) throw Cancelled("stopped while reading " + path);
  };
  int fd;
  while ((fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC)) < 0) {
    if (errno != EINTR) throw LoadError(path, 1, 1, "cannot read the " + what + ": " + std::strerror(errno));
    stop_if_asked();
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  // Read at most the limit and one byte more, so that an endless file (/dev/zero) ends.
  std::string text;
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno != EINTR) throw LoadError(path, 1, 1, "cannot read the " + what + ": " + std::strerror(errno));
      stop_if_asked();
      continue;
    }
    if (n == 0) break;
    text.append(chunk, static_cast<std::size_t>(n));
    if (text.size() > limit)
      throw LoadError(path, 1, 1, "the " + what + " is larger than " + std::to_string(limit >> 20) + " MiB" + hint);
    stop_if_asked();
  }
  return text;
}

std::string read_regular_file(const std::string& path, const std::string& what, std::size_t limit) {
  // O_NONBLOCK: opening a FIFO returns at once instead of waiting for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw LoadError(path, 1, 1, "cannot read the " + what + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw LoadError(path, 1, 1, "cannot read the " + what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw LoadError(path, 1, 1, "cannot read the " + what + ": it is not a regular file (a folder, a FIFO or a device)");
  if (static_cast<std::uint64_t>(st.st_size) > limit)
    throw LoadError(path, 1, 1, "the " + what + " is larger than " + std::to_string(limit >> 20) + " MiB");
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw LoadError(path, 1, 1, "cannot read the " + what + ": " + std::strerror(errno));
    if (n == 0) break;  // it shrank while read
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

}  // namespace detail

World load_world_file(const std::string& path, const CancelCheck& cancelled, const std::vector<Override>& overrides) {
  const std::string text = detail::read_file(path, "world file", cancelled, kMaxWorldFileBytes,
                                             "; generators describe large worlds in a few lines");
  return load_world_string(text, path, cancelled, overrides);
}

}  // namespace formation
