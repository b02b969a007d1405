// The `formation` command: run, check, validate and draw world files.
#include <formation/run.hpp>
#include <formation/version.hpp>
#include <formation/world_loader.hpp>

#include <CLI/CLI.hpp>

#ifdef FORMATION_HAVE_RENDERER
#include <formation/render/frame_sequence.hpp>
#include <formation/render/record.hpp>
#endif

#include <array>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace {

// Documented exit codes (130 as shells report Ctrl-C).
enum Exit : int { kOk = 0, kExpectFailed = 1, kBadInput = 2, kInternal = 3, kNoRenderer = 4, kInterrupted = 130 };

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

const char* kExitCodes =
    "Exit codes:\n"
    "  0  ran, and every expectation in the world's expect block holds (or it has none)\n"
    "  1  an expectation failed\n"
    "  2  bad input or usage: the world file, an option, or the --out, --frames or -o path\n"
    "  3  internal failure, such as a non-finite value in the state (nothing is written)\n"
    "  4  the renderer cannot work here: no OpenGL context (OSMesa), an unusable GALLIUM_DRIVER,\n"
    "     no font, or --video without ffmpeg\n"
    "  130  interrupted (Ctrl-C or SIGTERM); a run's partial outputs are removed\n";

std::string fmt(double v, int precision = 4) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

// A one-line bar on stderr, only for a terminal and only once a run has taken a moment.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO)) {}
  ~Progress() { clear(); }
  void operator()(std::int64_t done, std::int64_t total) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 0.5 || now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double f = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    const int width = 30, filled = static_cast<int>(f * width);
    const double eta = f > 0 ? elapsed * (1 - f) / f : 0;
    std::fprintf(stderr, "\r[%s%s] %3d%%  step %lld/%lld  %.0f steps/s  ETA %.0f s ",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                 static_cast<int>(f * 100), static_cast<long long>(done), static_cast<long long>(total),
                 done / elapsed, eta);
    shown_ = true;
  }
  void clear() {
    if (shown_) std::fprintf(stderr, "\r%80s\r", "");
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

void print_summary(const formation::World& w, const formation::Summary& s, const std::string& out) {
  std::cout << w.name << ": " << s.steps << " steps (" << fmt(s.sim_time) << " s simulated) in "
            << fmt(s.wall_seconds, 3) << " s wall, " << fmt(s.steps_per_second, 3) << " steps/s\n";
  std::cout << "  goal        ";
  if (s.time_to_goal) std::cout << "reached at t = " << fmt(*s.time_to_goal) << " s";
  else std::cout << "not reached";
  std::cout << "; leader " << fmt(s.final_goal_distance, 3) << " m from it at the end\n";
  const auto total = s.contacts_robot_robot + s.contacts_robot_obstacle;
  std::cout << "  contacts    " << (total == 0 ? "none" : std::to_string(total)) << " (robot-robot "
            << s.contacts_robot_robot << ", robot-obstacle " << s.contacts_robot_obstacle << ")\n";
  std::cout << "  clearance   robot-robot "
            << (s.min_clearance_robot_robot ? fmt(*s.min_clearance_robot_robot, 3) + " m" : std::string("n/a"))
            << ", robot-obstacle "
            << (s.min_clearance_robot_obstacle ? fmt(*s.min_clearance_robot_obstacle, 3) + " m" : std::string("n/a"))
            << " (smallest surface gaps)\n";
  if (s.max_follower_distance)
    std::cout << "  formation   followers within " << fmt(*s.max_follower_distance, 3) << " m of the leader at the end\n";
  std::cout << "  expect      ";
  if (!w.expect.any()) std::cout << "none given\n";
  else if (s.expect_passed) std::cout << "PASS\n";
  else {
    std::cout << "FAIL\n";
    for (const auto& f : s.expect_failures) std::cout << "              " << f << "\n";
  }
  if (!out.empty()) std::cout << "  outputs     " << out << "/{summary.json, world.json, trajectory.csv, clearances.csv, contacts.csv}\n";
}

struct RunArgs {
  std::string world;
  std::string out;
  bool force = false;
  bool quiet = false;
  // Drawing (with the renderer built in).
  std::string frames, video, heatmap, title;
  std::vector<double> view;
  std::int64_t every = 0;
  double fps = 30;
  std::string size = "1280x720";
  bool names = false, no_trails = false, no_links = false, no_legend = false;
  bool drawing() const { return !frames.empty() || !video.empty(); }
};

#ifdef FORMATION_HAVE_RENDERER
// "WxH"; the renderer checks the range.
struct SizeValidator : CLI::Validator {
  SizeValidator() : CLI::Validator("WxH") {
    func_ = [](std::string& text) -> std::string {
      int w = 0, h = 0;
      char x = 0, extra = 0;
      if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x')
        return "size '" + text + "' is not WIDTHxHEIGHT in pixels, such as 1280x720";
      return "";
    };
  }
};

void parse_size(const std::string& text, int& w, int& h) {
  char x = 0;
  std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h);
}

