#include "common.hpp"

#include <formation/plugin.hpp>
#include <formation/world_loader.hpp>

#include "draw.hpp"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace formation::cli {

volatile std::sig_atomic_t g_stop = 0;

const char* const kExitCodes =
    "Exit codes:\n"
    "  0  ran, and every expectation in the world's expect block holds (or it has none)\n"
    "  1  an expectation failed\n"
    "  2  bad input or usage: the world file, an option, or the --out, --frames or -o path;\n"
    "     an output that cannot be written (such as a video ffmpeg could not finish);\n"
    "     a --plugin that cannot be loaded, or whose controller fails or commands NaN\n"
    "  3  internal failure, such as a non-finite value in the state (nothing is written)\n"
    "  4  the renderer cannot work here: no OpenGL context (OSMesa), an unusable GALLIUM_DRIVER,\n"
    "     no font, or --video without ffmpeg\n"
    "  130  interrupted (Ctrl-C or SIGTERM); a run's partial outputs are removed\n";

int exit_code(const std::exception_ptr& error, std::string& message) {
  try {
    std::rethrow_exception(error);
  } catch (const LoadError& e) {
    message = e.what();
    return kBadInput;
  } catch (const OutputError& e) {
    message = std::string("formation: error: ") + e.what();
    return kBadInput;
  } catch (const DrawError& e) {
    message = e.no_renderer ? std::string("formation: renderer error: ") + e.what() + " (no output written)"
                            : std::string("formation: error: ") + e.what();
    return e.no_renderer ? kNoRenderer : kBadInput;
  } catch (const PluginError& e) {
    message = std::string("formation: error: ") + e.what() + " (no output written)";
    return kBadInput;
  } catch (const SimulationError& e) {
    message = std::string("formation: internal error: ") + e.what() + " (no output written)";
    return kInternal;
  } catch (const RunCancelled& e) {
    message = std::string("formation: interrupted: ") + e.what() + " (no output written)";
    return kInterrupted;
  } catch (const std::exception& e) {
    message = std::string("formation: internal error: ") + e.what();
    return kInternal;
  }
}

std::string fmt(double v, int precision) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

Progress::Progress(bool enabled, std::string unit)
    : enabled_(enabled && ::isatty(STDERR_FILENO)), unit_(std::move(unit)) {}

void Progress::operator()(std::int64_t done, std::int64_t total) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 0.5 || now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double f = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int width = 30, filled = static_cast<int>(f * width);
  const double eta = f > 0 ? elapsed * (1 - f) / f : 0;
  std::fprintf(stderr, "\r[%s%s] %3d%%  %s %lld/%lld  %.*f %ss/s  ETA %.0f s ", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), static_cast<int>(f * 100), unit_.c_str(),
               static_cast<long long>(done), static_cast<long long>(total), unit_ == "step" ? 0 : 1, done / elapsed,
               unit_.c_str(), eta);
  shown_ = true;
}

void Progress::clear() {
  if (shown_) std::fprintf(stderr, "\r%80s\r", "");
  shown_ = false;
}

void add_set_option(CLI::App* cmd, std::vector<std::string>& sets) {
  cmd->add_option("--set", sets,
                  "Change the world before it is checked: KEY=VALUE, a dotted path and a YAML value, e.g.\n"
                  "controller.beta=2, goal.position=[60,25], robots.follower2.mass=3 (robots by name);\n"
                  "repeatable, applied in order")
      ->allow_extra_args(false);
}

void add_plugin_option(CLI::App* cmd) {
  cmd->add_option("--plugin", "Load a controller plug-in (a shared library defining FORMATION_PLUGIN) before\n"
                              "reading worlds, so their controller.type may name its controllers; repeatable")
      ->type_name("LIB.so")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)  // each occurrence loads one library
      ->each([](const std::string& path) { load_plugin(path); });
}

std::vector<Override> overrides(const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const std::string& s : sets) out.push_back(parse_override(s));
  return out;
}

RunOptions cancellable_run() {
  RunOptions o;
  o.cancelled = [] { return stop_requested(); };
  // For measuring only (docs/performance.md): the team size from which runs use threads,
  // 0 for every world. The library takes it as RunOptions::threaded_robots.
  if (const char* forced = std::getenv("FORMATION_THREADED_ROBOTS"))
    o.threaded_robots = std::max<unsigned long long>(1, std::strtoull(forced, nullptr, 10));
  return o;
}

