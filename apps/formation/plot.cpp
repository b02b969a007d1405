// formation plot: time series from the CSV files a run left in its --out folder, one
// chart per quantity, drawn by the renderer's draw_chart in the figures' style.
#include "common.hpp"

#include "csv.hpp"
#include "draw.hpp"

#include <formation/output_dir.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace formation::cli {
namespace {

// A run's file, with a reason when a quantity's file is missing for a reason the run
// knows (no formation block, no filter, no graph).
CsvTable read_table(const std::filesystem::path& path) {
  const bool run = std::filesystem::exists(path.parent_path() / "trajectory.csv");
  if (run && !std::filesystem::exists(path)) {
    if (path.filename() == "formation.csv")
      throw OutputError(path.string() + ": not there: the world has no formation block, so the run measured no shape");
    if (path.filename() == "safety.csv") throw OutputError(path.string() + ": not there: the world has no safety filter");
    if (path.filename() == "network.csv")
      throw OutputError(path.string() + ": not there: the world has no communication graph");
  }
  return read_csv_table(path, true);
}

// The index of a column the file must have.
std::size_t column(const CsvTable& t, const std::string& name, const std::filesystem::path& file) {
  return required_column(t, name, file);
}

// Columns of one file as lines against t.
std::vector<ChartLine> columns(const std::filesystem::path& file, const std::vector<std::pair<std::string, std::string>>& cols) {
  const CsvTable t = read_table(file);
  const std::size_t tc = column(t, "t", file);
  std::vector<ChartLine> lines;
  for (const auto& [name, label] : cols) {
    const std::size_t c = column(t, name, file);
    ChartLine l;
    l.label = label;
    for (const auto& r : t.rows) {
      l.x.push_back(csv_number(r[tc], file));
      l.y.push_back(csv_number(r[c], file));
    }
    lines.push_back(std::move(l));
  }
  return lines;
}

// Each robot's speed |v| from trajectory.csv: a line per robot up to eight robots, else
// the mean and the largest over the robots.
std::vector<ChartLine> speeds(const std::filesystem::path& file) {
  const CsvTable t = read_table(file);
  const std::size_t tc = column(t, "t", file), rc = column(t, "robot", file),
                    vx = column(t, "vx", file), vy = column(t, "vy", file);
  std::vector<std::string> order;
  std::map<std::string, ChartLine> by_robot;
  std::map<double, std::vector<double>> by_time;
  for (const auto& r : t.rows) {
    const double time = csv_number(r[tc], file), v = std::hypot(csv_number(r[vx], file), csv_number(r[vy], file));
    if (!by_robot.count(r[rc])) order.push_back(r[rc]);
    ChartLine& l = by_robot[r[rc]];
    l.label = r[rc];
    l.x.push_back(time);
    l.y.push_back(v);
    by_time[time].push_back(v);
  }
  std::vector<ChartLine> lines;
  if (order.size() <= 8) {
    for (const std::string& name : order) lines.push_back(by_robot[name]);
    return lines;
  }
  ChartLine mean{"mean over " + std::to_string(order.size()) + " robots", {}, {}}, most{"largest", {}, {}};
  for (const auto& [time, v] : by_time) {
    double sum = 0, top = 0;
    for (double x : v) sum += x, top = std::max(top, x);
    mean.x.push_back(time), mean.y.push_back(sum / static_cast<double>(v.size()));
    most.x.push_back(time), most.y.push_back(top);
  }
  return {mean, most};
}

// What --y can name: the file and columns each comes from (speed is computed from
// trajectory.csv), the axis label, and the help line.
struct Quantity {
  const char* name;
  const char* help;
  const char* y_label;
  const char* file;
  std::vector<std::pair<std::string, std::string>> columns;  // column, line label
};
const std::vector<Quantity> kQuantities = {
    {"shape_error", "the shape error E, m", "shape error (m)", "formation.csv", {{"shape_error", ""}}},
    {"tracking_error", "RMS distance of the robots from their slots, m", "tracking error (m)", "formation.csv",
     {{"tracking_error", ""}}},
    {"clearance", "the smallest robot-robot and robot-obstacle gaps, m", "smallest clearance (m)", "clearances.csv",
     {{"robot_robot", "robot-robot"}, {"robot_obstacle", "robot-obstacle"}}},
    {"speed", "each robot's speed, m/s, or the mean and largest above 8 robots", "speed (m/s)", "trajectory.csv", {}},
    {"heading", "the formation frame's heading theta, rad", "heading theta (rad)", "formation.csv", {{"theta", ""}}},
    {"connectivity", "the communication graph's algebraic connectivity lambda_2", "algebraic connectivity",
     "network.csv", {{"lambda2", ""}}},
    {"interventions", "robots whose command the safety filter changed", "robots corrected", "safety.csv",
     {{"interventions", ""}}},
    {"correction", "the safety filter's largest correction |u - u_hat|, m/s^2", "largest correction (m/s^2)",
     "safety.csv", {{"max_correction", ""}}},
};

const Quantity* find_quantity(const std::string& name) {
  for (const Quantity& q : kQuantities)
    if (name == q.name) return &q;
  return nullptr;
}

ChartPanel panel(const std::filesystem::path& dir, const Quantity& q) {
  ChartPanel p;
  p.x_label = "t (s)";
  p.y_label = q.y_label;
  p.lines = q.columns.empty() ? speeds(dir / q.file) : columns(dir / q.file, q.columns);
  return p;
}

}  // namespace