// The options that say what a picture shows, shared by run and figure.
void add_picture_options(CLI::App* cmd, RunArgs& a) {
  cmd->add_flag("--names", a.names, "Write each robot's name beside it");
  cmd->add_option("--heatmap", a.heatmap,
                  "Colour the background with the potential U this robot (by name) would feel at each point, "
                  "with contour lines");
  cmd->add_flag("--no-trails", a.no_trails, "Leave out the paths behind the robots");
  cmd->add_flag("--no-links", a.no_links, "Leave out the leader-follower lines");
  cmd->add_flag("--no-legend", a.no_legend, "Leave out the legend");
  cmd->add_option("--view", a.view, "Part of the plane to show, m: X0,Y0,X1,Y1 (default: arena, bodies, goal)")
      ->delimiter(',')
      ->expected(4);
  cmd->add_option("--title", a.title, "Title above the plot (default: the world's name)");
}

formation::render::RenderOptions picture_options(const formation::World& w, const RunArgs& a) {
  formation::render::RenderOptions o;
  parse_size(a.size, o.width, o.height);
  o.names = a.names;
  o.trails = !a.no_trails;
  o.links = !a.no_links;
  o.legend = !a.no_legend;
  o.title = a.title;
  if (!a.view.empty()) o.view = std::array<double, 4>{a.view[0], a.view[1], a.view[2], a.view[3]};
  if (!a.heatmap.empty()) {
    for (std::size_t i = 0; i < w.robots.size(); ++i)
      if (w.robots[i].name == a.heatmap) o.heatmap_robot = i;
    if (!o.heatmap_robot)
      throw CLI::ValidationError("--heatmap", "no robot named '" + a.heatmap + "' in " + w.source + " (the leader is '" +
                                                  w.robots[w.leader].name + "')");
  }
  return o;
}
#endif

void setup_run(CLI::App& app, int& code) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run one world headless and report what happened");
  cmd->footer(
      "Prints a short summary. With --out DIR it also writes:\n"
      "  summary.json    the measurements (goal, contacts, clearances, path lengths, effort, expect)\n"
      "  world.json      the world as compiled: every generated robot and obstacle, every default\n"
      "  trajectory.csv  step,t,robot,x,y,vx,vy,ux,uy every record.every steps and the last state\n"
      "  clearances.csv  step,t,robot_robot,robot_obstacle: smallest surface gaps, same states\n"
      "  contacts.csv    step,t,a,b,kind for every contact that began\n"
#ifdef FORMATION_HAVE_RENDERER
      "With --frames DIR it draws states 0, K, 2K, ... and the last (K = --frame-every) into\n"
      "DIR/frame_000000.png, frame_000001.png, ... and DIR/frames.csv (frame,step,t); with\n"
      "--video FILE.mp4 into an H.264 video (ffmpeg).\n"
#endif
      "Files appear only when the run completes. Examples:\n"
      "  formation run worlds/paper.yaml --out out/paper\n"
#ifdef FORMATION_HAVE_RENDERER
      "  formation run worlds/paper.yaml --frames out/frames --frame-every 50 --video out/paper.mp4\n"
      "  formation run worlds/paper.yaml --frames out/heat --frame-every 100 --heatmap leader --size 960x600\n"
#endif
  );
  cmd->add_option("world", args->world, "World file (YAML); see README for its keys")->required();
  cmd->add_option("-o,--out", args->out, "Folder for the output files (created if missing)");
  cmd->add_flag("-f,--force", args->force, "Write into a non-empty --out or --frames folder, replace a --video file");
  cmd->add_flag("-q,--quiet", args->quiet, "No summary and no progress bar (failed expectations still go to stderr)");
