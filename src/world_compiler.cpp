// Stage two of loading: WorldSpec -> World. Checks every value against its valid
// range, runs the generators, and checks the initial configuration.
#include "world_spec.hpp"
#include "loader/expect_block.hpp"
#include "loader/map_block.hpp"
#include "loader/model_block.hpp"
#include "loader/path_block.hpp"
#include "loader/safety_block.hpp"
#include "loader/shape_block.hpp"
#include "geometry/capsule.hpp"
#include "geometry/neighbor_grid.hpp"
#include "control/registry.hpp"
#include "random.hpp"

#include <formation/plugin.hpp>
#include <formation/shape.hpp>
#include <formation/world_loader.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <random>
#include <sstream>
#include <unordered_map>

namespace formation {

double World::max_robot_radius() const {
  double m = 0;
  for (const Robot& r : robots) m = std::max(m, r.radius);
  return m;
}

bool World::has_heading_models() const {
  for (const Robot& r : robots)
    if (r.model.heading()) return true;
  return false;
}

double World::max_obstacle_radius() const {
  double m = 0;
  for (const Obstacle& o : obstacles) m = std::max(m, o.radius);
  return m;
}

namespace detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinRadius = 1e-3;  // m: smaller discs are below what single precision can place
constexpr double kMaxGain = 1e12;

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string pt(const Vec2& p) { return "(" + num(p.x()) + ", " + num(p.y()) + ")"; }

// Bodies already placed, hashed by centre, for overlap and separation checks.
class PlacedHash {
 public:
  explicit PlacedHash(double cell) : cell_(cell) {}
  void add(std::size_t id, const Vec2& p, double r) {
    cells_[key(cell_of(p.x()), cell_of(p.y()))].push_back(Item{id, p, r});
  }
  // Calls f(id, centre, radius) for bodies whose centre is within one cell of p.
  template <class F>
  void near(const Vec2& p, F&& f) const {
    const std::int64_t cx = cell_of(p.x()), cy = cell_of(p.y());
    for (std::int64_t y = cy - 1; y <= cy + 1; ++y)
      for (std::int64_t x = cx - 1; x <= cx + 1; ++x) {
        auto it = cells_.find(key(x, y));
        if (it == cells_.end()) continue;
        for (const Item& item : it->second) f(item.id, item.p, item.r);
      }
  }
  // The lowest id among bodies that touch the disc (p, r) or come closer to it than
  // min_gap, with its surface gap. Only bodies within one cell are seen, so the cell
  // must be at least r + min_gap + the largest radius.
  struct Hit {
    std::size_t id = SIZE_MAX;
    double gap = 0;
    explicit operator bool() const { return id != SIZE_MAX; }
  };
  Hit first_closer(const Vec2& p, double r, double min_gap = 0) const {
    Hit h;
    near(p, [&](std::size_t id, const Vec2& q, double rq) {
      const double s = (p - q).norm() - r - rq;
      if ((s <= 0 || s < min_gap) && id < h.id) h = Hit{id, s};
    });
    return h;
  }

 private:
  struct Item {
    std::size_t id;
    Vec2 p;
    double r;
  };
  // Clamped, so that no value makes the cast undefined; the loader's bounds keep real
  // positions far inside (1e5 m over cells of at least 1e-3 m).
  std::int64_t cell_of(double v) const {
    return static_cast<std::int64_t>(std::clamp(std::floor(v / cell_), -1e15, 1e15));
  }
  static std::int64_t key(std::int64_t x, std::int64_t y) { return x * 0x9E3779B1LL + y; }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<Item>> cells_;
};

struct Placed {
  Vec2 position;
  double radius;
};

class Compiler {
 public:
  Compiler(const WorldSpec& s, const CancelCheck& cancelled) : s_(s), f_(s.file), cancelled_(cancelled) {}

  World run() {
    World w;
    w.source = f_;
    if (s_.origins)
      for (const Origin& o : *s_.origins) w.overrides.push_back(o.argument);
    w.name = s_.name.set ? *s_.name : std::filesystem::path(f_).stem().string();
    if (w.name.empty()) w.name = "world";
    if (s_.seed.set && *s_.seed < 0) fail(f_, s_.seed.at, "seed must be >= 0, got " + std::to_string(*s_.seed));
    w.seed = static_cast<std::uint64_t>(s_.seed.get_or(0));
    compile_time(w);
    compile_controller(w.controller);
    if (!s_.has_goal) fail(f_, s_.root, "missing required key 'goal' (goal: {position: [x, y], tolerance: m})");
    if (!s_.goal_position.set) fail(f_, s_.goal_at, "goal needs 'position: [x, y]'");
    w.goal.position = *s_.goal_position;
    w.goal.tolerance = positive(s_.goal_tolerance, 0.5, "goal.tolerance", "m");
    default_radius_ = radius(s_.default_radius, 0.5, "robot_defaults.radius");
    default_mass_ = mass(s_.default_mass, 1.0, "robot_defaults.mass");
    if (s_.has_arena) {
      Arena a{*s_.arena_min, *s_.arena_max};
      if (!(a.min.x() < a.max.x() && a.min.y() < a.max.y()))
        fail(f_, s_.arena_max.at, "arena.max " + pt(a.max) + " must be above and right of arena.min " + pt(a.min));
      if (s_.arena_walls.get_or(false)) {
        a.walls = true;
        a.wall_thickness = positive(s_.arena_wall_thickness, 0.2, "arena.wall_thickness", "m");
        if (a.wall_thickness < kMinEdge || a.wall_thickness > 1000)
          fail(f_, s_.arena_wall_thickness.at, "arena.wall_thickness must be from " + num(kMinEdge) + " to 1000 m, got " +
                                                   num(a.wall_thickness));
      } else if (s_.arena_wall_thickness.set) {
        fail(f_, s_.arena_wall_thickness.at, "arena.wall_thickness is for 'walls: true'");
      }
      w.arena = a;
    }
    rng_ = std::make_unique<Rng>(w.seed);
    compile_bodies(w);
    compile_strategy(w);
    compile_formation(w);
    compile_stall(w);
    compile_communication(w);
    compile_sensing(w);
    compile_events(w);
    mark_dynamic(w);
    check_start(w);
    check_step_size(w);
    if (s_.record_every.set && *s_.record_every < 1)
      fail(f_, s_.record_every.at, "record.every must be >= 1, got " + std::to_string(*s_.record_every));
    w.record_every = s_.record_every.get_or(1);
    compile_safety(f_, s_.safety, w);
    compile_path(f_, s_.path, w, cancelled_);
    compile_expect(f_, s_, w);
    return w;
  }

 private:
  double positive(const Field<double>& f, double fallback, const std::string& key, const std::string& unit) const {
    if (!f.set) return fallback;
    if (!(*f > 0)) fail(f_, f.at, key + " must be > 0 " + unit + ", got " + num(*f));
    return *f;
  }
  double non_negative(const Field<double>& f, double fallback, const std::string& key) const {
    if (!f.set) return fallback;
    if (*f < 0) fail(f_, f.at, key + " must be >= 0, got " + num(*f));
    return *f;
  }
  // A length, time or noise >= 0 and at most `most` (the ceiling keeps squares and sums of
  // it finite: a NaN in an output is a bug).
  double at_most(const Field<double>& f, double fallback, double most, const std::string& key,
                 const std::string& unit) const {
    const double v = non_negative(f, fallback, key);
    if (f.set && v > most) fail(f_, f.at, key + " must be at most " + num(most) + " " + unit + ", got " + num(v));
    return v;
  }
  // A value > 0 within [lo, hi] (in single precision Box2D and the controller stay exact there).
  double bounded(const Field<double>& f, double fallback, double lo, double hi, const std::string& key,
                 const std::string& unit) const {
    const double v = positive(f, fallback, key, unit);
    if (f.set && (v < lo || v > hi))
      fail(f_, f.at, key + " must be from " + num(lo) + " to " + num(hi) + " " + unit + ", got " + num(v));
    return v;
  }
  double radius(const Field<double>& f, double fallback, const std::string& key, bool obstacle = false) const {
    return bounded(f, fallback, kMinRadius, obstacle ? 1e5 : 1e4, key, "m");
  }
  double mass(const Field<double>& f, double fallback, const std::string& key) const {
    return bounded(f, fallback, 1e-6, 1e6, key, "kg");
  }
  // A gain: >= 0 and at most 1e12 (beyond, accelerations overflow before the saturation sees them).
  double gain(const Field<double>& f, double fallback, const std::string& key) const {
    const double v = non_negative(f, fallback, key);
    if (f.set && v > kMaxGain) fail(f_, f.at, key + " must be at most " + num(kMaxGain) + ", got " + num(v));
    return v;
  }

