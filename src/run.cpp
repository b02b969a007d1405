#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/safety.hpp>
#include <formation/simulation.hpp>

#include <formation/shape.hpp>

#include "metrics.hpp"
#include "output.hpp"
#include "run_json.hpp"
#include "parallel.hpp"
#include "robots/control_point.hpp"
#include "plan/run_path.hpp"
#include "stall.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/statvfs.h>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <variant>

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

// Applies one world event before the step of the state `sim` holds, and records it (and
// the new leader it makes) for events.csv and the metrics.
// `s` is that state as the controller sees it (robots with a heading model at their
// control points).
void apply_event(const World& w, const Event& e, const State& s, Simulation& sim, Controller& controller,
                 detail::StallMonitor& stall, detail::Metrics& metrics, detail::PathModule& paths, Vec2& goal,
                 std::vector<EventRecord>& records) {
  auto pair = [](const char* key, const Vec2& v) {
    std::string out = std::string(key) + "_x=";
    detail::append_number(out, v.x());
    out += std::string(" ") + key + "_y=";
    detail::append_number(out, v.y());
    return out;
  };
  EventRecord r{s.step, s.time, "", "", ""};
  switch (e.kind) {
    case EventKind::Fail: {
      r.event = "fail";
      r.subject = w.robots[e.robot].name;
      r.detail = std::string("mode=") + fail_mode_name(e.mode);
      const bool was_virtual = controller.team().virtual_leader;
      const std::size_t successor = controller.fail(e.robot, e.mode, s);
      if (e.mode == FailMode::Remove) sim.remove(e.robot);
      records.push_back(r);
      metrics.event(r);
      const std::string rule = std::string("succession=") + succession_name(w.succession);
      if (successor != SIZE_MAX) records.push_back(EventRecord{s.step, s.time, "leader", w.robots[successor].name, rule});
      else if (!was_virtual && controller.team().virtual_leader)
        records.push_back(EventRecord{s.step, s.time, "leader", "virtual", rule});
      return;
    }
    case EventKind::Goal:
      r.event = "goal";
      r.detail = pair("goal", e.value);
      goal = e.value;
      controller.move_goal(goal);
      stall.set_goal(goal);
      records.push_back(r);
      metrics.event(r);
      paths.goal_moved(sim.state(), s, records);
      return;
    case EventKind::Push:
      r.event = "push";
      r.subject = w.robots[e.robot].name;
      r.detail = pair("impulse", e.value);
      sim.push(e.robot, e.value);
      break;
    case EventKind::Sensor: {
      const SensingSpec& sp = e.sensing;
      r.event = "sensor";
      r.subject = w.robots[e.robot].name;
      r.detail = "range=";
      if (std::isfinite(sp.range)) detail::append_number(r.detail, sp.range);
      else r.detail += "none";
      r.detail += " noise_position=";
      detail::append_number(r.detail, sp.position_noise);
      r.detail += " noise_velocity=";
      detail::append_number(r.detail, sp.velocity_noise);
      controller.set_sensing(e.robot, sp);
      break;
    }
    case EventKind::AddObstacle:
    case EventKind::RemoveObstacle: {
      const bool add = e.kind == EventKind::AddObstacle;
      r.event = add ? "add_obstacle" : "remove_obstacle";
      r.subject = w.obstacles[e.obstacle].name;
      if (add) {
        const Obstacle& o = w.obstacles[e.obstacle];
        r.detail = pair("position", o.position);
        if (o.disc()) {
          r.detail += " radius=";
          detail::append_number(r.detail, o.radius);
        } else {
          r.detail += std::string(" shape=") + shape_name(o.shape);  // docs/rooms.md
        }
      }
      sim.set_obstacle(e.obstacle, add);
      break;
    }
    case EventKind::LinkDown:
    case EventKind::LinkUp: {
      const bool up = e.kind == EventKind::LinkUp;
      r.event = up ? "link_up" : "link_down";
      r.subject = w.robots[e.robot].name;
      r.detail = "with=" + w.robots[e.other].name;
      controller.set_link(e.robot, e.other, up);
      break;
    }
  }
  records.push_back(r);
  metrics.event(r);
}

