// formation run: one world, headless, with its outputs, frames and video.
#include "common.hpp"

#include <formation/mcap.hpp>

#include <formation/world_loader.hpp>

#include "draw.hpp"
#include "view_page.hpp"

#include <formation/output_dir.hpp>

#include <fstream>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

namespace formation::cli {
namespace {

struct RunArgs {
  std::string world, out, frames, video, view, viewport, mcap;
  int mcap_every = 1;
  std::vector<std::string> sets;
  bool force = false, quiet = false, no_space_check = false;
  std::int64_t every = 0;
  double fps = 30;
  PictureArgs picture;
  bool drawing() const { return !frames.empty() || !video.empty(); }
};

}  // namespace

void setup_run(CLI::App& app, int& code) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run one world headless and report what happened");
  cmd->footer(
      "Prints a short summary. With --out DIR it also writes:\n"
      "  summary.json    the measurements (goal, contacts, clearances, path lengths, effort, formation, stall, events, network, expect)\n"
      "  world.json      the world as compiled: every generated robot and obstacle, every default, every slot\n"
      "  trajectory.csv  step,t,robot,x,y,vx,vy,ux,uy every record.every steps and the last state\n"
      "  clearances.csv  step,t,robot_robot,robot_obstacle: smallest surface gaps, same states\n"
      "  contacts.csv    step,t,a,b,kind,shape for every contact that began\n"
      "  events.csv      step,t,event,subject,detail: the world's events and what they caused (new leader, recovery)\n"
      "  network.csv     step,t,edges,components,lambda2: the communication graph, same states as trajectory.csv\n"
      "  obstacles.csv   step,t,obstacle,x,y,present: moving, added or removed obstacles, same states\n"
      "  formation.csv   step,t,shape_error,tracking_error,theta, same states (worlds with a formation block)\n"
      "  safety.csv      step,t,interventions,infeasible,max_correction,min_barrier, same states (worlds with safety:)\n"
      "  reference.csv   step,t,x,y,theta,virtual: the reference body, same states (worlds with a formation block)\n"
      "  slots.csv       step,t,robot,x,y: each member's slot, same states (worlds with a formation block)\n"
      "  escapes.csv     step,t,x,y,radius: each escape disc when placed (stall.escape: virtual_obstacle)\n"
      "With --view FILE.html it writes formation view's page of the run (docs/view.md).\n"
#ifdef FORMATION_HAVE_RENDERER
      "With --frames DIR it draws states 0, K, 2K, ... and the last (K = --frame-every) into\n"
      "DIR/frame_000000.png, frame_000001.png, ... and DIR/frames.csv (frame,step,t); with\n"
      "--video FILE.mp4 into an H.264 video (ffmpeg).\n"
#endif
      "Files appear only when the run completes. Examples:\n"
      "  formation run worlds/paper.yaml --out out/paper\n"
      "  formation run worlds/compare/leader_follower.yaml --out out/lf\n"
      "  formation run worlds/paper.yaml --view paper.html\n"
#ifdef FORMATION_HAVE_RENDERER
      "  formation run worlds/paper.yaml --frames out/frames --frame-every 50 --video out/paper.mp4\n"
      "  formation run worlds/paper.yaml --frames out/heat --frame-every 100 --heatmap leader --size 960x600\n"
#endif
  );
  cmd->add_option("world", args->world, "World file (YAML); docs/worlds.md lists its keys")->required();
  add_set_option(cmd, args->sets);
  add_plugin_option(cmd);
  cmd->add_option("-o,--out", args->out, "Folder for the output files (created if missing)");
  cmd->add_flag("-f,--force", args->force, "Write into a non-empty --out or --frames folder, replace a --video file");
  cmd->add_flag("--no-space-check", args->no_space_check,
                "Run even when the free space where --out goes looks too small for the outputs");
  cmd->add_flag("-q,--quiet", args->quiet, "No summary, no progress bar and no warnings (failed expectations still go to stderr)");
#ifdef FORMATION_HAVE_RENDERER
  cmd->add_option("--frames", args->frames, "Folder for PNG frames (created if missing)");
  cmd->add_option("--frame-every", args->every, "Draw every K-th state (default: the world's record.every)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
  cmd->add_option("--video", args->video, "Also encode the frames as an H.264 video (needs ffmpeg)");
  cmd->add_option("--fps", args->fps, "Video frame rate, frames/s")->capture_default_str()->check(CLI::Range(0.1, 1000.0));
  cmd->add_option("--size", args->picture.size, "Frame size in pixels")->capture_default_str()->check(size_validator());
  add_picture_options(cmd, args->picture);
#endif
  cmd->add_option("--mcap", args->mcap, "FILE.mcap: also write the run as an MCAP log for Foxglove (docs/mcap.md)");
  cmd->add_option("--mcap-every", args->mcap_every, "With --mcap: keep every K-th recorded state (and the last)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 30));
#ifdef FORMATION_HAVE_RENDERER
  add_viewport_option(cmd, args->viewport);
#endif
  cmd->add_option("--view", args->view,
                  "FILE.html: also write formation view's page of this run (a viewport here is --viewport's, kept "
                  "for one release)")
      ->check([](const std::string& v) -> std::string {
        std::array<double, 4> xs{};
        return is_html_path(v) || v == "arena" || parse_view(v, xs)
                   ? ""
                   : "must be FILE.html, 'arena' or X0,Y0,X1,Y1 in metres, got '" + v + "'";
      });
  cmd->callback([args, cmd, &code] {
    const std::string page = is_html_path(args->view) ? args->view : "";
#ifdef FORMATION_HAVE_RENDERER
    if (!args->drawing())
      for (const char* o : {"--frame-every", "--fps", "--size", "--names", "--heatmap", "--no-trails", "--no-links",
                            "--no-legend", "--view", "--viewport", "--title", "--corrections"})
        if (cmd->count(o) > 0 && !(page.size() && std::string(o) == "--view"))
          throw CLI::ValidationError(o, std::string("draws nothing without --frames DIR or --video FILE"));
    args->picture.view = viewport_of(args->view, args->viewport);
#else
    (void)cmd;
    if (page.empty() && !args->view.empty())
      throw CLI::ValidationError("--view", "draws frames, and this build has no renderer; give --view FILE.html for a page");
#endif
    if (!page.empty()) refuse_existing(page, args->force);
    if (!args->mcap.empty()) refuse_existing(args->mcap, args->force);
    if (cmd->count("--mcap-every") > 0 && args->mcap.empty())
      throw CLI::ValidationError("--mcap-every", "goes with --mcap FILE.mcap");
    const World w = load_world_file(args->world, stop_requested, overrides(args->sets));
    print_warnings(w, args->quiet);
    Progress progress(!args->quiet);
    RunOptions opt = cancellable_run();
    opt.out_dir = args->out;
    // A page without --out reads the run from a hidden folder beside it, removed after.
    std::unique_ptr<TemporaryFolder> scratch;
    if ((!page.empty() || !args->mcap.empty()) && args->out.empty()) {
      scratch = std::make_unique<TemporaryFolder>(page.empty() ? args->mcap : page);
      opt.out_dir = scratch->path() + "/run";
    }
    opt.force = args->force;
    opt.space_check = !args->no_space_check;
    opt.progress = [&progress](std::int64_t d, std::int64_t t) { progress(d, t); };
    Summary s;
    std::int64_t frames = 0;
#ifdef FORMATION_HAVE_RENDERER
    if (args->drawing()) {
      FrameArgs fa;
      fa.frames_dir = args->frames;
      fa.video = args->video;
      fa.every = args->every;
      fa.fps = args->fps;
      fa.force = args->force;
      frames = draw().run_recorded(w, opt, fa, args->picture, s);
    } else {
      s = run_world(w, opt);
    }
#else
    s = run_world(w, opt);
#endif
    progress.clear();
    if (!page.empty()) {
      ViewOptions vo;
      vo.runs = {opt.out_dir};
      vo.cancelled = stop_requested;
      write_view_page(vo, page, true);
    }
    // The MCAP log is made from the run's folder, as `formation export` makes it: the same bytes.
    if (!args->mcap.empty()) {
      McapOptions mo;
      mo.every = args->mcap_every;
      export_mcap(opt.out_dir, args->mcap, mo, true);
    }
    if (!args->quiet) {
      print_summary(w, s, args->out);
      if (!page.empty()) std::cout << "  view        " << page << "\n";
      if (!args->mcap.empty()) std::cout << "  mcap        " << args->mcap << "\n";
      if (!args->frames.empty())
        std::cout << "  frames      " << frames << " in " << args->frames << "/frame_000000.png ...\n";
      if (!args->video.empty()) std::cout << "  video       " << args->video << "\n";
    } else {
      for (const auto& f : s.expect_failures) std::cerr << args->world << ": expectation failed: " << f << "\n";
    }
    code = s.expect_passed ? kOk : kExpectFailed;
  });
}

}  // namespace formation::cli