  void compile_time(World& w) {
    TimeSpec& t = w.time;
    t.dt = positive(s_.dt, 0.01, "time.dt", "s");
    if (t.dt < 1e-6) fail(f_, s_.dt.at, "time.dt must be at least 1e-6 s (Box2D steps in single precision), got " + num(t.dt));
    t.duration = positive(s_.duration, 60.0, "time.duration", "s");
    t.stop_at_goal = s_.stop_at_goal.get_or(false);
    const double steps = std::round(t.duration / t.dt);
    const Loc at = s_.duration.set ? s_.duration.at : (s_.dt.set ? s_.dt.at : s_.root);
    if (steps < 1) fail(f_, at, "time.duration / time.dt rounds to 0 steps; the run needs at least one");
    if (steps > 1e9) fail(f_, at, "time.duration / time.dt is " + num(steps) + " steps; at most 1e9 are allowed");
    t.steps = static_cast<std::int64_t>(steps);
  }

  void compile_controller(ControllerParams& c) {
    const ControllerPlugin* plugin = nullptr;
    if (s_.controller_type.set) {
      bool known = false;
      for (const Strategy& st : strategies())
        if (*s_.controller_type == st.name) {
          c.type = st.type;
          known = true;
        }
      if (!known && (plugin = find_controller_plugin(*s_.controller_type))) {
        c.type = ControllerType::Plugin;
        c.plugin = plugin->name;
        known = true;
      }
      if (!known) fail(f_, s_.controller_type.at, unknown_controller_type(*s_.controller_type));
    }
    std::vector<std::string> allowed = {"type"};
    if (plugin) {
      if (plugin->shared_keys) {
        allowed = controller_keys(ControllerType::Apf);
        allowed.erase(std::find(allowed.begin(), allowed.end(), "robot_attraction"));
      }
      for (const ParamSpec& p : plugin->params) allowed.push_back(p.name);
    } else {
      allowed = controller_keys(c.type);
    }
    for (const auto& [key, at] : s_.controller_keys)
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(f_, at, "controller." + key + " is not used by controller type '" + controller_name(c) +
                         "' (its keys: " + list + ")");
      }
    if (plugin) compile_plugin_params(*plugin, c.params);
    if (s_.obstacle_force.set) {
      if (*s_.obstacle_force == "paper") c.obstacle_force = ObstacleForce::Paper;
      else if (*s_.obstacle_force == "gradient") c.obstacle_force = ObstacleForce::Gradient;
      else fail(f_, s_.obstacle_force.at, "controller.obstacle_force must be 'paper' or 'gradient', got '" +
                                              *s_.obstacle_force + "'");
    }
    const ControllerParams d;
    c.alpha = gain(s_.alpha, d.alpha, "controller.alpha");
    c.beta = gain(s_.beta, d.beta, "controller.beta");
    c.rho0 = positive(s_.rho0, d.rho0, "controller.rho0", "m");
    c.sigma = non_negative(s_.sigma, d.sigma, "controller.sigma");
    if (c.sigma > 10) fail(f_, s_.sigma.at, "controller.sigma must be at most 10 (rho_g^sigma overflows beyond), got " + num(c.sigma));
    c.damping = gain(s_.damping, d.damping, "controller.damping");
    c.max_accel = positive(s_.max_accel, d.max_accel, "controller.max_accel", "m/s^2");
    c.max_speed = positive(s_.max_speed, d.max_speed, "controller.max_speed", "m/s");
    c.goal_gain = gain(s_.goal_gain, c.alpha, "controller.goal_gain");
    c.robot_attraction = gain(s_.robot_attraction, c.alpha, "controller.robot_attraction");
    c.robot_repulsion = gain(s_.robot_repulsion, c.beta, "controller.robot_repulsion");
    c.robot_range = positive(s_.robot_range, c.rho0, "controller.robot_range", "m");
    c.obstacle_repulsion = gain(s_.obstacle_repulsion, c.beta, "controller.obstacle_repulsion");
    c.obstacle_range = positive(s_.obstacle_range, c.rho0, "controller.obstacle_range", "m");
  }

  // A plug-in's own keys against its schema; every key it declares gets a value.
  void compile_plugin_params(const ControllerPlugin& plugin, PluginParams& out) const {
    for (const ParamSpec& p : plugin.params) out.set(p.name, p.fallback);
    for (const PluginValueSpec& v : s_.plugin_values) {
      const ParamSpec& p = *std::find_if(plugin.params.begin(), plugin.params.end(),
                                         [&](const ParamSpec& q) { return q.name == v.key; });
      const std::string key = "controller." + v.key;
      const std::string unit = p.unit.empty() ? "" : " " + p.unit;
      if (p.kind == ParamSpec::Kind::Number || p.kind == ParamSpec::Kind::Integer) {
        const double x = p.kind == ParamSpec::Kind::Number ? std::get<double>(v.value)
                                                           : static_cast<double>(std::get<std::int64_t>(v.value));
        if (p.above_min && x <= p.min) fail(f_, v.at, key + " must be > " + num(p.min) + unit + ", got " + num(x));
        if (x < p.min) fail(f_, v.at, key + " must be >= " + num(p.min) + unit + ", got " + num(x));
        if (x > p.max) fail(f_, v.at, key + " must be <= " + num(p.max) + unit + ", got " + num(x));
      }
      if (p.kind == ParamSpec::Kind::Text && !p.choices.empty()) {
        const std::string& t = std::get<std::string>(v.value);
        if (std::find(p.choices.begin(), p.choices.end(), t) == p.choices.end()) {
          std::string list;
          for (const std::string& ch : p.choices) list += (list.empty() ? "'" : ", '") + ch + "'";
          fail(f_, v.at, key + " must be one of " + list + ", got '" + t + "'");
        }
      }
      out.set(v.key, v.value);
    }
  }

