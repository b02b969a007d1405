#include "expect_block.hpp"

#include <algorithm>
#include <sstream>

namespace formation::detail {

namespace {

std::string expect_num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

double positive_value(const std::string& file, const Field<double>& f, const std::string& key, const std::string& unit) {
  if (!(*f > 0)) fail(file, f.at, key + " must be > 0 " + unit + ", got " + expect_num(*f));
  return *f;
}

double non_negative_value(const std::string& file, const Field<double>& f, const std::string& key) {
  if (*f < 0) fail(file, f.at, key + " must be >= 0, got " + expect_num(*f));
  return *f;
}

}  // namespace

void parse_expect(const Reader& p, const YAML::Node& v, WorldSpec& w) {
  for (auto& [k, x] : p.keys(v, "expect", schema_keys("expect"))) {
    const std::string key = "expect." + k;
    const YAML::Node& node = x;  // clang 14 cannot capture a structured binding
    auto boolean = [&](Field<bool>& f) { p.set(f, node, [&](auto& n) { return p.boolean(n, key); }); };
    auto number = [&](Field<double>& f) { p.set(f, node, [&](auto& n) { return p.number(n, key); }); };
    if (k == "collision_free") boolean(w.expect_collision_free);
    else if (k == "stalled") boolean(w.expect_stalled);
    else if (k == "connected") boolean(w.expect_connected);
    else if (k == "connected_at_end") boolean(w.expect_connected_at_end);
    else if (k == "formed_at_end") boolean(w.expect_formed_at_end);
    else if (k == "formed_within") number(w.expect_formed_within);
    else if (k == "shape_error_below") number(w.expect_shape_error_below);
    else if (k == "goal_distance_below") number(w.expect_goal_distance_below);
    else if (k == "follower_distance_below") number(w.expect_follower_distance_below);
    else if (k == "formed_after") number(w.expect_formed_after);
    else if (k == "recovered_within") number(w.expect_recovered_within);
    else if (k == "reach_goal_within") number(w.expect_reach_goal_within);
    else if (k == "touch_goal_within") number(w.expect_touch_goal_within);
    else if (k == "leader_after") p.set(w.expect_leader_after, node, [&](auto& n) { return p.string(n, key); });
    else if (k == "safety_infeasible_below")
      p.set(w.expect_safety_infeasible_below, node, [&](auto& n) { return p.integer(n, key); });
    else p.set(w.expect_contacts_at_most, node, [&](auto& n) { return p.integer(n, key); });
  }
}

void compile_expect(const std::string& file, const WorldSpec& s, World& w) {
  Expect& x = w.expect;
  // The keys that measure a shape need one.
  for (const Field<double>* f : {&s.expect_formed_within, &s.expect_shape_error_below, &s.expect_formed_after})
    if (f->set && !w.formation)
      fail(file, f->at,
           std::string(f == &s.expect_formed_within    ? "expect.formed_within"
                       : f == &s.expect_formed_after   ? "expect.formed_after"
                                                       : "expect.shape_error_below") +
               " needs a 'formation' block: there is no shape to measure against");
  if (s.expect_formed_at_end.set && !w.formation)
    fail(file, s.expect_formed_at_end.at, "expect.formed_at_end needs a 'formation' block: there is no shape to measure against");
  if (s.expect_collision_free.set) x.collision_free = *s.expect_collision_free;
  if (s.expect_reach_goal_within.set)
    x.reach_goal_within = positive_value(file, s.expect_reach_goal_within, "expect.reach_goal_within", "s");
  if (s.expect_touch_goal_within.set)
    x.touch_goal_within = positive_value(file, s.expect_touch_goal_within, "expect.touch_goal_within", "s");
  if (s.expect_formed_within.set) x.formed_within = non_negative_value(file, s.expect_formed_within, "expect.formed_within");
  if (s.expect_shape_error_below.set)
    x.shape_error_below = positive_value(file, s.expect_shape_error_below, "expect.shape_error_below", "m");
  if (s.expect_stalled.set) x.stalled = *s.expect_stalled;
  if (s.expect_connected.set) x.connected = *s.expect_connected;
  if (s.expect_recovered_within.set) {
    if (!w.formation)
      fail(file, s.expect_recovered_within.at, "expect.recovered_within needs a 'formation' block: there is no shape to recover");
    if (std::none_of(w.events.begin(), w.events.end(), [](const Event& e) { return e.kind == EventKind::Fail; }))
      fail(file, s.expect_recovered_within.at,
           "expect.recovered_within needs a 'fail' event in 'events': there is no fault to recover from");
    x.recovered_within = positive_value(file, s.expect_recovered_within, "expect.recovered_within", "s");
  }
  if (s.expect_leader_after.set) {
    const std::string& who = *s.expect_leader_after;
    const bool robot = std::any_of(w.robots.begin(), w.robots.end(), [&](const Robot& r) { return r.name == who; });
    if (!robot && who != "virtual")
      fail(file, s.expect_leader_after.at,
           "expect.leader_after names no robot: '" + who + "' (a robot's name, or 'virtual' for a virtual leader)");
    x.leader_after = who;
  }
  if (s.expect_connected_at_end.set) x.connected_at_end = *s.expect_connected_at_end;
  if (s.expect_formed_at_end.set) x.formed_at_end = *s.expect_formed_at_end;
  if (s.expect_formed_after.set) x.formed_after = non_negative_value(file, s.expect_formed_after, "expect.formed_after");
  if (s.expect_goal_distance_below.set)
    x.goal_distance_below = positive_value(file, s.expect_goal_distance_below, "expect.goal_distance_below", "m");
  if (s.expect_follower_distance_below.set) {
    if (w.robots.size() < 2)
      fail(file, s.expect_follower_distance_below.at, "expect.follower_distance_below needs a follower: there is one robot");
    x.follower_distance_below =
        positive_value(file, s.expect_follower_distance_below, "expect.follower_distance_below", "m");
  }
  if (s.expect_safety_infeasible_below.set) {
    if (w.safety.type == SafetyType::None)
      fail(file, s.expect_safety_infeasible_below.at,
           "expect.safety_infeasible_below needs a safety filter (safety: {type: cbf} or orca)");
    if (*s.expect_safety_infeasible_below < 1)
      fail(file, s.expect_safety_infeasible_below.at,
           "expect.safety_infeasible_below must be >= 1 (fewer than this many infeasible robot-steps), got " +
               std::to_string(*s.expect_safety_infeasible_below));
    x.safety_infeasible_below = *s.expect_safety_infeasible_below;
  }
  if (s.expect_contacts_at_most.set) {
    if (*s.expect_contacts_at_most < 0)
      fail(file, s.expect_contacts_at_most.at,
           "expect.contacts_at_most must be >= 0, got " + std::to_string(*s.expect_contacts_at_most));
    x.contacts_at_most = *s.expect_contacts_at_most;
  }
}

}  // namespace formation::detail
