// Controllers added at run time (plugin.hpp): the registry, the schema checks, the
// shared-library loader, and the one Controller that runs a CustomController.
#include <formation/plugin.hpp>

#include "avoidance.hpp"
#include "registry.hpp"

#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <set>
#include <sstream>

namespace formation {

// ---- parameters -------------------------------------------------------------

namespace {
template <class T>
const T& param(const std::map<std::string, ParamValue>& values, const std::string& key, const char* kind) {
  const auto it = values.find(key);
  if (it == values.end()) throw std::out_of_range("controller." + key + " is not a parameter of this controller");
  if (const T* v = std::get_if<T>(&it->second)) return *v;
  throw std::out_of_range(std::string("controller.") + key + " is not a " + kind);
}
}  // namespace

double PluginParams::number(const std::string& key) const { return param<double>(values_, key, "number"); }
std::int64_t PluginParams::integer(const std::string& key) const {
  return param<std::int64_t>(values_, key, "whole number");
}
bool PluginParams::flag(const std::string& key) const { return param<bool>(values_, key, "flag"); }
const std::string& PluginParams::text(const std::string& key) const { return param<std::string>(values_, key, "text"); }

ParamSpec ParamSpec::number(std::string name, double fallback, double min, double max, std::string unit,
                            std::string help, bool above_min) {
  ParamSpec p;
  p.name = std::move(name);
  p.kind = Kind::Number;
  p.fallback = fallback;
  p.min = min;
  p.max = max;
  p.above_min = above_min;
  p.unit = std::move(unit);
  p.help = std::move(help);
  return p;
}

ParamSpec ParamSpec::integer(std::string name, std::int64_t fallback, std::int64_t min, std::int64_t max,
                             std::string help) {
  ParamSpec p;
  p.name = std::move(name);
  p.kind = Kind::Integer;
  p.fallback = fallback;
  p.min = static_cast<double>(min);
  p.max = static_cast<double>(max);
  p.help = std::move(help);
  return p;
}

ParamSpec ParamSpec::flag(std::string name, bool fallback, std::string help) {
  ParamSpec p;
  p.name = std::move(name);
  p.kind = Kind::Flag;
  p.fallback = fallback;
  p.help = std::move(help);
  return p;
}

ParamSpec ParamSpec::text(std::string name, std::string fallback, std::vector<std::string> choices, std::string help) {
  ParamSpec p;
  p.name = std::move(name);
  p.kind = Kind::Text;
  p.fallback = std::move(fallback);
  p.choices = std::move(choices);
  p.help = std::move(help);
  return p;
}

std::string controller_name(const ControllerParams& c) {
  return c.type == ControllerType::Plugin ? c.plugin : std::string(controller_type_name(c.type));
}

ControlView::~ControlView() = default;

double ControlView::heading(std::size_t i) const {
  const State& s = state();
  if (!s.heading.empty()) return s.heading[i];
  const Vec2& v = s.velocity[i];
  return v.norm() > 0 ? std::atan2(v.y(), v.x()) : 0.0;
}

double ControlView::speed(std::size_t i) const {
  const State& s = state();
  return s.speed.empty() ? s.velocity[i].norm() : s.speed[i];
}

double ControlView::angular_velocity(std::size_t i) const {
  const State& s = state();
  return s.angular_velocity.empty() ? 0.0 : s.angular_velocity[i];
}
CustomController::~CustomController() = default;

// ---- the registry -----------------------------------------------------------

namespace {

struct Registry {
  std::mutex mutex;
  std::deque<ControllerPlugin> plugins;  // a deque: pointers to its elements stay valid
  std::vector<std::string> libraries;
};

Registry& registry() {
  static Registry r;
  return r;
}

bool is_name(const std::string& s) {
  if (s.empty() || s.size() > 64 || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  return std::all_of(s.begin(), s.end(), [](char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_'; });
}

// Every key some built-in controller reads (a plug-in may not reuse one: the loader
// parses those itself).
const std::set<std::string>& builtin_keys() {
  static const std::set<std::string> keys = [] {
    std::set<std::string> k;
    for (const detail::Strategy& s : detail::strategies())
      for (const std::string& key : detail::controller_keys(s.type)) k.insert(key);
    return k;
  }();
  return keys;
}

std::string check_param(const ParamSpec& p) {
  if (!is_name(p.name)) return "parameter name '" + p.name + "' must be lower case letters, digits and '_'";
  if (builtin_keys().count(p.name))
    return "parameter '" + p.name + "' is a built-in controller key; give it another name";
  switch (p.kind) {
    case ParamSpec::Kind::Number: {
      const double* v = std::get_if<double>(&p.fallback);
      if (!v) return "parameter '" + p.name + "': the default of a number must be a double";
      if (std::isnan(p.min) || std::isnan(p.max) || p.min > p.max) return "parameter '" + p.name + "': min > max";
      if (!std::isfinite(*v) || *v < p.min || *v > p.max || (p.above_min && *v == p.min))
        return "parameter '" + p.name + "': its default is outside its own range";
      break;
    }
    case ParamSpec::Kind::Integer: {
      const std::int64_t* v = std::get_if<std::int64_t>(&p.fallback);
      if (!v) return "parameter '" + p.name + "': the default of a whole number must be an int64";
      if (p.min > p.max) return "parameter '" + p.name + "': min > max";
      if (static_cast<double>(*v) < p.min || static_cast<double>(*v) > p.max)
        return "parameter '" + p.name + "': its default is outside its own range";
      break;
    }
    case ParamSpec::Kind::Flag:
      if (!std::holds_alternative<bool>(p.fallback)) return "parameter '" + p.name + "': the default of a flag must be a bool";
      break;
    case ParamSpec::Kind::Text: {
      const std::string* v = std::get_if<std::string>(&p.fallback);
      if (!v) return "parameter '" + p.name + "': the default of a text must be a string";
      if (!p.choices.empty() && std::find(p.choices.begin(), p.choices.end(), *v) == p.choices.end())
        return "parameter '" + p.name + "': its default is not one of its choices";
      break;
    }
  }
  return {};
}

}  // namespace

void register_controller(ControllerPlugin plugin) {
  const std::string who = "controller plug-in '" + plugin.name + "'";
  if (!is_name(plugin.name)) throw PluginError(who + ": a name is lower case letters, digits and '_', starting with a letter");
  if (!plugin.make) throw PluginError(who + ": no factory (make)");
  std::set<std::string> seen;
  for (const ParamSpec& p : plugin.params) {
    const std::string problem = check_param(p);
    if (!problem.empty()) throw PluginError(who + ": " + problem);
    if (!seen.insert(p.name).second) throw PluginError(who + ": parameter '" + p.name + "' is declared twice");
  }
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const detail::Strategy& s : detail::strategies())
    if (plugin.name == s.name) throw PluginError(who + ": a built-in controller has that name");
  for (const ControllerPlugin& p : r.plugins)
    if (p.name == plugin.name) throw PluginError(who + " is registered already");
  r.plugins.push_back(std::move(plugin));
}

std::vector<std::string> controller_types() {
  std::vector<std::string> out;
  for (const detail::Strategy& s : detail::strategies()) out.push_back(s.name);
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const ControllerPlugin& p : r.plugins) out.push_back(p.name);
  return out;
}

const ControllerPlugin* find_controller_plugin(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const ControllerPlugin& p : r.plugins)
    if (p.name == name) return &p;
  return nullptr;
}

void load_plugin(const std::string& path) {
  char resolved[PATH_MAX];
  if (!::realpath(path.c_str(), resolved)) throw PluginError("plug-in '" + path + "': no such file");
  const std::string full = resolved;
  Registry& r = registry();
  {
    const std::lock_guard<std::mutex> lock(r.mutex);
    if (std::find(r.libraries.begin(), r.libraries.end(), full) != r.libraries.end()) return;
  }
  // RTLD_NOW: a missing symbol is an error here, not a crash in the middle of a run.
  void* handle = ::dlopen(full.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    throw PluginError("plug-in '" + path + "' cannot be loaded: " + (why ? why : "unknown reason"));
  }
  auto abi = reinterpret_cast<int (*)()>(::dlsym(handle, "formation_plugin_abi"));
  auto reg = reinterpret_cast<void (*)()>(::dlsym(handle, "formation_plugin_register"));
  if (!abi || !reg) {
    ::dlclose(handle);
    throw PluginError("plug-in '" + path + "' is not a formation plug-in (it defines no FORMATION_PLUGIN)");
  }
  if (abi() != FORMATION_PLUGIN_ABI) {
    const int theirs = abi();
    ::dlclose(handle);
    throw PluginError("plug-in '" + path + "' was built for plug-in ABI " + std::to_string(theirs) +
                      ", this formation has ABI " + std::to_string(FORMATION_PLUGIN_ABI) + "; rebuild it");
  }
  // All or nothing: a registration that throws (anything at all) half-way takes back the
  // controllers it had registered, and the library is not recorded, so loading it again
  // tries the whole registration again.
  std::size_t before = 0;
  {
    const std::lock_guard<std::mutex> lock(r.mutex);
    before = r.plugins.size();
  }
  auto undo = [&] {
    const std::lock_guard<std::mutex> lock(r.mutex);
    r.plugins.resize(std::min(before, r.plugins.size()));
  };
  try {
    reg();
  } catch (const std::exception& e) {
    undo();
    throw PluginError("plug-in '" + path + "': its registration failed: " + e.what());
  } catch (...) {
    undo();
    throw PluginError("plug-in '" + path + "': its registration threw an exception that is not a std::exception");
  }
  // The library stays loaded: its code runs the controllers it registered.
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.libraries.push_back(full);
}

std::vector<std::string> loaded_plugins() {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  return r.libraries;
}

// ---- the controller that runs a plug-in --------------------------------------

namespace detail {
namespace {

class PluginController final : public Controller, private ControlView {
 public:
  PluginController(const World& w, std::unique_ptr<CustomController> law, std::string name)
      : Controller(w), avoid_(w, sensing(), target_), track_(w), impl_(std::move(law)) {
    name_ = std::move(name);
    if (!impl_) throw PluginError("controller '" + name_ + "' made no controller");
  }