  // The strategies' own gains; edges need the robots' names.
  void compile_strategy(World& w) {
    ControllerParams& c = w.controller;
    StrategyParams& p = c.strategy;
    const StrategyParams d;
    p.formation_gain = gain(s_.formation_gain, c.type == ControllerType::Distance ? 0.1 : d.formation_gain,
                                    "controller.formation_gain");
    p.velocity_gain = gain(s_.velocity_gain, d.velocity_gain, "controller.velocity_gain");
    p.leader_feedback = gain(s_.leader_feedback, d.leader_feedback, "controller.leader_feedback");
    p.structure_speed = positive(s_.structure_speed, c.max_speed / 2, "controller.structure_speed", "m/s");
    p.comm_range = positive(s_.comm_range, d.comm_range, "controller.comm_range", "m");
    if (s_.reference.set) {
      if (*s_.reference == "leader") p.reference = BehaviorReference::Leader;
      else if (*s_.reference == "unit_center") p.reference = BehaviorReference::UnitCenter;
      else fail(f_, s_.reference.at, "controller.reference must be 'leader' or 'unit_center', got '" + *s_.reference + "'");
    }
    p.goal_weight = gain(s_.goal_weight, d.goal_weight, "controller.goal_weight");
    p.formation_weight = gain(s_.formation_weight, d.formation_weight, "controller.formation_weight");
    p.obstacle_weight = gain(s_.obstacle_weight, d.obstacle_weight, "controller.obstacle_weight");
    p.robot_weight = gain(s_.robot_weight, d.robot_weight, "controller.robot_weight");
    p.noise_weight = gain(s_.noise_weight, d.noise_weight, "controller.noise_weight");
    if (s_.noise_every.set && *s_.noise_every < 1)
      fail(f_, s_.noise_every.at, "controller.noise_every must be >= 1 step, got " + std::to_string(*s_.noise_every));
    p.noise_every = s_.noise_every.get_or(d.noise_every);
    p.goal_slow_radius = positive(s_.goal_slow_radius, d.goal_slow_radius, "controller.goal_slow_radius", "m");
    p.dead_zone = at_most(s_.dead_zone, d.dead_zone, 1e4, "controller.dead_zone", "m");
    p.control_zone = positive(s_.control_zone, d.control_zone, "controller.control_zone", "m");
    if (c.type == ControllerType::Behavior)
      above(p.control_zone, s_.control_zone, "control_zone", p.dead_zone, s_.dead_zone, "dead_zone");
    // behavior's zones are checked for behavior alone: another type takes none of these
    // keys, and the spheres' defaults (obstacle_range, robot_range) must not refuse it.
    p.obstacle_margin = at_most(s_.obstacle_margin, d.obstacle_margin, 1e4, "controller.obstacle_margin", "m");
    p.obstacle_sphere = positive(s_.obstacle_sphere, c.obstacle_range, "controller.obstacle_sphere", "m");
    if (c.type == ControllerType::Behavior)
      above(p.obstacle_sphere, s_.obstacle_sphere, "obstacle_sphere", p.obstacle_margin, s_.obstacle_margin, "obstacle_margin");
    p.robot_margin = at_most(s_.robot_margin, d.robot_margin, 1e4, "controller.robot_margin", "m");
    p.robot_sphere = positive(s_.robot_sphere, c.robot_range, "controller.robot_sphere", "m");
    if (c.type == ControllerType::Behavior)
      above(p.robot_sphere, s_.robot_sphere, "robot_sphere", p.robot_margin, s_.robot_margin, "robot_margin");
    if (s_.has_edges) {
      if (s_.comm_range.set)
        fail(f_, s_.edges_at, "give controller.edges or controller.comm_range, not both (comm_range is on line " +
                                  std::to_string(s_.comm_range.at.line + 1) + ")");
      p.edges = edges_of(w, s_.edges, "controller.edges");
    }
  }

  // Undirected pairs of robot indices (a < b), each once.
  std::vector<std::pair<std::size_t, std::size_t>> edges_of(const World& w, const std::vector<NamePair>& pairs,
                                                            const std::string& where) {
    std::vector<std::pair<std::size_t, std::size_t>> edges;
    for (const NamePair& e : pairs) {
      const std::size_t a = robot_named(w, e.a, e.at, where), b = robot_named(w, e.b, e.at, where);
      if (a == b) fail(f_, e.at, where + ": '" + e.a + "' is paired with itself");
      const std::pair<std::size_t, std::size_t> edge(std::min(a, b), std::max(a, b));
      if (std::find(edges.begin(), edges.end(), edge) != edges.end())
        fail(f_, e.at, where + ": the pair '" + e.a + "', '" + e.b + "' is listed twice");
      edges.push_back(edge);
    }
    return edges;
  }

  double probability(const Field<double>& f, double fallback, const std::string& key) const {
    if (!f.set) return fallback;
    if (!(*f >= 0 && *f <= 1)) fail(f_, f.at, key + " must be a probability from 0 to 1, got " + num(*f));
    return *f;
  }

  // A sensing block over `base`: each key given replaces base's.
  SensingSpec sensing_of(const SensingBlock& b, SensingSpec base, const std::string& where) const {
    if (b.range.set) {
      if (!(*b.range > 0)) fail(f_, b.range.at, where + ".range must be > 0 m, got " + num(*b.range));
      base.range = *b.range;
    }
    const std::pair<const Field<double>*, double*> noises[] = {{&b.position_noise, &base.position_noise},
                                                               {&b.velocity_noise, &base.velocity_noise}};
    for (const auto& [f, out] : noises) {
      if (!f->set) continue;
      const std::string key = where + ".noise." + (f == &b.position_noise ? "position" : "velocity");
      if (f->value < 0 || f->value > 1e3) fail(f_, f->at, key + " must be from 0 to 1000, got " + num(f->value));
      *out = f->value;
    }
    if (b.delay.set) {
      if (*b.delay < 0 || *b.delay > 10000)
        fail(f_, b.delay.at, where + ".delay must be from 0 to 10000 steps, got " + std::to_string(*b.delay));
      base.delay = *b.delay;
    }
    return base;
  }