void setup_plot(CLI::App& app, int& code) {
  struct Args {
    std::string dir, output, title, size = "1280x400";
    std::vector<std::string> y;  // empty: the quantities the run has
    double dpi = 150;
    bool force = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  std::string quantities;
  for (const Quantity& q : kQuantities) quantities += std::string("  ") + q.name + ": " + q.help + " (" + q.file + ")\n";
  auto* cmd = app.add_subcommand("plot", "Draw time series from a run's --out folder, one chart per quantity");
  cmd->footer("Quantities for --y (a chart each, stacked top to bottom):\n" + quantities +
              "Examples:\n"
              "  formation run worlds/paper.yaml --out out/paper && formation plot out/paper -o paper_series.png\n"
              "  formation plot out/paper --y shape_error,clearance,speed -o series.png --size 1600x500\n");
  cmd->add_option("run", args->dir, "Folder a run wrote with --out")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--output", args->output, "PNG file to write")->required();
  cmd->add_option("--y", args->y,
                  "Quantities to plot, comma-separated (see below; default: shape_error with a formation, clearance, and "
                  "interventions with a safety filter)")
      ->delimiter(',');
  cmd->add_option("--size", args->size, "Size of one chart in pixels")->capture_default_str()->check(size_validator());
  cmd->add_option("--title", args->title, "Title above the first chart (default: the folder's name)");
  cmd->add_option("--dpi", args->dpi, "Resolution stored in the PNG, for page layout (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10000.0));
  cmd->add_flag("-f,--force", args->force, "Replace an existing output file");
  cmd->add_flag("-q,--quiet", args->quiet, "No message");
  cmd->callback([args, &code] {
    std::string ext = std::filesystem::path(args->output).extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ext != ".png") throw CLI::ValidationError("--output", "plot writes PNG; name the file *.png, not '" + args->output + "'");
    for (const std::string& q : args->y)
      if (!find_quantity(q)) {
        std::string names;
        for (const Quantity& k : kQuantities) names += (names.empty() ? "" : ", ") + std::string(k.name);
        throw CLI::ValidationError("--y", "no quantity '" + q + "' (known: " + names + ")");
      }
    refuse_existing(args->output, args->force);
    const std::filesystem::path dir(args->dir);
    // By default, what the run has: its shape error (a formation block), the clearances
    // (when some pair had one), and the safety filter's interventions (a filter); the
    // speeds when none of these is there.
    const bool defaults = args->y.empty();
    if (defaults) {
      if (std::filesystem::exists(dir / "formation.csv")) args->y.push_back("shape_error");
      args->y.push_back("clearance");
      if (std::filesystem::exists(dir / "safety.csv")) args->y.push_back("interventions");
    }
    std::vector<ChartPanel> panels;
    std::vector<std::string> shown;  // the quantity of each panel
    for (const std::string& q : args->y) {
      ChartPanel p = panel(dir, *find_quantity(q));
      // A series with no finite value (the robot-obstacle gap of a world without
      // obstacles) has no line to draw, nor a place in the legend.
      const auto empty = [](const ChartLine& l) {
        return std::none_of(l.y.begin(), l.y.end(), [](double v) { return std::isfinite(v); });
      };
      p.lines.erase(std::remove_if(p.lines.begin(), p.lines.end(), empty), p.lines.end());
      if (p.lines.empty() && defaults) continue;  // a default the run has no value of
      if (p.lines.empty())
        throw OutputError(args->dir + ": " + q + " has no finite value in this run (no such pair of bodies?)");
      panels.push_back(std::move(p));
      shown.push_back(q);
    }
    if (panels.empty()) {
      panels.push_back(panel(dir, *find_quantity("speed")));
      shown.push_back("speed");
    }
    panels.front().title = args->title.empty() ? std::filesystem::absolute(dir).lexically_normal().filename().string()
                                               : args->title;
    if (panels.front().title.empty()) panels.front().title = dir.parent_path().filename().string();
    int w = 0, h = 0;
    char x = 0;
    std::sscanf(args->size.c_str(), "%d%c%d", &w, &x, &h);
    const DrawApi& d = draw();
    const Picture sheet = d.charts(panels, w, h, 1);
    const std::string png = d.png(sheet, 9, args->dpi);
    const std::filesystem::path parent = std::filesystem::path(args->output).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) throw OutputError(args->output + ": cannot create its folder: " + ec.message());
    write_file_atomically(args->output, png);
    if (!args->quiet) {
      std::cout << "wrote " << args->output << " (" << sheet.width << "x" << sheet.height << "):";
      for (std::size_t k = 0; k < panels.size(); ++k) {
        std::size_t points = 0;
        for (const ChartLine& l : panels[k].lines) points += l.x.size();
        std::cout << (k ? ";" : "") << " " << shown[k] << " (" << panels[k].lines.size() << " line"
                  << (panels[k].lines.size() == 1 ? "" : "s") << ", " << points << " points)";
      }
      std::cout << "\n";
    }
    code = kOk;
  });
}

}  // namespace formation::cli
