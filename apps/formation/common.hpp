#pragma once
// What the subcommands share: exit codes, the one mapping from errors to them, the
// progress bar, the printed summary, and the picture options.
#include <formation/output_dir.hpp>
#include <formation/run.hpp>
#include <formation/world.hpp>
#include <formation/world_loader.hpp>

#include <CLI/CLI.hpp>


#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace formation::cli {

// Documented exit codes (130 as shells report Ctrl-C).
enum Exit : int { kOk = 0, kExpectFailed = 1, kBadInput = 2, kInternal = 3, kNoRenderer = 4, kInterrupted = 130 };

extern const char* const kExitCodes;

// Set by SIGINT and SIGTERM.
extern volatile std::sig_atomic_t g_stop;
inline bool stop_requested() { return g_stop != 0; }

// Whether anything stands at `path` (a file, a FIFO, a folder, a link, a dangling one
// too), looked at without opening it: opening a FIFO would block.
// (Inline: the drawing module, which links none of common.cpp, uses them too.)
inline bool path_taken(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_type t = std::filesystem::symlink_status(path, ec).type();
  return t != std::filesystem::file_type::not_found && t != std::filesystem::file_type::none;
}
// An OutputError unless `force` or nothing stands at `path`.
inline void refuse_existing(const std::string& path, bool force) {
  if (!force && path_taken(path)) throw OutputError(path + ": exists; pass --force to replace it");
}

// The exit code of an error, and the line to print for it on stderr.
int exit_code(const std::exception_ptr& error, std::string& message);

std::string fmt(double v, int precision = 4);

// A one-line bar on stderr, only for a terminal and only once a run has taken a moment.
class Progress {
 public:
  // `unit`: what is counted ("step", "run").
  explicit Progress(bool enabled, std::string unit = "step");
  ~Progress() { clear(); }
  void operator()(std::int64_t done, std::int64_t total);
  void clear();

 private:
  bool enabled_;
  std::string unit_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

void print_summary(const World& w, const Summary& s, const std::string& out);
/// The loader's warnings for `w` on stderr, one "FILE:LINE:COL: warning: ..." line each,
/// unless `quiet` (-q).
void print_warnings(const World& w, bool quiet);

// --set KEY=VALUE, repeatable: changes to every world the subcommand loads.
void add_set_option(CLI::App* cmd, std::vector<std::string>& sets);
// --plugin LIB.so, repeatable: loaded as it is parsed, before any world is read.
void add_plugin_option(CLI::App* cmd);
// The --set arguments as overrides (a LoadError naming one without '=').
std::vector<Override> overrides(const std::vector<std::string>& sets);

// The run options every subcommand starts from: cancellable by Ctrl-C.
RunOptions cancellable_run();

struct PictureArgs {
  std::string heatmap, title, sensing_ring;
  std::string view;  // "", "arena", or X0,Y0,X1,Y1
  std::string size = "1280x720";
  bool names = false, no_trails = false, no_links = false, no_legend = false, corrections = false;
};

#ifdef FORMATION_HAVE_RENDERER
// "WxH"; the renderer checks the range.
CLI::Validator size_validator();
// The options that say what a picture shows, shared by run, figure and compare.
void add_picture_options(CLI::App* cmd, PictureArgs& a);
// --view X0,Y0,X1,Y1 | arena (figure, compare, run's frames).
// `page`: a FILE.html is taken too (compare: a page of its runs).
void add_view_option(CLI::App* cmd, std::string& view, bool page = false);
/// `--viewport X0,Y0,X1,Y1|arena`: the part of the plane a picture shows.
void add_viewport_option(CLI::App* cmd, std::string& viewport);
/// The viewport asked for: --viewport, or a --view that names no page, which keeps working
/// for one release with a note on stderr naming --viewport. Both at once is a usage error.
std::string viewport_of(const std::string& view, const std::string& viewport);
#endif
// Four comma-separated numbers (the drawing module parses --view with it too).
inline bool parse_view(const std::string& text, std::array<double, 4>& out) {
  std::stringstream in(text);
  std::string part;
  int k = 0;
  while (std::getline(in, part, ',')) {
    if (k == 4) return false;
    char* end = nullptr;
    out[k] = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0') return false;
    ++k;
  }
  return k == 4;
}

// The subcommands, one file each.
void setup_run(CLI::App& app, int& code);
void setup_check(CLI::App& app, int& code);
void setup_validate(CLI::App& app, int& code);
void setup_compare(CLI::App& app, int& code);
void setup_sweep(CLI::App& app, int& code);
void setup_view(CLI::App& app, int& code);
void setup_export(CLI::App& app, int& code);
// formation view's page (view.cpp): a path that names an HTML file, and writing the page.
struct ViewOptions;
// A hidden folder beside `near`, removed with everything in it when this goes.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& near) {
    std::filesystem::path parent = std::filesystem::path(near).parent_path();
    if (parent.empty()) parent = ".";
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    std::string pattern = (parent / ".formation-view-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw OutputError(near + ": cannot make a folder beside it for the run: " + std::strerror(errno));
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

bool is_html_path(const std::string& path);
void write_view_page(const ViewOptions& options, const std::string& output, bool quiet);

// One chart of time series: a line per entry, drawn by the renderer's draw_chart.
struct ChartLine {
  std::string label;  // legend text; empty: none
  std::vector<double> x, y;
};
struct ChartPanel {
  std::string title, x_label, y_label;
  std::vector<ChartLine> lines;
};

// formation sweep --figure (sweep_figure.cpp, in the drawing module).
struct SweepFigureArgs {
  std::string runs, x, y = "success", by, output, title, size = "1280x800";
  std::string kind;  // "", lines, bars or box: "" is lines for a numeric x, bars for a categorical one
  double dpi = 150;
  bool force = false, quiet = false;
};
#ifdef FORMATION_HAVE_RENDERER
void sweep_figure(const SweepFigureArgs& args);
#endif
#ifdef FORMATION_HAVE_RENDERER
void setup_figure(CLI::App& app, int& code);
void setup_plot(CLI::App& app, int& code);
#endif

}  // namespace formation::cli