  // Each robot's sensing: the world's block, then its own entry's keys.
  void compile_sensing(World& w) {
    const SensingSpec base = sensing_of(s_.sensing, SensingSpec{}, "sensing");
    w.sensing.assign(w.robots.size(), base);
    std::map<const SensingBlock*, SensingSpec> compiled;
    std::int64_t deepest = base.delay;
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      const SensingBlock* b = robot_sensing_[i];
      if (!b->set) continue;
      auto it = compiled.find(b);
      if (it == compiled.end()) it = compiled.emplace(b, sensing_of(*b, base, "robots: '" + w.robots[i].name + "': sensing")).first;
      w.sensing[i] = it->second;
      deepest = std::max(deepest, it->second.delay);
    }
    if (static_cast<double>(deepest + 1) * static_cast<double>(w.robots.size()) > 1e7)
      fail(f_, s_.sensing.set ? s_.sensing.at : s_.robots_at,
           "a sensing delay of " + std::to_string(deepest) + " steps over " + std::to_string(w.robots.size()) +
               " robots keeps more than 1e7 past states");
  }

  // communication: the graph (into the strategy's comm_range / edges), delay and loss.
  void compile_communication(World& w) {
    if (!s_.has_communication) return;
    CommunicationSpec& c = w.communication;
    StrategyParams& p = w.controller.strategy;
    c.modelled = true;
    const Loc legacy = s_.comm_range.set ? s_.comm_range.at : s_.edges_at;
    if (s_.comm_range.set || s_.has_edges)
      fail(f_, legacy, std::string("controller.") + (s_.comm_range.set ? "comm_range" : "edges") +
                           " and a communication block both give the graph; keep one (communication is on line " +
                           std::to_string(s_.communication_at.line + 1) + ")");
    if (s_.comm_block_range.set && s_.has_comm_edges)
      fail(f_, s_.comm_edges_at, "give communication.range or communication.edges, not both");
    p.comm_range = positive(s_.comm_block_range, p.comm_range, "communication.range", "m");
    if (s_.has_comm_edges) p.edges = edges_of(w, s_.comm_edges, "communication.edges");
    if (s_.comm_delay.set && (*s_.comm_delay < 0 || *s_.comm_delay > 10000))
      fail(f_, s_.comm_delay.at, "communication.delay must be from 0 to 10000 steps, got " + std::to_string(*s_.comm_delay));
    c.delay = s_.comm_delay.get_or(0);
    c.forget = at_most(s_.forget, c.forget, 1e9, "communication.forget", "s");
    if (static_cast<double>(c.delay + 1) * static_cast<double>(w.robots.size()) > 1e8)
      fail(f_, s_.comm_delay.at, "communication.delay of " + std::to_string(c.delay) + " steps over " +
                                     std::to_string(w.robots.size()) + " robots keeps more than 1e8 past states");
    if (s_.loss.set && s_.has_burst) fail(f_, s_.burst_at, "give communication.loss or communication.burst, not both");
    if (s_.loss.set) {
      c.loss_model = LossModel::Bernoulli;
      c.loss = probability(s_.loss, 0, "communication.loss");
    } else if (s_.has_burst) {
      c.loss_model = LossModel::Burst;
      c.p_good_bad = probability(s_.p_good_bad, 0, "communication.burst.p_good_bad");
      c.p_bad_good = probability(s_.p_bad_good, 1, "communication.burst.p_bad_good");
      c.loss_bad = probability(s_.loss_bad, 1, "communication.burst.loss_bad");
      if (!s_.p_good_bad.set) fail(f_, s_.burst_at, "communication.burst needs 'p_good_bad'");
      if (c.p_good_bad + c.p_bad_good <= 0)
        fail(f_, s_.p_bad_good.set ? s_.p_bad_good.at : s_.burst_at,
             "communication.burst: p_good_bad + p_bad_good must be > 0");
    }
  }

  // controller.HI must exceed controller.LO; the error points at HI if it was given.
  void above(double hi, const Field<double>& hi_f, const char* hi_key, double lo, const Field<double>& lo_f,
             const char* lo_key) const {
    if (hi > lo) return;
    fail(f_, hi_f.set ? hi_f.at : lo_f.at,
         std::string("controller.") + hi_key + " (" + num(hi) + " m) must be above controller." + lo_key + " (" +
             num(lo) + " m)");
  }

  std::size_t robot_named(const World& w, const std::string& name, Loc at, const std::string& where) {
    if (robot_index_.size() != w.robots.size())
      for (std::size_t i = 0; i < w.robots.size(); ++i) robot_index_.emplace(w.robots[i].name, i);
    const auto it = robot_index_.find(name);
    if (it == robot_index_.end()) fail(f_, at, where + ": no robot is named '" + name + "'");
    return it->second;
  }

  // Slots closer than two robots' discs allow (control-point discs for heading models,
  // which the law places on the slots): the robots can never all take them, and a warning
  // at the formation's line says so. Pairs are found by a sweep along x.
  void warn_tight_slots(World& w, const FormationSpec& f, Loc at) const {
    const std::size_t n = w.robots.size();
    auto reach = [&](std::size_t i) { return w.robots[i].control_radius(); };
    double widest = 0;
    for (std::size_t i = 0; i < n; ++i) widest = std::max(widest, reach(i));
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) {
      return f.slots[a].x() < f.slots[c].x() || (f.slots[a].x() == f.slots[c].x() && a < c);
    });
    std::size_t pairs = 0, first = 0, second = 0;
    double worst = 1;  // the smallest distance / need over the pairs that overlap
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t m = k + 1; m < n && f.slots[order[m]].x() - f.slots[order[k]].x() < 2 * widest; ++m) {
        const std::size_t i = std::min(order[k], order[m]), j = std::max(order[k], order[m]);
        const double d = (f.slots[i] - f.slots[j]).norm(), need = reach(i) + reach(j);
        if (!(d < need)) continue;
        ++pairs;
        if (pairs == 1 || d / need < worst || (d / need == worst && std::make_pair(i, j) < std::make_pair(first, second))) {
          worst = d / need;
          first = i;
          second = j;
        }
      }
    if (pairs == 0) return;
    const Robot& a = w.robots[first];
    const Robot& c = w.robots[second];
    auto disc = [&](const Robot& r) {
      return r.model.heading() ? num(r.radius) + " + control_point " + num(r.model.control_point) : num(r.radius);
    };
    auto mm = [](double v) {  // to the millimetre
      std::ostringstream o;
      o << std::round(v * 1000.0) / 1000.0;
      return o.str();
    };
    std::string msg = "formation: the slots of '" + a.name + "' and '" + c.name + "' are " +
                      mm((f.slots[first] - f.slots[second]).norm()) + " m apart, closer than their discs allow (" +
                      disc(a) + " and " + disc(c) + " m): they cannot both take their slots";
    if (pairs > 1) msg += "; " + std::to_string(pairs) + " pairs of slots are that close";
    if (f.shape != "offsets" && worst > 0) {
      const double least = std::ceil(f.spacing / worst * 1000.0) / 1000.0;
      msg += "; spacing " + num(least) + " m or more gives every robot room";
    }
    w.warnings.push_back(warning_text(f_, at, msg));
  }

  // The shape's slots d_i (docs/strategies.md "The shape"), followers in world order.
  void compile_formation(World& w) {
    const FormationBlock& b = s_.formation;
    if (!b.set) {
      const ControllerPlugin* plugin = w.controller.type == ControllerType::Plugin
                                           ? find_controller_plugin(w.controller.plugin) : nullptr;
      if (plugin ? plugin->needs_formation : w.controller.type != ControllerType::Apf)
        fail(f_, s_.controller_type.at, std::string("controller type '") + controller_name(w.controller) +
                                            "' needs a 'formation' block with the desired shape (formation: {shape: "
                                            "wedge, spacing: 2.5})");
      return;
    }
    FormationSpec f;
    if (!b.shape.set) fail(f_, b.at, "formation needs 'shape' (column, line, wedge, circle or offsets)");
    f.shape = *b.shape;
    const std::vector<std::string> shapes = {"column", "line", "wedge", "circle", "offsets"};
    if (std::find(shapes.begin(), shapes.end(), f.shape) == shapes.end())
      fail(f_, b.shape.at, "formation.shape must be column, line, wedge, circle or offsets, got '" + f.shape + "'");
    if (f.shape == "offsets") {
      if (b.spacing.set) fail(f_, b.spacing.at, "formation.spacing is not used by shape 'offsets' (the offsets give every slot)");
      if (!b.has_offsets) fail(f_, b.at, "formation shape 'offsets' needs 'offsets: {NAME: [x, y], ...}' for every follower");
    } else {
      if (b.has_offsets) fail(f_, b.offsets_at, "formation.offsets is only for shape 'offsets', not '" + f.shape + "'");
      f.spacing = bounded(b.spacing, f.spacing, 1e-6, 1e4, "formation.spacing", "m");
    }
    const std::size_t n = w.robots.size();
    f.slots.assign(n, Vec2::Zero());
    if (f.shape == "offsets") {
      std::vector<bool> given(n, false);
      for (const NamedVec& o : b.offsets) {
        const std::size_t i = robot_named(w, o.name, o.at, "formation.offsets");
        if (i == w.leader && !o.value.isZero())
          fail(f_, o.at, "formation.offsets: the leader '" + o.name + "' is the formation's origin; its offset must be [0, 0] or absent");
        f.slots[i] = o.value;
        given[i] = true;
      }
      for (std::size_t i = 0; i < n; ++i)
        if (i != w.leader && !given[i])
          fail(f_, b.offsets_at, "formation.offsets gives no slot for robot '" + w.robots[i].name + "'");
    } else {
      const std::vector<Vec2> d = generated_slots(f.shape, n, f.spacing);
      std::size_t k = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (i != w.leader) f.slots[i] = d[++k];
    }
    warn_tight_slots(w, f, b.at);
    if (b.orientation_deg.set) f.angle = *b.orientation_deg * kPi / 180.0;
    f.heading_filter = bounded(b.heading_filter, f.heading_filter, 1e-6, 1e6, "formation.heading_filter", "s");
    f.heading_min_speed = at_most(b.heading_min_speed, f.heading_min_speed, 1e4, "formation.heading_min_speed", "m/s");
    f.formed_tolerance = bounded(b.formed_tolerance, f.formed_tolerance, 1e-6, 1e4, "formation.formed_tolerance", "m");
    w.formation = f;
  }

  // The events, in the order they apply; a fault on a robot already failed is an error.
  void compile_events(World& w) {
    if (s_.succession.set) {
      const std::string& v = *s_.succession;
      if (v == "next_in_order") w.succession = Succession::NextInOrder;
      else if (v == "nearest_to_goal") w.succession = Succession::NearestToGoal;
      else if (v == "virtual") w.succession = Succession::Virtual;
      else fail(f_, s_.succession.at, "leadership.succession must be next_in_order, nearest_to_goal or virtual, got '" + v + "'");
    }
    std::vector<std::pair<Event, const EventSpec*>> list;
    for (const EventSpec& e : s_.events) {
      Event ev;
      ev.at = *e.time;
      if (ev.at < 0) fail(f_, e.time.at, "events: 'at' must be >= 0 s, got " + num(ev.at));
      if (ev.at > w.time.duration)
        fail(f_, e.time.at, "events: at " + num(ev.at) + " s is after the end of the run (time.duration " +
                                num(w.time.duration) + " s)");
      ev.step = static_cast<std::int64_t>(std::ceil(ev.at / w.time.dt - 1e-9));
      const std::string where = "events: " + e.kind;
      if (e.kind == "fail") {
        ev.kind = EventKind::Fail;
        ev.robot = robot_named(w, *e.robot, e.robot.at, where);
        const std::string mode = e.mode.get_or("stop");
        if (mode == "stop") ev.mode = FailMode::Stop;
        else if (mode == "drift") ev.mode = FailMode::Drift;
        else if (mode == "remove") ev.mode = FailMode::Remove;
        else fail(f_, e.mode.at, "events: mode must be stop, drift or remove, got '" + mode + "'");
      } else if (e.kind == "goal") {
        ev.kind = EventKind::Goal;
        ev.value = *e.value;
        for (const Obstacle& o : w.obstacles)
          if (nearest(w, o, o.position, ev.value, 0.0).s < 0)
            fail(f_, e.value.at, "events: the goal " + pt(ev.value) + " lies inside obstacle '" + o.name + "'");
      } else if (e.kind == "add_obstacle") {
        ev.kind = EventKind::AddObstacle;
        const BodySpec& b = e.obstacle;
        for (const Robot& r : w.robots)
          if (r.name == *b.name) fail(f_, b.name.at, "events: add_obstacle: the name '" + *b.name + "' is a robot's");
        for (const Obstacle& o : w.obstacles)
          if (o.name == *b.name) fail(f_, b.name.at, "events: add_obstacle: an obstacle is already named '" + *b.name + "'");
        if (b.radius.set) radius(b.radius, 0, "events: add_obstacle.radius", true);
        Obstacle o = compile_obstacle(f_, b, *b.name, "events: add_obstacle");
        o.present_at_start = false;
        ev.obstacle = w.obstacles.size();
        w.obstacles.push_back(o);
      } else if (e.kind == "remove_obstacle") {
        ev.kind = EventKind::RemoveObstacle;
        ev.obstacle = SIZE_MAX;
        for (std::size_t k = 0; k < w.obstacles.size(); ++k)
          if (w.obstacles[k].name == *e.robot) ev.obstacle = k;
        if (ev.obstacle == SIZE_MAX) fail(f_, e.robot.at, "events: remove_obstacle: no obstacle is named '" + *e.robot + "'");
      } else if (e.kind == "sensor") {
        ev.kind = EventKind::Sensor;
        ev.robot = robot_named(w, *e.robot, e.robot.at, where);
      } else if (e.kind == "link_down" || e.kind == "link_up") {
        ev.kind = e.kind == "link_down" ? EventKind::LinkDown : EventKind::LinkUp;
        if (!s_.has_communication)
          fail(f_, e.kind_at, "events: " + e.kind + " needs a 'communication' block (the graph whose link it changes)");
        ev.robot = robot_named(w, *e.robot, e.robot.at, where);
        ev.other = robot_named(w, *e.other, e.other.at, where);
        if (ev.robot == ev.other) fail(f_, e.other.at, "events: " + e.kind + " pairs '" + *e.robot + "' with itself");
        if (ev.robot > ev.other) std::swap(ev.robot, ev.other);
      } else {
        ev.kind = EventKind::Push;
        ev.robot = robot_named(w, *e.robot, e.robot.at, where);
        ev.value = *e.value;
        if (ev.value.norm() > 1e6) fail(f_, e.value.at, "events: push.impulse must be at most 1e6 N s, got " + pt(ev.value));
      }
      list.emplace_back(ev, &e);
    }
    std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first.step < b.first.step; });
    std::map<std::size_t, const EventSpec*> failed;
    std::set<std::pair<std::size_t, std::size_t>> down;
    std::map<std::size_t, SensingSpec> sensing_now;
    std::vector<char> there(w.obstacles.size(), 0);
    for (std::size_t k = 0; k < w.obstacles.size(); ++k) there[k] = w.obstacles[k].present_at_start;
    for (const auto& [ev, spec] : list) {
      if (ev.kind == EventKind::LinkDown && !down.insert({ev.robot, ev.other}).second)
        fail(f_, spec->kind_at, "events: the link '" + w.robots[ev.robot].name + "', '" + w.robots[ev.other].name +
                                    "' is already down");
      if (ev.kind == EventKind::LinkUp && down.erase({ev.robot, ev.other}) == 0)
        fail(f_, spec->kind_at, "events: the link '" + w.robots[ev.robot].name + "', '" + w.robots[ev.other].name +
                                    "' is not down (link_up restores a link that link_down cut)");
      if (ev.kind == EventKind::Fail || (ev.kind == EventKind::Push && failed.count(ev.robot))) {
        const auto it = failed.find(ev.robot);
        if (it != failed.end()) {
          const bool push = ev.kind == EventKind::Push;
          const bool removed = it->second->mode.get_or("stop") == "remove";
          if (!push || removed)
            fail(f_, spec->robot.at, "events: robot '" + w.robots[ev.robot].name + "' has already failed (at " +
                                         num(*it->second->time) + " s, line " + std::to_string(it->second->at.line + 1) +
                                         (push ? ") and left the world" : ")"));
        }
        if (ev.kind == EventKind::Fail) failed.emplace(ev.robot, spec);
      }
      if (ev.kind == EventKind::AddObstacle) there[ev.obstacle] = 1;
      if (ev.kind == EventKind::RemoveObstacle) {
        if (!there[ev.obstacle])
          fail(f_, spec->robot.at, "events: remove_obstacle: '" + w.obstacles[ev.obstacle].name +
                                       "' is not in the world then (added later, or removed already)");
        there[ev.obstacle] = 0;
        w.obstacles[ev.obstacle].dynamic = true;
      }
      Event applied = ev;
      if (ev.kind == EventKind::Sensor) {
        auto it = sensing_now.emplace(ev.robot, w.sensing[ev.robot]).first;
        it->second = sensing_of(spec->sensing, it->second, "events: sensor");
        applied.sensing = it->second;
      }
      w.events.push_back(applied);
    }
  }

  // Which obstacles move or come and go; their speed must keep contacts detectable.
  void mark_dynamic(World& w) {
    const double rmin = [&] {
      double m = 1e300;
      for (const Robot& r : w.robots) m = std::min(m, r.radius);
      return m;
    }();
    for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
      Obstacle& o = w.obstacles[k];
      if (o.velocity != Vec2::Zero() || !o.present_at_start) o.dynamic = true;
      if (o.dynamic) w.dynamic_obstacles.push_back(k);
      const double move = o.velocity.norm() * w.time.dt;
      if (move >= rmin || move > 2.0)
        fail(f_, s_.dt.set ? s_.dt.at : s_.root,
             "obstacle '" + o.name + "' moves " + num(move) + " m per step (time.dt * |velocity|): it must be below the "
             "smallest robot radius (" + num(rmin) + " m) and 2 m, or contacts could be missed");
    }
  }

  void compile_stall(World& w) {
    const StallBlock& b = s_.stall;
    StallSpec& st = w.stall;
    const StallSpec d;
    st.speed = bounded(b.speed, d.speed, 1e-9, 1e4, "stall.speed", "m/s");
    st.time = bounded(b.time, d.time, 1e-9, 1e9, "stall.time", "s");
    if (b.escape.set) {
      if (*b.escape == "none") st.escape = Escape::None;
      else if (*b.escape == "random_walk") st.escape = Escape::RandomWalk;
      else if (*b.escape == "virtual_obstacle") st.escape = Escape::VirtualObstacle;
      else fail(f_, b.escape.at, "stall.escape must be none, random_walk or virtual_obstacle, got '" + *b.escape + "'");
    }
    const std::vector<std::string> walk = {"walk_distance", "walk_time"};
    const std::vector<std::string> obstacle = {"obstacle_radius", "obstacle_range", "obstacle_repulsion", "obstacle_angle"};
    for (const auto& [key, at] : b.keys) {
      const bool for_walk = std::find(walk.begin(), walk.end(), key) != walk.end();
      const bool for_obstacle = std::find(obstacle.begin(), obstacle.end(), key) != obstacle.end();
      if ((for_walk && st.escape != Escape::RandomWalk) || (for_obstacle && st.escape != Escape::VirtualObstacle) ||
          (key == "max_escapes" && st.escape == Escape::None))
        fail(f_, at, "stall." + key + " is not used by escape '" + (b.escape.set ? *b.escape : std::string("none")) + "'");
    }
    st.walk_distance = bounded(b.walk_distance, d.walk_distance, 1e-6, 1e4, "stall.walk_distance", "m");
    st.walk_time = bounded(b.walk_time, d.walk_time, 1e-9, 1e9, "stall.walk_time", "s");
    st.obstacle_radius = bounded(b.obstacle_radius, d.obstacle_radius, 1e-6, 1e4, "stall.obstacle_radius", "m");
    st.obstacle_range = bounded(b.obstacle_range, d.obstacle_range, 1e-6, 1e4, "stall.obstacle_range", "m");
    st.obstacle_repulsion = bounded(b.obstacle_repulsion, d.obstacle_repulsion, 1e-12, 1e12, "stall.obstacle_repulsion", "m^3/s^2");
    if (b.obstacle_angle.set && std::abs(*b.obstacle_angle) > 90)
      fail(f_, b.obstacle_angle.at, "stall.obstacle_angle must be from -90 to 90 degrees, got " + num(*b.obstacle_angle));
    st.obstacle_angle = b.obstacle_angle.set ? *b.obstacle_angle * kPi / 180.0 : d.obstacle_angle;
    if (b.max_escapes.set && (*b.max_escapes < 1 || *b.max_escapes > 1000000))
      fail(f_, b.max_escapes.at, "stall.max_escapes must be from 1 to 1000000, got " + std::to_string(*b.max_escapes));
    st.max_escapes = b.max_escapes.get_or(d.max_escapes);
  }

  // ---- bodies ----

  void compile_bodies(World& w) {
    if (!s_.has_robots) fail(f_, s_.root, "missing required key 'robots' (a list with exactly one leader)");
    check_work(w);
    // Explicit bodies are known before any generator runs, so random ones avoid them all.
    // Discs, boxes and polygons by their bounding disc (walls and maps are not avoided by
    // generators: a robot placed on one is refused at the start, at its line).
    std::vector<Obstacle> explicit_obstacles(s_.obstacles.size());
    for (std::size_t k = 0; k < s_.obstacles.size(); ++k)
      if (!s_.obstacles[k].generated) {
        const BodySpec& b = s_.obstacles[k].body;
        const std::string where = "obstacles[" + std::to_string(k) + "]";
        if (b.radius.set) radius(b.radius, 0, where + ".radius", true);
        explicit_obstacles[k] = compile_obstacle(f_, b, b.name.get_or("obstacle"), where);
        const Obstacle& o = explicit_obstacles[k];
        if (o.shape != ShapeKind::Wall) placed_.push_back({o.position, o.radius});
      }
    for (std::size_t k = 0; k < s_.robots.size(); ++k)
      if (!s_.robots[k].generated)
        placed_.push_back({*s_.robots[k].body.position,
                           radius(s_.robots[k].body.radius, default_radius_, "robots[" + std::to_string(k) + "].radius")});

    std::size_t index = 0;
    for (const EntrySpec& e : s_.obstacles) {
      const std::string where = "obstacles[" + std::to_string(index++) + "]";
      if (!e.generated) {
        const BodySpec& b = e.body;
        w.obstacles.push_back(explicit_obstacles[index - 1]);
        w.obstacles.back().name = b.name.get_or("obstacle" + std::to_string(w.obstacles.size() - 1));
        name_at_.push_back(b.name.set ? b.name.at : b.at);
        name_generated_.push_back(false);
      } else {
        Body tmpl{default_radius_, default_mass_};
        std::size_t k = 0;
        for (const Placed& p : generate(e.gen, where, "obstacle", tmpl)) {
          w.obstacles.push_back(Obstacle{prefix(e.gen, "obstacle") + std::to_string(k++), p.position, p.radius});
          w.obstacles.back().velocity = e.gen.velocity.get_or(Vec2::Zero());
          name_at_.push_back(e.gen.at);
          name_generated_.push_back(true);
        }
      }
    }
    // The arena's walls, then the map's components, after the listed obstacles.
    if (w.arena && w.arena->walls) {
      w.obstacles.push_back(arena_walls(*w.arena, "arena"));
      name_at_.push_back(s_.arena_at);
      name_generated_.push_back(false);
    }
    if (s_.map.set) {
      const std::size_t before = w.obstacles.size();
      compile_map(f_, s_.map, w);
      for (std::size_t k = before; k < w.obstacles.size(); ++k) {
        name_at_.push_back(s_.map.at);
        name_generated_.push_back(true);
      }
    }
    index = 0;
    std::size_t leaders = 0;
    Loc first_leader_at;
    for (const EntrySpec& e : s_.robots) {
      const std::string where = "robots[" + std::to_string(index++) + "]";
      if (!e.generated) {
        const BodySpec& b = e.body;
        Robot r{b.name.get_or("robot" + std::to_string(w.robots.size())), *b.position,
                b.velocity.get_or(Vec2::Zero()), radius(b.radius, default_radius_, where + ".radius"),
                mass(b.mass, default_mass_, where + ".mass"), RobotModel{}, 0.0};
        r.model = compile_model(f_, s_.default_model, b.model, r.radius, b.radius.set || s_.default_radius.set,
                                w.time.dt, where);
        set_heading(r, b.heading, b.velocity, b.model.set ? b.model.at : b.at, where);
        if (b.leader.get_or(false)) {
          if (leaders++ > 0)
            fail(f_, b.leader.at, "a second leader '" + r.name + "': exactly one robot may have leader: true "
                                  "(the first is on line " + std::to_string(first_leader_at.line + 1) + ")");
          first_leader_at = b.leader.at;
          w.leader = w.robots.size();
        }
        w.robots.push_back(r);
        robot_at_.push_back(b.position.at);
        robot_sensing_.push_back(&b.sensing);
        name_at_.push_back(b.name.set ? b.name.at : b.at);
        name_generated_.push_back(false);
      } else {
        const GeneratorSpec& g = e.gen;
        Body tmpl{radius(g.radius, default_radius_, where + ".radius"), mass(g.mass, default_mass_, where + ".mass")};
        const RobotModel model = compile_model(f_, s_.default_model, g.model, tmpl.radius,
                                               g.radius.set || s_.default_radius.set, w.time.dt, where);
        std::size_t k = 0;
        for (const Placed& p : generate(g, where, "robot", tmpl)) {
          w.robots.push_back(Robot{prefix(g, "robot") + std::to_string(k++), p.position,
                                   g.velocity.get_or(Vec2::Zero()), p.radius, tmpl.mass, RobotModel{}, 0.0});
          w.robots.back().model = model;
          set_heading(w.robots.back(), g.heading, g.velocity, g.model.set ? g.model.at : g.at, where);
          robot_at_.push_back(g.at);
          robot_sensing_.push_back(&g.sensing);
          name_at_.push_back(g.at);
          name_generated_.push_back(true);
        }
      }
    }
    if (w.robots.empty()) fail(f_, s_.robots_at, "robots is empty; a world needs at least its leader");
    if (leaders == 0)
      fail(f_, s_.robots_at, "no robot is the leader; mark exactly one robot with 'leader: true'");
    check_names(w);
  }

  struct Body {
    double radius;
    double mass;
  };

  // A heading model's initial heading: `heading` (degrees), else the direction of the
  // initial velocity, else 0. The velocity must lie along it (forward, unless reverse).
  void set_heading(Robot& r, const Field<double>& heading, const Field<Vec2>& velocity, Loc model_at,
                   const std::string& where) const {
    if (!r.model.heading()) {
      if (heading.set) fail(f_, heading.at, where + ".heading is for a robot with a heading model (model: {type: unicycle} or differential_drive)");
      return;
    }
    const Vec2 v = r.velocity;
    if (heading.set) r.heading = *heading * kPi / 180.0;
    else if (v.norm() > 0) r.heading = std::atan2(v.y(), v.x());
    const Vec2 e(std::cos(r.heading), std::sin(r.heading));
    const double along = v.dot(e), across = v.x() * e.y() - v.y() * e.x();
    const Loc at = velocity.set ? velocity.at : model_at;
    if (std::abs(across) > 1e-9 * std::max(1.0, v.norm()))
      fail(f_, at, where + ".velocity (" + num(v.x()) + ", " + num(v.y()) + ") is off the robot's heading (" +
                       num(r.heading * 180.0 / kPi) + " degrees): a robot with a heading model starts moving along it");
    if (along < 0 && !r.model.reverse)
      fail(f_, at, where + ".velocity points backward, and the model has reverse: false");
    if (std::abs(along) > r.model.max_speed)
      fail(f_, at, where + ".velocity's speed " + num(std::abs(along)) + " m/s is above the model's max_speed (" +
                       num(r.model.max_speed) + " m/s)");
    // Box2D holds single precision: the velocity exactly along the heading it will hold.
    r.velocity = along == 0 ? Vec2::Zero() : Vec2(along * e);
  }

  // How many bodies an entry asks for, as far as its counts say (0 where they are
  // missing or out of range: generate() reports those at their line).
  static std::int64_t planned(const EntrySpec& e) {
    if (!e.generated) return 1;
    const GeneratorSpec& g = e.gen;
    auto ok = [](const Field<std::int64_t>& f) { return f.set && *f >= 1 && *f <= 10000000; };
    if (*g.kind == "grid") return ok(g.rows) && ok(g.cols) ? *g.rows * *g.cols : 0;
    return ok(g.count) ? *g.count : 0;
  }

  // The limits on work (docs/worlds.md, "What else the loader refuses"), before any body is generated: a
  // short file must not ask for hours of generation or simulation.
  void check_work(const World& w) const {
    std::int64_t bodies = 0, robots = 0;
    for (const auto* list : {&s_.obstacles, &s_.robots})
      for (const EntrySpec& e : *list) {
        const std::int64_t n = planned(e);
        bodies += n;
        if (list == &s_.robots) robots += n;
        if (bodies > kMaxBodies)
          fail(f_, e.generated ? e.gen.at : e.body.at,
               "this entry makes the world " + std::to_string(bodies) + " bodies in all; at most " +
                   std::to_string(kMaxBodies) + " are allowed");
      }
    const double work = static_cast<double>(w.time.steps) * static_cast<double>(robots);
    if (work > kMaxRobotSteps)
      fail(f_, s_.duration.set ? s_.duration.at : s_.time_at,
           "steps x robots = " + num(work) + "; at most " + num(kMaxRobotSteps) +
               " are allowed (shorten time.duration, raise time.dt, or use fewer robots)");
  }

  static std::string prefix(const GeneratorSpec& g, const char* kind) { return g.name.get_or(kind); }

  std::int64_t count_of(const Field<std::int64_t>& f, const std::string& key, Loc at) const {
    if (!f.set) fail(f_, at, key + " is required");
    if (*f < 1 || *f > 10000000) fail(f_, f.at, key + " must be from 1 to 10000000, got " + std::to_string(*f));
    return *f;
  }

  template <class T>
  const T& need(const Field<T>& f, const std::string& key, Loc at) const {
    if (!f.set) fail(f_, at, key + " is required for this generator");
    return f.value;
  }

  std::vector<Placed> generate(const GeneratorSpec& g, const std::string& where, const char* kind, const Body& tmpl) {
    const std::string type = *g.kind;
    std::vector<Placed> out;
    if (kind == std::string("obstacle")) need(g.radius, where + ".radius", g.at);
    const double r = kind == std::string("obstacle") ? radius(g.radius, 0, where + ".radius", true) : tmpl.radius;
    if (type == "grid") {
      const Vec2 origin = need(g.origin, where + ".origin", g.at);
      const std::int64_t rows = count_of(g.rows, where + ".rows", g.at);
      const std::int64_t cols = count_of(g.cols, where + ".cols", g.at);
      const Vec2 sp = need(g.spacing, where + ".spacing", g.at);
      if (!(sp.x() > 0 && sp.y() > 0)) fail(f_, g.spacing.at, where + ".spacing must be > 0 m");
      if (rows * cols > 10000000) fail(f_, g.rows.at, where + " makes more than 10000000 bodies");
      for (std::int64_t i = 0; i < rows; ++i)
        for (std::int64_t j = 0; j < cols; ++j) {
          tick();
          out.push_back({origin + Vec2(static_cast<double>(j) * sp.x(), static_cast<double>(i) * sp.y()), r});
        }
    } else if (type == "ring") {
      const Vec2 c = need(g.center, where + ".center", g.at);
      const double R = need(g.ring_radius, where + ".ring_radius", g.at);
      if (!(R > 0)) fail(f_, g.ring_radius.at, where + ".ring_radius must be > 0 m, got " + num(R));
      const std::int64_t n = count_of(g.count, where + ".count", g.at);
      const double a0 = g.start_angle.get_or(0.0) * kPi / 180.0;
      for (std::int64_t k = 0; k < n; ++k) {
        tick();
        const double a = a0 + 2.0 * kPi * static_cast<double>(k) / static_cast<double>(n);
        out.push_back({c + R * Vec2(std::cos(a), std::sin(a)), r});
      }
    } else if (type == "random") {
      const Vec2 lo = need(g.region_min, where + ".region", g.at);
      const Vec2 hi = need(g.region_max, where + ".region", g.at);
      if (!(lo.x() + 2 * r < hi.x() && lo.y() + 2 * r < hi.y()))
        fail(f_, g.region_max.at, where + ".region must be wider and taller than one body (2 x radius " + num(r) +
                                      " m), with max above and right of min");
      const std::int64_t n = count_of(g.count, where + ".count", g.at);
      const double sep = g.min_separation.get_or(0.0);
      if (sep < 0) fail(f_, g.min_separation.at, where + ".min_separation must be >= 0 m");
      const std::int64_t attempts = g.max_attempts.get_or(1000);
      if (attempts < 1 || attempts > 1000000)
        fail(f_, g.max_attempts.at, where + ".max_attempts must be from 1 to 1000000, got " + std::to_string(attempts));
      double biggest = r;
      for (const Placed& p : placed_) biggest = std::max(biggest, p.radius);
      PlacedHash hash(r + biggest + sep);
      for (std::size_t k = 0; k < placed_.size(); ++k) hash.add(k, placed_[k].position, placed_[k].radius);
      for (std::int64_t k = 0; k < n; ++k) {
        bool ok = false;
        Vec2 p;
        for (std::int64_t a = 0; a < attempts && !ok; ++a) {
          tick();
          const double x = rng_->uniform(lo.x() + r, hi.x() - r);
          const double y = rng_->uniform(lo.y() + r, hi.y() - r);
          p = Vec2(x, y);
          ok = !hash.first_closer(p, r, sep);
        }
        if (!ok)
          fail(f_, g.at, "could not place " + std::string(kind) + " " + std::to_string(k + 1) + " of " +
                             std::to_string(n) + " in " + where + ".region with min_separation " + num(sep) +
                             " m after " + std::to_string(attempts) +
                             " attempts; enlarge the region, lower count or min_separation");
        hash.add(placed_.size(), p, r);
        placed_.push_back({p, r});
        out.push_back({p, r});
      }
    } else {
      fail(f_, g.kind.at, where + ".generate must be grid, ring or random, got '" + type + "'");
    }
    for (const Placed& p : out)
      if (!(std::abs(p.position.x()) <= 1e5 && std::abs(p.position.y()) <= 1e5))
        fail(f_, g.at, where + " places a body at " + pt(p.position) +
                           ", beyond +-1e5 m (Box2D computes in single precision)");
    if (type != "random")
      for (const Placed& p : out) placed_.push_back(p);
    return out;
  }

  void check_names(const World& w) {
    std::map<std::string, std::size_t> seen;
    std::vector<const std::string*> names;
    for (const Obstacle& o : w.obstacles) names.push_back(&o.name);
    for (const Robot& r : w.robots) names.push_back(&r.name);
    for (std::size_t k = 0; k < names.size(); ++k) {
      tick();
      auto [it, fresh] = seen.emplace(*names[k], k);
      if (!fresh)
        fail(f_, name_at_[k], "duplicate name '" + *names[k] + "' (first used on line " +
                                  std::to_string(name_at_[it->second].line + 1) + ")" +
                                  (name_generated_[k] || name_generated_[it->second]
                                       ? "; give generators distinct 'name' prefixes"
                                       : ""));
    }
  }

  void check_start(const World& w) {
    const double rmax = w.max_robot_radius();
    PlacedHash robots(2 * rmax);
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      tick();
      const Robot& a = w.robots[i];
      if (const auto hit = robots.first_closer(a.position, a.radius))
        fail(f_, robot_at_[i], "robot '" + a.name + "' at " + pt(a.position) + " overlaps robot '" +
                                   w.robots[hit.id].name + "' at the start (surface gap " + num(hit.gap) + " m)");
      robots.add(i, a.position, a.radius);
    }
    // Discs through the hash, as always; every other shape by its nearest point (docs/rooms.md).
    double disc_max = 0;
    for (const Obstacle& o : w.obstacles)
      if (o.disc()) disc_max = std::max(disc_max, o.radius);
    PlacedHash obstacles(rmax + std::max(disc_max, 1e-9));
    for (std::size_t k = 0; k < w.obstacles.size(); ++k)
      if (w.obstacles[k].present_at_start && w.obstacles[k].disc())
        obstacles.add(k, w.obstacles[k].position, w.obstacles[k].radius);
    std::vector<std::size_t> shapes;
    for (std::size_t k = 0; k < w.obstacles.size(); ++k)
      if (w.obstacles[k].present_at_start && !w.obstacles[k].disc() && w.obstacles[k].dynamic) shapes.push_back(k);
    detail::ObstacleGrid grid;
    const bool any_static_shape = std::any_of(w.obstacles.begin(), w.obstacles.end(),
                                              [](const Obstacle& o) { return !o.disc() && !o.dynamic; });
    if (any_static_shape) grid.build(w, rmax, detail::ObstacleGrid::NotDiscs);  // the hash has the discs
    auto overlap = [&](std::size_t i, std::size_t k, double gap) {
      const Robot& a = w.robots[i];
      fail(f_, robot_at_[i], "robot '" + a.name + "' at " + pt(a.position) + " overlaps obstacle '" + w.obstacles[k].name +
                                 "' at the start (surface gap " + num(gap) + " m)");
    };
    // A robot deep inside a solid shape is near none of its edges: its centre is tested
    // against each static box and polygon whose bounds hold it, and against the map's cells.
    struct Solid {
      std::size_t k;
      double x0, y0, x1, y1;
    };
    std::vector<Solid> solids;
    for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
      const Obstacle& o = w.obstacles[k];
      if (o.dynamic || (o.shape != ShapeKind::Box && o.shape != ShapeKind::Polygon)) continue;
      Solid b{k, INFINITY, INFINITY, -INFINITY, -INFINITY};
      for (const Vec2& v : o.outline) {
        b.x0 = std::min(b.x0, o.position.x() + v.x());
        b.y0 = std::min(b.y0, o.position.y() + v.y());
        b.x1 = std::max(b.x1, o.position.x() + v.x());
        b.y1 = std::max(b.y1, o.position.y() + v.y());
      }
      solids.push_back(b);
    }
    auto inside_overlap = [&](std::size_t i, std::size_t k) {
      overlap(i, k, nearest(w, w.obstacles[k], w.obstacles[k].position, w.robots[i].position, w.robots[i].radius).s);
    };
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      tick();
      const Robot& a = w.robots[i];
      if (const auto hit = obstacles.first_closer(a.position, a.radius)) overlap(i, hit.id, hit.gap);
      if (any_static_shape)
        grid.for_each_near(a.position, a.radius, [&](std::size_t k, const detail::Near& nr) {
          if (nr.s <= 0) overlap(i, k, nr.s);
        });
      const Vec2& p = a.position;
      for (const Solid& b : solids)
        if (p.x() >= b.x0 && p.x() <= b.x1 && p.y() >= b.y0 && p.y() <= b.y1 &&
            detail::inside_solid(nullptr, w.obstacles[b.k], w.obstacles[b.k].position, p))
          inside_overlap(i, b.k);
      if (w.map)
        if (const std::uint32_t label = w.map->label_at(p); label > 0) inside_overlap(i, w.map->first_obstacle + label - 1);
      for (std::size_t k : shapes) {
        const double gap = nearest(w, w.obstacles[k], w.obstacles[k].position, a.position, a.radius).s;
        if (gap <= 0) overlap(i, k, gap);
      }
    }
    const Robot& leader = w.robots[w.leader];
    for (const Obstacle& o : w.obstacles)
      if (!o.dynamic && nearest(w, o, o.position, w.goal.position, leader.radius).s < 0)
        fail(f_, s_.goal_position.at, "goal " + pt(w.goal.position) + " lies inside obstacle '" + o.name +
                                          "' (the leader's centre cannot get there)");
    if (w.arena) {
      auto inside = [&](const Vec2& p) {
        return p.x() >= w.arena->min.x() && p.y() >= w.arena->min.y() && p.x() <= w.arena->max.x() &&
               p.y() <= w.arena->max.y();
      };
      for (std::size_t i = 0; i < w.robots.size(); ++i)
        if (!inside(w.robots[i].position))
          fail(f_, robot_at_[i], "robot '" + w.robots[i].name + "' at " + pt(w.robots[i].position) +
                                     " starts outside the arena");
      if (!inside(w.goal.position)) fail(f_, s_.goal_position.at, "goal " + pt(w.goal.position) + " is outside the arena");
    }
  }

  // Box2D detects contacts between steps only: a robot moving less than its radius per
  // step cannot pass through anything unseen, and Box2D clamps moves above 2 m a step.
  void check_step_size(const World& w) {
    double rmin = w.robots.front().radius;
    for (const Robot& r : w.robots) rmin = std::min(rmin, r.radius);
    const double move = w.time.dt * w.controller.max_speed;
    const Loc at = s_.dt.set ? s_.dt.at : (s_.max_speed.set ? s_.max_speed.at : s_.root);
    if (move >= rmin || move >= 2.0)
      fail(f_, at, "time.dt * controller.max_speed = " + num(move) +
                       " m per step must be below the smallest robot radius (" + num(rmin) +
                       " m) and below 2 m, or contacts could be missed; lower time.dt");
  }

  // Asks the caller's check every 16384 calls: generating and checking a million bodies
  // takes seconds, and Ctrl-C must end it within 100 ms.
  void tick() {
    if ((++ticks_ & 16383) == 0 && cancelled_ && cancelled_()) throw Cancelled("stopped while loading " + f_);
  }

  const WorldSpec& s_;
  const std::string f_;
  const CancelCheck& cancelled_;
  std::uint64_t ticks_ = 0;
  double default_radius_ = 0.5, default_mass_ = 1.0;
  std::unique_ptr<Rng> rng_;
  std::vector<Placed> placed_;
  std::vector<const SensingBlock*> robot_sensing_;
  std::vector<Loc> robot_at_, name_at_;
  std::unordered_map<std::string, std::size_t> robot_index_;  // robot names, once the robots are compiled
  std::vector<bool> name_generated_;
};

}  // namespace

std::string unknown_controller_type(const std::string& name) {
  std::string names;
  for (const std::string& n : controller_types()) names += (names.empty() ? "" : ", ") + n;
  return "controller.type '" + name + "' is unknown (known: " + names + "; a plug-in's type needs --plugin LIB.so)";
}

World compile(const WorldSpec& spec, const CancelCheck& cancelled) { return Compiler(spec, cancelled).run(); }

}  // namespace detail
}  // namespace formation