// Refuses a run whose outputs cannot fit: at least ~60 bytes a trajectory row (the
// shortest a row of nine numbers and a name gets), against the space free where out goes.
void check_space(const World& w, const std::string& out_dir) {
  const double states = std::floor(static_cast<double>(w.time.steps) / static_cast<double>(w.record_every)) + 2;
  const double rows = states * static_cast<double>(w.robots.size());
  const double least = rows * 60.0 + states * 120.0;
  std::filesystem::path at = std::filesystem::absolute(out_dir);
  std::error_code ec;
  while (!at.empty() && !std::filesystem::exists(at, ec) && at != at.parent_path()) at = at.parent_path();
  struct statvfs fs {};
  if (::statvfs(at.c_str(), &fs) != 0) return;  // unknown: the writes will say
  const double free = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
  if (least <= free) return;
  auto size = [](double b) {
    char t[32];
    if (b >= 1e12) std::snprintf(t, sizeof t, "%.1f TB", b / 1e12);
    else if (b >= 1e9) std::snprintf(t, sizeof t, "%.1f GB", b / 1e9);
    else std::snprintf(t, sizeof t, "%.1f MB", b / 1e6);
    return std::string(t);
  };
  throw OutputError("--out " + out_dir + ": the run writes at least " + size(least) + " (trajectory.csv: " +
                    std::to_string(w.robots.size()) + " robots x " + std::to_string(static_cast<long long>(states)) +
                    " recorded states) but only " + size(free) + " are free there; record fewer states "
                    "(record.every) or pass --no-space-check");
}

}  // namespace