 private:
  void commands(const State& s, std::vector<Vec2>& u) override {
    const World& w = world_;
    const std::size_t n = w.robots.size();
    state_ = &s;
    track_.track(Controller::leader_position(s), Controller::leader_velocity(s), reference_, team_);
    avoid_.update(s);
    const PointGrid& grid = avoid_.grid();
    slot_of_.assign(n, SIZE_MAX);
    for (std::size_t slot = 0; slot < grid.size(); ++slot) slot_of_[grid.id(slot)] = slot;
    u.assign(n, Vec2::Zero());
    try {
      impl_->compute(*this, u);
    } catch (const PluginError&) {
      throw;
    } catch (const std::exception& e) {
      throw PluginError("controller '" + name_ + "' failed at step " + std::to_string(s.step) + ": " + e.what());
    } catch (...) {
      throw PluginError("controller '" + name_ + "' failed at step " + std::to_string(s.step) +
                        ": it threw an exception that is not a std::exception");
    }
    if (u.size() != n)
      throw PluginError("controller '" + name_ + "' resized its commands to " + std::to_string(u.size()) +
                        " (the world has " + std::to_string(n) + " robots)");
    for (std::size_t i = 0; i < n; ++i) {
      if (!member(i)) continue;
      if (!std::isfinite(u[i].x()) || !std::isfinite(u[i].y())) {
        std::ostringstream m;
        m << "controller '" << name_ << "' commanded a non-finite acceleration (" << u[i].x() << ", "
          << u[i].y() << ") for robot '" << w.robots[i].name << "' at step " << s.step;
        throw PluginError(m.str());
      }
      u[i] = apf::saturate(w.controller, u[i], s.velocity[i], w.time.dt);
    }
    state_ = nullptr;
  }

