// formation figure: run one world and draw one figure of it, for a paper.
#include "common.hpp"

#include "draw.hpp"

#include <formation/output_dir.hpp>
#include <formation/world_loader.hpp>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace formation::cli {

void setup_figure(CLI::App& app, int& code) {
  struct Args {
    std::string world, output;
    std::vector<std::string> sets;
    std::vector<double> times;
    double dpi = 150;
    bool force = false, quiet = false;
    PictureArgs picture;
    std::string view;  // --view, the viewport's old name
  };
  auto args = std::make_shared<Args>();
  args->picture.size = "1280x800";
  auto* cmd = app.add_subcommand("figure", "Run one world and draw one figure of it, for a paper");
  cmd->footer(
      "Draws every robot's trajectory and the formation at the times given by --at, fading from\n"
      "early (faint) to late (solid), each labelled with its time, and the slots of the last one.\n"
      "Without --at: five times evenly from 0 to when the leader reached the goal and, with a\n"
      "formation block, the shape was formed again there (or the end of the run). Examples:\n"
      "  formation figure worlds/paper.yaml -o paper.png\n"
      "  formation figure worlds/paper.yaml -o paper.png --at 0,40,60,95 --size 1600x1000 --dpi 300\n"
      "  formation figure worlds/paper.yaml -o zoom.png --at 0,40,60,95 --viewport 5,5,75,35 --title \"Fig. 3\"\n");
  cmd->add_option("world", args->world, "World file (YAML)")->required();
  add_set_option(cmd, args->sets);
  add_plugin_option(cmd);
  cmd->add_option("-o,--output", args->output, "PNG file to write")->required();
  cmd->add_option("--at", args->times, "Times to draw the formation at, s, comma-separated")->delimiter(',');
  cmd->add_option("--size", args->picture.size, "Figure size in pixels")->capture_default_str()->check(size_validator());
  cmd->add_option("--dpi", args->dpi, "Resolution stored in the PNG, for page layout (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10000.0));
  cmd->add_flag("-f,--force", args->force, "Replace an existing output file");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar and no message");
  add_picture_options(cmd, args->picture);
  add_viewport_option(cmd, args->picture.view);
  add_view_option(cmd, args->view);
  cmd->callback([args, &code] {
    args->picture.view = viewport_of(args->view, args->picture.view);
    std::string ext = std::filesystem::path(args->output).extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ext != ".png")
      throw CLI::ValidationError("--output", "figure writes PNG; name the file *.png, not '" + args->output + "'");
    const World w = load_world_file(args->world, stop_requested, overrides(args->sets));
    refuse_existing(args->output, args->force);
    Progress progress(!args->quiet);
    RunOptions opt = cancellable_run();
    opt.progress = [&progress](std::int64_t d, std::int64_t t) { progress(d, t); };
    Summary s;
    std::vector<double> drawn;
    const DrawApi& d = draw();
    const Picture image = d.figure(w, args->times, args->picture, opt, s, drawn);
    const std::string png = d.png(image, 9, args->dpi);  // a figure is written once; make it small
    const std::filesystem::path parent = std::filesystem::path(args->output).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) throw OutputError(args->output + ": cannot create its folder: " + ec.message());
    write_file_atomically(args->output, png);
    progress.clear();
    if (!args->quiet) {
      std::cout << "wrote " << args->output << " (" << image.width << "x" << image.height << "): the formation at t =";
      for (std::size_t k = 0; k < drawn.size(); ++k) std::cout << (k ? ", " : " ") << fmt(drawn[k]);
      std::cout << " s\n";
    }
    code = kOk;
  });
}

}  // namespace formation::cli