#ifdef FORMATION_HAVE_RENDERER
  cmd->add_option("--frames", args->frames, "Folder for PNG frames (created if missing)");
  cmd->add_option("--frame-every", args->every, "Draw every K-th state (default: the world's record.every)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
  cmd->add_option("--video", args->video, "Also encode the frames as an H.264 video (needs ffmpeg)");
  cmd->add_option("--fps", args->fps, "Video frame rate, frames/s")->capture_default_str()->check(CLI::Range(0.1, 1000.0));
  cmd->add_option("--size", args->size, "Frame size in pixels")->capture_default_str()->check(SizeValidator());
  add_picture_options(cmd, *args);
#endif
  cmd->callback([args, cmd, &code] {
#ifdef FORMATION_HAVE_RENDERER
    if (!args->drawing())
      for (const char* o : {"--frame-every", "--fps", "--size", "--names", "--heatmap", "--no-trails", "--no-links",
                            "--no-legend", "--view", "--title"})
        if (cmd->count(o) > 0)
          throw CLI::ValidationError(o, std::string("draws nothing without --frames DIR or --video FILE"));
#else
    (void)cmd;
#endif
    const formation::World w = formation::load_world_file(args->world);
    Progress progress(!args->quiet);
    formation::RunOptions opt;
    opt.out_dir = args->out;
    opt.force = args->force;
    opt.progress = [&progress](std::int64_t d, std::int64_t t) { progress(d, t); };
    opt.cancelled = [] { return g_stop != 0; };
    formation::Summary s;
    std::int64_t frames = 0;
#ifdef FORMATION_HAVE_RENDERER
    if (args->drawing()) {
      formation::render::FrameOutput fo;
      fo.frames_dir = args->frames;
      fo.video_path = args->video;
      fo.every = args->every;
      fo.fps = args->fps;
      fo.force = args->force;
      fo.render = picture_options(w, *args);
      const formation::render::Recording rec = formation::render::run_recorded(w, opt, fo);
      s = rec.summary;
      frames = rec.frames;
    } else {
      s = formation::run_world(w, opt);
    }
#else
    s = formation::run_world(w, opt);
#endif
    progress.clear();
    if (!args->quiet) {
      print_summary(w, s, args->out);
      if (!args->frames.empty())
        std::cout << "  frames      " << frames << " in " << args->frames << "/frame_000000.png ...\n";
      if (!args->video.empty()) std::cout << "  video       " << args->video << "\n";
    } else {
      for (const auto& f : s.expect_failures) std::cerr << args->world << ": expectation failed: " << f << "\n";
    }
    code = s.expect_passed ? kOk : kExpectFailed;
  });
}