Summary run_world(const World& world, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<OutputDir> out;
  std::vector<std::unique_ptr<Recorder>> writers;
  std::FILE* summary_file = nullptr;
  std::FILE* contacts_file = nullptr;
  std::FILE* events_file = nullptr;
  std::FILE* path_file = nullptr;
  std::FILE* carrot_file = nullptr;
  if (!options.out_dir.empty()) {
    if (options.space_check) check_space(world, options.out_dir);
    out = std::make_unique<OutputDir>(options.out_dir, options.force);
    summary_file = out->open("summary.json");
    const std::string compiled = world_json(world);
    detail::write_checked(out->open("world.json"), compiled);
    writers.push_back(std::make_unique<detail::TrajectoryWriter>(out->open("trajectory.csv"), world));
    contacts_file = out->open("contacts.csv");
    events_file = out->open("events.csv");
    writers.push_back(std::make_unique<detail::ClearanceWriter>(out->open("clearances.csv")));
    if (world.formation) {
      writers.push_back(std::make_unique<detail::FormationWriter>(out->open("formation.csv")));
      writers.push_back(std::make_unique<detail::ReferenceWriter>(out->open("reference.csv")));
      writers.push_back(std::make_unique<detail::SlotWriter>(out->open("slots.csv"), world));
    }
    if (world.stall.escape == Escape::VirtualObstacle)
      writers.push_back(std::make_unique<detail::EscapeWriter>(out->open("escapes.csv")));
    writers.push_back(std::make_unique<detail::NetworkWriter>(out->open("network.csv")));
    writers.push_back(std::make_unique<detail::ObstacleWriter>(out->open("obstacles.csv"), world));
    if (world.safety.type != SafetyType::None)
      writers.push_back(std::make_unique<detail::SafetyWriter>(out->open("safety.csv")));
    if (!world.goal.waypoints.empty() || world.plan) {
      path_file = out->open("path.csv");
      carrot_file = out->open("carrot.csv");
    }
  }
  std::vector<Recorder*> recorders;
  for (const auto& w : writers) recorders.push_back(w.get());
  recorders.insert(recorders.end(), options.recorders.begin(), options.recorders.end());

  Simulation sim(world);
  // Robots with a heading model are driven through their control points: the controller
  // (and the stall monitor, which watches its reference) are built on the world as they
  // see it, and given each state as they see it.
  const bool headings = world.has_heading_models();
  const World control_world = headings ? detail::control_world(world) : World{};
  const World& cw = headings ? control_world : world;
  State control_state;
  auto as_seen = [&](const State& s) -> const State& {
    if (!headings) return s;
    detail::to_control(world, s, sim.heading_directions(), control_state);
    return control_state;
  };
  const std::unique_ptr<Controller> controller = options.controller ? options.controller(cw) : make_controller(cw);
  if (!controller) throw std::invalid_argument("RunOptions::controller made no controller");
  ClearanceMeter meter(world);
  detail::Metrics metrics(world);
  detail::StallMonitor stall(cw, *controller);
  detail::PathModule paths(world, *controller);
  // The safety filter (docs/safety.md) sees what the law sees: the control points.
  SafetyFilter safety(cw);
  SafetySummary safety_total;
  SafetyStep safety_step;
  double min_barrier = std::numeric_limits<double>::infinity();
  std::vector<Vec2> u, u_hat;
  const std::int64_t planned = world.time.steps;
  std::vector<EventRecord> records;
  std::size_t next_event = 0;
  Vec2 goal = world.goal.position;

  // The shape error of the state last observed, for the stall monitor's members.
  double last_shape_error = 0;
  // What a state's observers do: its clearances and errors, the metrics, the recorders.
  // `contacts` holds every contact begun before `at`'s step.
  auto observe = [&](const State& at, const std::vector<Contact>& contacts, bool recorded, bool done) {
    const Clearances clearances = meter.measure(at);
    const Reference& ref = controller->reference();
    const Team& team = controller->team();
    std::optional<double> shape, tracking;
    if (world.formation) {
      shape = last_shape_error = detail::member_shape_error(at, team);
      tracking = detail::tracking_error(at, ref, team);
    }
    std::optional<NetworkStats> network;
    if (recorded) network = controller->network_stats(at);
    const StepView view{world,    at,    u,    clearances, ref,     controller->virtual_obstacles(),
                        contacts, team,  goal, records,    shape,   tracking,
                        network,  recorded, done, safety.active() ? &u_hat : nullptr,
                        safety.active() ? &safety_step : nullptr,
                        paths.active() ? &controller->path() : nullptr, controller->carrot()};
    metrics.observe(view);
    paths.observe(view);
    for (std::size_t k : metrics.take_recovered()) {
      const EventSummary& e = metrics.events()[k];
      char after[64];
      std::snprintf(after, sizeof after, "after=%.6g", at.time - e.at);
      records.push_back(EventRecord{at.step, at.time, "recovered", e.subject, e.event + " " + after});
    }
    for (Recorder* r : recorders) r->step(view);
    if (!done) metrics.applied(u);
  };

  // With only the built-in writers, a state is observed on a worker while Box2D takes the
  // next step from it: the observers read a copy of the state and of the contacts, and
  // nothing they read changes until the step is over. A caller's recorders (Python, the
  // frames) see each state before its step, as Recorder promises, so with them the run
  // observes in line.
  // Threads only where they pay: a world below kThreadedRobots runs on this thread alone.
  const std::size_t threaded = options.threaded_robots ? options.threaded_robots : detail::kThreadedRobots;
  // A large world claims the CPUs no other run or sweep holds (unless the thread count was
  // given), and keeps to one thread if it finds one: runs started together share the CPUs.
  const bool small = world.robots.size() < threaded;
  std::optional<detail::CpuClaim> claim;
  if (!small && !detail::serial_here()) claim.emplace();
  const detail::SerialScope serial(small || (claim && claim->count() < 2));
  const bool overlap = options.recorders.empty() && !detail::serial_here() && detail::threads() > 1;
  State seen;
  std::vector<Contact> seen_contacts;
  detail::Background observer;  // declared after all it reads, so it is joined first

  for (;;) {
    for (; next_event < world.events.size() && world.events[next_event].step <= sim.state().step; ++next_event)
      apply_event(world, world.events[next_event], as_seen(sim.state()), sim, *controller, stall, metrics, paths, goal,
                  records);
    const State& s = sim.state();
    const State& seen_now = as_seen(s);
    if (paths.active()) paths.pre_step(s, seen_now, records);
    controller->compute(seen_now, u);
    paths.post_law();
    check_commands(world, s, u);
    if (safety.active()) {
      u_hat = u;
      safety_step = safety.filter(seen_now, u);
      check_commands(world, s, u);
      safety_total.interventions += safety_step.interventions;
      safety_total.infeasible += safety_step.infeasible;
      safety_total.over_max_accel += safety_step.over_max_accel;
      safety_total.max_correction = std::max(safety_total.max_correction, safety_step.max_correction);
      min_barrier = std::min(min_barrier, safety_step.min_barrier);
    }
    const bool done =
        s.step == planned || (world.time.stop_at_goal && metrics.leader_at_goal(s, controller->team(), goal));
    const bool recorded = done || s.step % world.record_every == 0;
    if (overlap && !done) {
      seen = s;
      const std::vector<Contact>& all = sim.contacts();
      seen_contacts.insert(seen_contacts.end(), all.begin() + static_cast<std::ptrdiff_t>(seen_contacts.size()),
                           all.end());
      observer.start([&observe, &seen, &seen_contacts, recorded] { observe(seen, seen_contacts, recorded, false); });
      sim.step(u);
      observer.wait();
      stall.observe(seen, controller->reference(), records);
      // The state as the law saw it: with heading models, control_state still holds it
      // (nothing converts again before the next step); without, seen is its copy.
      stall.watch_members(headings ? seen_now : seen, controller->reference(), controller->team(), last_shape_error,
                          records);
    } else {
      observe(s, sim.contacts(), recorded, done);
      stall.observe(s, controller->reference(), records);
      stall.watch_members(seen_now, controller->reference(), controller->team(), last_shape_error, records);
      if (done) break;
      sim.step(u);
    }
    check_state(world, sim.state());
    if (options.progress) options.progress(sim.state().step, planned);
    if (options.cancelled && options.cancelled())
      throw RunCancelled("stopped at step " + std::to_string(sim.state().step) + " of " + std::to_string(planned));
  }
  sim.detect_contacts();

  Summary summary = metrics.finish(sim.state(), sim.contacts());
  summary.controller = controller->name();
  summary.stall = stall.report();
  summary.robot_stalls = stall.robot_stalls();
  for (ModelType t : {ModelType::DoubleIntegrator, ModelType::Unicycle, ModelType::DifferentialDrive}) {
    ModelSummary m{model_type_name(t), 0, sim.saturation(t)};
    for (const Robot& r : world.robots) m.robots += r.model.type == t;
    if (m.robots > 0) summary.models.push_back(m);
  }
  if (safety.active()) {
    safety_total.type = safety_type_name(world.safety.type);
    if (std::isfinite(min_barrier)) safety_total.min_barrier = min_barrier;
    summary.safety = safety_total;
  }
  summary.leader_at_end =
      controller->team().virtual_leader ? std::string("virtual") : world.robots[controller->team().leader].name;
  paths.finish(summary);
  detail::evaluate_expectations(world, sim.contacts(), metrics, summary);
  // After the others, which start from a clean list (before, this failure was dropped there).
  if (const Expect& x = world.expect; safety.active() && x.safety_infeasible_below &&
                                      safety_total.infeasible >= *x.safety_infeasible_below) {
    summary.expect_failures.push_back("expected fewer than " + std::to_string(*x.safety_infeasible_below) +
                                      " infeasible robot-steps of the safety filter, but there were " +
                                      std::to_string(safety_total.infeasible));
    summary.expect_failed.push_back("safety_infeasible_below");
    summary.expect_passed = false;
  }
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.steps_per_second = summary.wall_seconds > 0 ? static_cast<double>(summary.steps) / summary.wall_seconds : 0;
  for (Recorder* r : recorders) r->finish(summary);

  if (out) {
    const std::string json = summary_json(summary);
    detail::write_checked(summary_file, json);
    const std::string contacts = detail::contacts_csv(world, sim.contacts());
    detail::write_checked(contacts_file, contacts);
    const std::string events = detail::events_csv(records);
    detail::write_checked(events_file, events);
    if (path_file) detail::write_checked(path_file, paths.csv());
    if (carrot_file) detail::write_checked(carrot_file, paths.carrot_csv());
    out->commit();
  }
  return summary;
}

}  // namespace formation