  // ControlView
  const World& world() const override { return world_; }
  const State& state() const override { return *state_; }
  const Team& team() const override { return team_; }
  const Reference& reference() const override { return reference_; }
  const Vec2& goal() const override { return goal_; }
  std::optional<Vec2> carrot() const override { return Controller::carrot(); }
  Vec2 leader_position() const override { return Controller::leader_position(*state_); }
  Vec2 leader_velocity() const override { return Controller::leader_velocity(*state_); }
  bool member(std::size_t i) const override { return i < team_.member.size() && team_.member[i] != 0; }
  bool leads(std::size_t i) const override { return i < team_.member.size() && team_.leads(i); }

  Vec2 avoidance(std::size_t i) const override {
    Vec2 a = Vec2::Zero();
    if (i < slot_of_.size() && slot_of_[i] != SIZE_MAX) avoid_.add(slot_of_[i], a, virtual_obstacles_);
    return a;
  }

  void neighbours(std::size_t i, double within, std::vector<std::size_t>& out) const override {
    out.clear();
    if (i >= slot_of_.size() || slot_of_[i] == SIZE_MAX || !(within >= 0)) return;
    const PointGrid& g = avoid_.grid();
    const Vec2 p = g.position(slot_of_[i]);
    const double w2 = within * within;
    auto near = [&](double x, double y) { return (x - p.x()) * (x - p.x()) + (y - p.y()) * (y - p.y()) <= w2; };
    const double rings = std::ceil(within / g.cell());
    if (rings <= 32) {
      g.for_each_slot_near(slot_of_[i], [&](std::size_t k) {
        if (near(g.x(k), g.y(k))) out.push_back(g.id(k));
      }, std::max(1, static_cast<int>(rings)));
    } else {
      for (std::size_t k = 0; k < g.size(); ++k)
        if (g.id(k) != i && near(g.x(k), g.y(k))) out.push_back(g.id(k));
    }
    std::sort(out.begin(), out.end());
  }

  Avoidance avoid_;
  Tracker track_;
  std::unique_ptr<CustomController> impl_;
  const State* state_ = nullptr;
  std::vector<std::size_t> slot_of_;
};

}  // namespace

std::unique_ptr<Controller> make_plugin(const World& w) {
  const ControllerPlugin* p = find_controller_plugin(w.controller.plugin);
  if (!p) throw PluginError("controller type '" + w.controller.plugin + "' is not registered (load its plug-in first)");
  std::unique_ptr<CustomController> law;
  try {
    law = p->make(w);
  } catch (const PluginError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError("controller '" + p->name + "' could not be made: " + e.what());
  } catch (...) {
    throw PluginError("controller '" + p->name + "' could not be made: its factory threw an exception that is not a "
                      "std::exception");
  }
  return std::make_unique<PluginController>(w, std::move(law), p->name);
}

}  // namespace detail

std::unique_ptr<Controller> make_custom_controller(const World& world, std::unique_ptr<CustomController> law,
                                                   const std::string& name) {
  return std::make_unique<detail::PluginController>(world, std::move(law), name);
}
}  // namespace formation