#ifdef FORMATION_HAVE_RENDERER
void setup_figure(CLI::App& app, int& code) {
  auto args = std::make_shared<RunArgs>();
  auto times = std::make_shared<std::vector<double>>();
  auto output = std::make_shared<std::string>();
  auto dpi = std::make_shared<double>(150);
  args->size = "1280x800";
  auto* cmd = app.add_subcommand("figure", "Run one world and draw one figure of it, for a paper");
  cmd->footer(
      "Draws every robot's trajectory and the formation at the times given by --at, fading from\n"
      "early (faint) to late (solid), each labelled with its time. Without --at: five times evenly\n"
      "from 0 to when the leader reached the goal (or the end of the run). Examples:\n"
      "  formation figure worlds/paper.yaml -o paper.png\n"
      "  formation figure worlds/paper.yaml -o paper.png --at 0,40,60,95 --size 1600x1000 --dpi 300\n"
      "  formation figure worlds/paper.yaml -o zoom.png --at 0,40,60,95 --view 5,5,75,35 --title \"Fig. 3\"\n");
  cmd->add_option("world", args->world, "World file (YAML)")->required();
  cmd->add_option("-o,--output", *output, "PNG file to write")->required();
  cmd->add_option("--at", *times, "Times to draw the formation at, s, comma-separated")->delimiter(',');
  cmd->add_option("--size", args->size, "Figure size in pixels")->capture_default_str()->check(SizeValidator());
  cmd->add_option("--dpi", *dpi, "Resolution stored in the PNG, for page layout (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10000.0));
  cmd->add_flag("-f,--force", args->force, "Replace an existing output file");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar and no message");
  add_picture_options(cmd, *args);
  cmd->callback([args, times, output, dpi, &code] {
    std::string ext = std::filesystem::path(*output).extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ext != ".png")
      throw CLI::ValidationError("--output", "figure writes PNG; name the file *.png, not '" + *output + "'");
    const formation::World w = formation::load_world_file(args->world);
    if (!args->force && std::ifstream(*output).good())
      throw formation::OutputError(*output + ": exists; pass --force to replace it");
    Progress progress(!args->quiet);
    formation::RunOptions opt;
    opt.progress = [&progress](std::int64_t d, std::int64_t t) { progress(d, t); };
    opt.cancelled = [] { return g_stop != 0; };
    formation::Summary s;
    std::vector<double> drawn;
    const formation::render::Image image =
        formation::render::run_figure(w, *times, picture_options(w, *args), opt, &s, &drawn);
    formation::render::PngOptions png;
    png.compression = 9;  // a figure is written once; make it small
    png.dpi = *dpi;
    const std::filesystem::path parent = std::filesystem::path(*output).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) throw formation::OutputError(*output + ": cannot create its folder: " + ec.message());
    formation::render::write_png(*output, image, png);
    progress.clear();
    if (!args->quiet) {
      std::cout << "wrote " << *output << " (" << image.width << "x" << image.height << "): the formation at t =";
      for (std::size_t k = 0; k < drawn.size(); ++k) std::cout << (k ? ", " : " ") << fmt(drawn[k]);
      std::cout << " s\n";
    }
    code = kOk;
  });
}
#endif

void setup_check(CLI::App& app, int& code) {
  auto worlds = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("check", "Run worlds as tests of their expect blocks: one PASS/FAIL line each");
  cmd->footer("Exits 0 when every world passes, 1 when any expectation failed, 2 when a world file is bad.\n"
              "Example, as a CI step:\n  formation check worlds/*.yaml\n");
  cmd->add_option("worlds", *worlds, "World files (YAML)")->required();
  cmd->callback([worlds, &code] {
    int worst = kOk;
    for (const std::string& path : *worlds) {
      try {
        const formation::World w = formation::load_world_file(path);
        formation::RunOptions opt;
        opt.cancelled = [] { return g_stop != 0; };
        const formation::Summary s = formation::run_world(w, opt);
        if (!w.expect.any()) {
          std::cout << "PASS " << path << " (no expectations; ran " << s.steps << " steps)\n";
        } else if (s.expect_passed) {
          std::cout << "PASS " << path << " (" << s.steps << " steps";
          if (w.expect.collision_free) std::cout << (*w.expect.collision_free ? ", no contact" : ", contact seen");
          if (s.time_to_goal) std::cout << ", goal at t=" << fmt(*s.time_to_goal) << " s";
          std::cout << ")\n";
        } else {
          std::cout << "FAIL " << path << ": ";
          for (std::size_t k = 0; k < s.expect_failures.size(); ++k)
            std::cout << (k ? "; " : "") << s.expect_failures[k];
          std::cout << "\n";
          worst = std::max(worst, static_cast<int>(kExpectFailed));
        }
      } catch (const formation::LoadError& e) {
        std::cerr << e.what() << "\n";
        std::cout << "FAIL " << path << ": bad world file\n";
        worst = std::max(worst, static_cast<int>(kBadInput));
      } catch (const formation::SimulationError& e) {
        std::cout << "FAIL " << path << ": internal failure: " << e.what() << "\n";
        worst = std::max(worst, static_cast<int>(kInternal));
      }
      std::cout.flush();
    }
    code = worst;
  });
}