void print_summary(const World& w, const Summary& s, const std::string& out) {
  std::cout << w.name << ": " << s.controller << ", " << s.steps << " steps (" << fmt(s.sim_time) << " s simulated) in "
            << fmt(s.wall_seconds, 3) << " s wall, " << fmt(s.steps_per_second, 3) << " steps/s\n";
  std::cout << "  goal        ";
  if (s.time_to_goal) std::cout << "reached at t = " << fmt(*s.time_to_goal) << " s" << (s.at_goal_at_end ? "" : ", then left");
  else std::cout << "not reached";
  std::cout << "; leader " << fmt(s.final_goal_distance, 3) << " m from it at the end\n";
  if (s.models.size() > 1 || (s.models.size() == 1 && s.models[0].type != "double_integrator")) {
    std::cout << "  robots      ";
    for (std::size_t k = 0; k < s.models.size(); ++k) {
      const ModelSummary& m = s.models[k];
      const Saturation& q = m.saturated;
      std::cout << (k ? "; " : "") << m.robots << " " << m.type;
      if (m.type != "double_integrator") {
        const std::int64_t bound = q.linear_accel + q.angular_accel + q.speed + q.angular_speed + q.wheel_speed + q.wheel_accel;
        std::cout << " (limits bound in " << bound << " robot-steps)";
      }
    }
    std::cout << "\n";
  }
  const auto total = s.contacts_robot_robot + s.contacts_robot_obstacle;
  std::cout << "  contacts    " << (total == 0 ? "none" : std::to_string(total)) << " (robot-robot "
            << s.contacts_robot_robot << ", robot-obstacle " << s.contacts_robot_obstacle << ")\n";
  std::cout << "  clearance   robot-robot "
            << (s.min_clearance_robot_robot ? fmt(*s.min_clearance_robot_robot, 3) + " m" : std::string("n/a"))
            << ", robot-obstacle "
            << (s.min_clearance_robot_obstacle ? fmt(*s.min_clearance_robot_obstacle, 3) + " m" : std::string("n/a"))
            << " (smallest surface gaps)\n";
  if (s.formation) {
    const FormationSummary& f = *s.formation;
    std::cout << "  shape       " << f.shape << ": ";
    if (f.formed_at)
      std::cout << "formed at t = " << fmt(*f.formed_at) << " s, error after " << fmt(*f.shape_error_max_after_formed, 3)
                << " m at most";
    else
      std::cout << "never formed (tolerance " << fmt(w.formation->formed_tolerance, 3) << " m)";
    std::cout << "; " << fmt(f.shape_error_final, 3) << " m at the end";
    if (!f.reformed.empty()) std::cout << "; re-formed " << f.reformed.size() << " time(s)";
    std::cout << "\n  tracking    " << fmt(f.tracking_error_final, 3) << " m RMS from the slots at the end\n";
  } else if (s.max_follower_distance) {
    std::cout << "  formation   followers within " << fmt(*s.max_follower_distance, 3) << " m of the leader at the end\n";
  }
  for (const EventSummary& e : s.events) {
    std::cout << "  event       t = " << fmt(e.at) << " s: " << e.event << (e.subject.empty() ? "" : " " + e.subject);
    if (e.worst_shape_error)
      std::cout << (e.recovered_at ? "; shape back at t = " + fmt(*e.recovered_at) + " s"
                                   : std::string("; shape never back"))
                << " (worst " << fmt(*e.worst_shape_error, 3) << " m)";
    std::cout << "\n";
  }
  if (s.stall)
    std::cout << "  stall       at t = " << fmt(s.stall->at) << " s at (" << fmt(s.stall->position.x()) << ", "
              << fmt(s.stall->position.y()) << "); " << s.stall->stalls << " stall(s), " << s.stall->escapes
              << " escape(s)\n";
  if (!s.robot_stalls.empty()) {
    // Each stalled follower once, at its first stall; a crowd's list is cut after five.
    std::vector<std::string> named;
    std::string line;
    for (const RobotStall& r : s.robot_stalls) {
      if (std::find(named.begin(), named.end(), r.robot) != named.end()) continue;
      named.push_back(r.robot);
      if (named.size() <= 5)
        line += (named.size() > 1 ? "; " : "") + r.robot + " at t = " + fmt(r.at) + " s at (" + fmt(r.position.x()) +
                ", " + fmt(r.position.y()) + ")";
    }
    if (named.size() > 5) line += "; and " + std::to_string(named.size() - 5) + " more";
    std::cout << "  held        " << line << " (away from their slots, slower than stall.speed while unformed; " << s.robot_stalls.size()
              << " stall(s))\n";
  }
  if (s.safety) {
    const SafetySummary& k = *s.safety;
    std::cout << "  safety      " << k.type << ": changed " << k.interventions << " robot-step command(s), "
              << k.infeasible << " infeasible, largest correction " << fmt(k.max_correction, 3) << " m/s^2";
    if (k.min_barrier) std::cout << ", smallest barrier h " << fmt(*k.min_barrier, 3) << " m/s";
    if (k.type == "orca") std::cout << ", " << k.over_max_accel << " above max_accel";
    std::cout << "\n";
  }
  if (s.plan) {
    const PathSummary& p = *s.plan;
    std::cout << "  path        " << p.type << ": " << fmt(p.length, 4) << " m through " << p.waypoints << " waypoint(s)";
    if (p.clearance) std::cout << ", clearance " << fmt(*p.clearance, 3) << " m" << (p.narrowed ? " (narrowed: the formation must narrow to pass)" : "");
    if (p.replans) std::cout << "; " << p.replans << " replan(s), " << p.replans_failed << " without a path";
    std::cout << "\n";
  }
  std::cout << "  expect      ";
  if (!w.expect.any()) std::cout << "none given\n";
  else if (s.expect_passed) std::cout << "PASS\n";
  else {
    std::cout << "FAIL\n";
    for (const auto& f : s.expect_failures) std::cout << "              " << f << "\n";
  }
  if (!out.empty())
    std::cout << "  outputs     " << out << "/{summary.json, world.json, trajectory.csv, clearances.csv, contacts.csv, events.csv, network.csv, obstacles.csv"
              << (w.formation ? ", formation.csv" : "") << (s.safety ? ", safety.csv" : "") << (s.plan ? ", path.csv, carrot.csv" : "") << "}\n";
}

