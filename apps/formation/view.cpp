// formation view: an interactive replay of runs in one self-contained HTML page.
#include "common.hpp"

#include "view_page.hpp"

#include <formation/output_dir.hpp>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace formation::cli {

bool is_html_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".html" || ext == ".htm";
}

void write_view_page(const ViewOptions& options, const std::string& output, bool quiet) {
  ViewReport r;
  const std::string page = build_view_page(options, &r);
  const std::filesystem::path parent = std::filesystem::path(output).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec) throw OutputError(output + ": cannot create its folder: " + ec.message());
  write_file_atomically(output, page);
  if (quiet) return;
  std::cout << "wrote " << output << " (" << fmt(static_cast<double>(r.bytes) / 1e6, 3) << " MB): " << options.runs.size()
            << " run" << (options.runs.size() == 1 ? "" : "s") << ", " << r.kept << " of " << r.states << " states";
  if (r.stride > 1 && !r.over)
    std::cout << " (1 in " << r.stride << " kept to fit --max-size " << fmt(options.max_bytes / 1e6, 4) << " MB)";
  if (r.over)
    std::cout << " (1 in " << r.stride << " kept; the page is still above --max-size " << fmt(options.max_bytes / 1e6, 4)
              << " MB: its script, the world and the events take the rest)";
  std::cout << "\n";
}

void setup_view(CLI::App& app, int& code) {
  struct Args {
    std::vector<std::string> runs;
    std::string output, title;
    double max_mb = 25;
    bool force = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("view", "Write one HTML page that replays runs: scrub, zoom, hover, charts");
  cmd->footer(
      "Reads the folders formation run --out wrote (trajectory, formation, clearances, contacts,\n"
      "events, obstacles, slots, world.json) and writes one page with everything inside it: it\n"
      "opens from a file, with no server and no network. Several folders play side by side, in\n"
      "step. States are decimated to fit --max-size, and the page says so. In the page: space\n"
      "plays, arrows step and change the speed, +/- zoom, the wheel zooms, dragging pans, a click\n"
      "on a robot follows it, a click on a chart seeks. Examples:\n"
      "  formation run worlds/paper.yaml --out out/paper && formation view out/paper -o paper.html\n"
      "  formation view out/apf out/consensus -o compare.html --title \"apf and consensus\"\n"
      "  formation run worlds/paper.yaml --view paper.html\n");
  cmd->add_option("runs", args->runs, "Folders that formation run --out wrote")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--output", args->output, "HTML file to write")->required();
  cmd->add_option("--max-size", args->max_mb, "Largest page, MB: states are decimated to fit")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 2000.0));
  cmd->add_option("--title", args->title, "Title of the page (default: the runs' names)");
  cmd->add_flag("-f,--force", args->force, "Replace an existing file");
  cmd->add_flag("-q,--quiet", args->quiet, "No message");
  cmd->callback([args, &code] {
    if (!is_html_path(args->output))
      throw CLI::ValidationError("--output", "view writes HTML; name the file *.html, not '" + args->output + "'");
    refuse_existing(args->output, args->force);
    ViewOptions o;
    o.runs = args->runs;
    o.title = args->title;
    o.max_bytes = args->max_mb * 1e6;
    o.cancelled = stop_requested;
    write_view_page(o, args->output, args->quiet);
    code = kOk;
  });
}

}  // namespace formation::cli
