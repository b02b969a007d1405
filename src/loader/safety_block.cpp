#include "safety_block.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace formation::detail {

void parse_safety(const Reader& p, const YAML::Node& v, SafetyBlock& b) {
  b.set = true;
  b.at = p.loc(v);
  for (auto& [k, x] : p.keys(v, "safety", schema_keys("safety"))) {
    const std::string key = "safety." + k;
    const YAML::Node& node = x;
    auto number = [&](Field<double>& f) { p.set(f, node, [&](auto& n) { return p.number(n, key); }); };
    if (k == "type") p.set(b.type, node, [&](auto& n) { return p.string(n, key); });
    else if (k == "gain") number(b.gain);
    else if (k == "margin") number(b.margin);
    else if (k == "range") number(b.range);
    else if (k == "time_horizon") number(b.time_horizon);
    else if (k == "time_horizon_obstacle") number(b.time_horizon_obstacle);
    else if (k == "neighbor_dist") number(b.neighbor_dist);
    else p.set(b.max_neighbors, node, [&](auto& n) { return p.integer(n, key); });
  }
}

void compile_safety(const std::string& file, const SafetyBlock& b, World& w) {
  SafetySpec& s = w.safety;
  if (!b.set) return;
  const std::string type = b.type.get_or("none");
  if (type == "none") s.type = SafetyType::None;
  else if (type == "cbf") s.type = SafetyType::Cbf;
  else if (type == "orca") s.type = SafetyType::Orca;
  else fail(file, b.type.at, "safety.type must be none, cbf or orca, got '" + type + "'");
  // Each filter's own keys; the other's are errors at their line.
  const std::vector<std::pair<const char*, const Field<double>*>> cbf = {{"gain", &b.gain}, {"range", &b.range}};
  const std::vector<std::pair<const char*, const Field<double>*>> orca = {
      {"time_horizon", &b.time_horizon}, {"time_horizon_obstacle", &b.time_horizon_obstacle},
      {"neighbor_dist", &b.neighbor_dist}};
  auto refuse = [&](const std::vector<std::pair<const char*, const Field<double>*>>& keys, const char* owner) {
    for (const auto& [name, f] : keys)
      if (f->set)
        fail(file, f->at, std::string("safety.") + name + " is for type " + owner + ", not " + type);
  };
  if (s.type != SafetyType::Cbf) refuse(cbf, "cbf");
  if (s.type != SafetyType::Orca) refuse(orca, "orca");
  if (s.type != SafetyType::Orca && b.max_neighbors.set)
    fail(file, b.max_neighbors.at, "safety.max_neighbors is for type orca, not " + type);
  if (s.type == SafetyType::None && b.margin.set) fail(file, b.margin.at, "safety.margin is for type cbf or orca");
  auto positive = [&](const Field<double>& f, double fallback, const char* key, const char* unit) {
    if (!f.set) return fallback;
    if (!(*f > 0) || *f > 1e6) fail(file, f.at, std::string("safety.") + key + " must be > 0 " + unit + " (and at most 1e6), got " + shown(*f));
    return *f;
  };
  s.gain = positive(b.gain, s.gain, "gain", "s/m^2");
  if (s.type == SafetyType::Cbf && !b.gain.set && !w.robots.empty()) {
    // The default scales with the robots (docs/safety.md "The gain"): gamma = 1 /
    // sqrt(2 A rho^3), A = 2 max_accel, rho the smallest robot's radius (its control-point
    // disc for a heading model). Then at h* = sqrt(2 A rho), the relative speed a pair
    // can brake away from within one radius, gamma h*^3 = 2 A: the barrier lets a pair
    // close at twice its joint braking there, whatever the robots' size. 1 s/m^2 for the
    // default robots (0.5 m, 2 m/s^2).
    double rho = std::numeric_limits<double>::infinity();
    for (const Robot& r : w.robots) rho = std::min(rho, r.control_radius());
    const double A = 2 * w.controller.max_accel;
    s.gain = std::clamp(1 / std::sqrt(2 * A * rho * rho * rho), 1e-6, 1e6);
  }
  s.range = positive(b.range, s.range, "range", "m");
  s.time_horizon = positive(b.time_horizon, s.time_horizon, "time_horizon", "s");
  s.time_horizon_obstacle = positive(b.time_horizon_obstacle, s.time_horizon_obstacle, "time_horizon_obstacle", "s");
  s.neighbor_dist = positive(b.neighbor_dist, s.neighbor_dist, "neighbor_dist", "m");
  if (b.margin.set) {
    if (!(*b.margin >= 0) || *b.margin > 1e4) fail(file, b.margin.at, "safety.margin must be from 0 to 1e4 m, got " + shown(*b.margin));
    s.margin = *b.margin;
  }
  if (b.max_neighbors.set) {
    if (*b.max_neighbors < 0 || *b.max_neighbors > 1000)
      fail(file, b.max_neighbors.at, "safety.max_neighbors must be from 0 to 1000, got " + std::to_string(*b.max_neighbors));
    s.max_neighbors = *b.max_neighbors;
  }
}

}  // namespace formation::detail