void setup_validate(CLI::App& app, int& code) {
  auto worlds = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("validate", "Check world files without running them");
  cmd->add_option("worlds", *worlds, "World files (YAML)")->required();
  cmd->callback([worlds, &code] {
    int worst = kOk;
    for (const std::string& path : *worlds) {
      try {
        const formation::World w = formation::load_world_file(path);
        std::cout << "OK " << path << ": " << w.robots.size() << " robots, " << w.obstacles.size()
                  << " obstacles, " << w.time.steps << " steps of " << fmt(w.time.dt) << " s\n";
      } catch (const formation::LoadError& e) {
        std::cerr << e.what() << "\n";
        worst = kBadInput;
      }
    }
    code = worst;
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"formation: leader-follower formation control with artificial potential fields, on Box2D.\n"
               "Runs YAML world files headless, checks them for collisions, records what happened,\n"
               "and draws it: PNG frames, videos and figures, off-screen."};
  app.footer(std::string("Examples:\n"
                         "  formation run worlds/paper.yaml --out out/paper\n"
                         "  formation check worlds/*.yaml\n"
                         "  formation validate my_world.yaml\n"
#ifdef FORMATION_HAVE_RENDERER
                         "  formation run worlds/paper.yaml --frames out/frames --frame-every 50\n"
                         "  formation figure worlds/paper.yaml -o paper.png --at 0,40,60,95\n"
#endif
                         "\n") +
             kExitCodes + "\nErrors in world files are reported as FILE:LINE:COL: error: MESSAGE.");
  app.set_version_flag("-V,--version", std::string("formation ") + formation::version() + " (" +
                                           formation::dependency_versions() + ")");
  app.require_subcommand(1);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  int code = kOk;
  setup_run(app, code);
  setup_check(app, code);
  setup_validate(app, code);
#ifdef FORMATION_HAVE_RENDERER
  setup_figure(app, code);
#endif
  bool known = argc < 2 || argv[1][0] == '-';
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    known = known || sub->get_name() == argv[1];
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  if (!known) {
    std::cerr << "formation: error: unknown command '" << argv[1] << "' (known: " << names << "; see --help)\n";
    return kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  } catch (const formation::LoadError& e) {
    std::cerr << e.what() << "\n";
    return kBadInput;
  } catch (const formation::OutputError& e) {
    std::cerr << "formation: error: " << e.what() << "\n";
    return kBadInput;
#ifdef FORMATION_HAVE_RENDERER
  } catch (const formation::render::RenderOptionError& e) {
    std::cerr << "formation: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const formation::render::RenderError& e) {
    std::cerr << "formation: renderer error: " << e.what() << " (no output written)\n";
    return kNoRenderer;
#endif
  } catch (const formation::SimulationError& e) {
    std::cerr << "formation: internal error: " << e.what() << " (no output written)\n";
    return kInternal;
  } catch (const formation::RunCancelled& e) {
    std::cerr << "formation: interrupted: " << e.what() << " (no output written)\n";
    return kInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "formation: internal error: " << e.what() << "\n";
    return kInternal;
  }
  return code;
}