#ifdef FORMATION_HAVE_RENDERER
CLI::Validator size_validator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        int w = 0, h = 0;
        char x = 0, extra = 0;
        if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x')
          return "size '" + text + "' is not WIDTHxHEIGHT in pixels, such as 1280x720";
        return "";
      },
      "WxH");
}

namespace {
std::string viewport_check(const std::string& v) {
  std::array<double, 4> xs{};
  return v == "arena" || parse_view(v, xs) ? "" : "must be 'arena' or X0,Y0,X1,Y1 in metres, got '" + v + "'";
}
}  // namespace

void add_viewport_option(CLI::App* cmd, std::string& viewport) {
  cmd->add_option("--viewport", viewport,
                  "Part of the plane to show: X0,Y0,X1,Y1 in m, or 'arena' (default: figure and compare show the "
                  "paths, the goal and the obstacles passed; frames the arena)")
      ->check(viewport_check);
}

std::string viewport_of(const std::string& view, const std::string& viewport) {
  if (view.empty() || is_html_path(view)) return viewport;
  if (!viewport.empty()) throw CLI::ValidationError("--view", "give the viewport once, as --viewport");
  std::cerr << "formation: note: the viewport option is now --viewport; --view " << view
            << " keeps working for this release\n";
  return view;
}

void add_view_option(CLI::App* cmd, std::string& view, bool page) {
  cmd->add_option("--view", view,
                  page ? "FILE.html: also write formation view's page of the runs side by side (a viewport here is "
                         "--viewport's, kept for one release)"
                       : "The viewport, as --viewport (kept for one release)")
      ->check([page](const std::string& v) -> std::string {
        std::array<double, 4> xs{};
        if (page && is_html_path(v)) return "";
        return v == "arena" || parse_view(v, xs) ? ""
               : page ? "must be FILE.html, 'arena' or X0,Y0,X1,Y1 in metres, got '" + v + "'"
                      : "must be 'arena' or X0,Y0,X1,Y1 in metres, got '" + v + "'";
      });
}

void add_picture_options(CLI::App* cmd, PictureArgs& a) {
  cmd->add_flag("--names", a.names, "Write each robot's name beside it");
  cmd->add_option("--heatmap", a.heatmap,
                  "Colour the background with the potential U this robot (by name) would feel at each point, "
                  "with contour lines (apf only)");
  cmd->add_flag("--no-trails", a.no_trails, "Leave out the paths behind the robots");
  cmd->add_flag("--no-links", a.no_links, "Leave out the leader-follower lines");
  cmd->add_flag("--no-legend", a.no_legend, "Leave out the legend");
  cmd->add_flag("--corrections", a.corrections,
                "Draw each safety filter's correction u - u_hat as an arrow from the robot, 0.5 m per m/s^2 "
                "(worlds with safety:)");
  cmd->add_option("--title", a.title, "Title above the plot (default: the world's name)");
  cmd->add_option("--sensing-ring", a.sensing_ring,
                  "Draw this robot's (by name) sensing range as a ring around it (worlds with a sensing range)");
}

#endif

void print_warnings(const World& w, bool quiet) {
  if (quiet) return;
  for (const std::string& m : w.warnings) std::cerr << m << "\n";
}

}  // namespace formation::cli
