// formation compare: run several worlds (typically one scene under each strategy) and
// tabulate what each measured; with --out, compare.csv, compare.md and compare.png.
#include "common.hpp"
#include "view_page.hpp"

#include <formation/output_dir.hpp>
#include <formation/world_loader.hpp>

#include "draw.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

namespace formation::cli {
namespace {

// One column: its name, and its value in a summary (none: empty in CSV, "-" in tables);
// a flag's 0 or 1 is shown as false or true.
struct Column {
  const char* name;
  std::optional<double> (*number)(const Summary&);
  bool flag = false;
  bool count = false;  // an integer count: printed whole (19420, never 1.942e+04)
};

std::optional<double> yes_no(bool b) { return b ? 1.0 : 0.0; }

const Column kColumns[] = {
    {"reached_goal", [](const Summary& s) { return yes_no(s.reached_goal); }, true},
    {"time_to_goal", [](const Summary& s) { return s.time_to_goal; }},
    {"collision_free", [](const Summary& s) { return yes_no(s.contacts_robot_robot + s.contacts_robot_obstacle == 0); }, true},
    {"min_clearance_robot_robot", [](const Summary& s) { return s.min_clearance_robot_robot; }},
    {"min_clearance_robot_obstacle", [](const Summary& s) { return s.min_clearance_robot_obstacle; }},
    {"formed_at", [](const Summary& s) { return s.formation ? s.formation->formed_at : std::nullopt; }},
    {"shape_error_final",
     [](const Summary& s) { return s.formation ? std::optional<double>(s.formation->shape_error_final) : std::nullopt; }},
    {"shape_error_max_after_formed",
     [](const Summary& s) { return s.formation ? s.formation->shape_error_max_after_formed : std::nullopt; }},
    {"path_length_total", [](const Summary& s) { return std::optional<double>(s.path_length_total); }},
    {"control_effort", [](const Summary& s) { return std::optional<double>(s.control_effort); }},
    {"stalled", [](const Summary& s) { return yes_no(s.stall.has_value()); }, true},
    // With a safety filter (docs/safety.md): robot-steps it changed, and those it found infeasible.
    {"safety_interventions",
     [](const Summary& s) { return s.safety ? std::optional<double>(static_cast<double>(s.safety->interventions)) : std::nullopt; },
     false, true},
    {"safety_infeasible",
     [](const Summary& s) { return s.safety ? std::optional<double>(static_cast<double>(s.safety->infeasible)) : std::nullopt; },
     false, true},
    {"expect_passed", [](const Summary& s) { return yes_no(s.expect_passed); }, true},
};

std::string shortest(double v) {
  char b[64];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

// A value as the table shows it: true/false, 4 significant digits, or "-".
std::string shown(const Column& c, const Summary& s) {
  const auto v = c.number(s);
  if (!v) return "-";
  if (c.flag) return *v != 0 ? "true" : "false";
  if (c.count) return std::to_string(static_cast<long long>(*v));
  return fmt(*v, 4);
}

struct Row {
  std::string world;
  Summary summary;
};

std::string csv(const std::vector<Row>& rows) {
  std::string out = "world,controller";
  for (const Column& c : kColumns) out += std::string(",") + c.name;
  out += "\n";
  for (const Row& r : rows) {
    out += r.world + "," + r.summary.controller;
    for (const Column& c : kColumns) {
      out += ",";
      const auto v = c.number(r.summary);
      if (v) out += c.flag ? (*v != 0 ? "true" : "false") : shortest(*v);
    }
    out += "\n";
  }
  return out;
}

// The same table as Markdown (for a README or a paper's notes), or aligned for a terminal.
std::string table(const std::vector<Row>& rows, bool markdown) {
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head = {"world", "controller"};
  for (const Column& c : kColumns) head.push_back(c.name);
  cells.push_back(head);
  for (const Row& r : rows) {
    std::vector<std::string> line = {r.world, r.summary.controller};
    for (const Column& c : kColumns) line.push_back(shown(c, r.summary));
    cells.push_back(line);
  }
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& line : cells)
    for (std::size_t k = 0; k < line.size(); ++k) width[k] = std::max(width[k], line[k].size());
  std::string out;
  for (std::size_t r = 0; r < cells.size(); ++r) {
    for (std::size_t k = 0; k < cells[r].size(); ++k) {
      const std::string pad(width[k] - cells[r][k].size(), ' ');
      out += markdown ? "| " + cells[r][k] + pad + " " : cells[r][k] + pad + (k + 1 < cells[r].size() ? "  " : "");
    }
    out += markdown ? "|\n" : "\n";
    if (markdown && r == 0) {
      for (std::size_t k = 0; k < width.size(); ++k) out += "|" + std::string(width[k] + 2, '-');
      out += "|\n";
    }
  }
  return out;
}

}  // namespace

void setup_compare(CLI::App& app, int& code) {
  struct Args {
    std::vector<std::string> worlds, sets;
    std::string out;
    bool force = false, quiet = false;
    std::string size = "640x400", view, viewport;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("compare", "Run several worlds and compare what each measured, one row per world");
  cmd->footer(
      "Prints one table: world, controller, reached_goal, time_to_goal, collision_free, the smallest\n"
      "clearances, formed_at, the shape errors, path_length_total, control_effort, stalled, the safety filter's\n"
      "interventions and infeasible robot-steps (\"-\" without one), expect_passed.\n"
      "With --out DIR it writes the same as compare.csv and compare.md"
#ifdef FORMATION_HAVE_RENDERER
      ", and compare.png: one panel per\nworld with its trajectories and, at the end, the formation and its slots, and under them\n"
      "the shape error and the smallest clearance against time, a line per world"
#endif
      ".\nExit 1 if any world's expectations failed. Example:\n"
      "  formation compare worlds/compare/*.yaml --out out/compare\n");
  cmd->add_option("worlds", args->worlds, "World files (YAML)")->required();
  add_set_option(cmd, args->sets);
  add_plugin_option(cmd);
  cmd->add_option("-o,--out", args->out, "Folder for compare.csv, compare.md and compare.png (created if missing)");
  cmd->add_flag("-f,--force", args->force, "Write into a non-empty --out folder");
  cmd->add_flag("-q,--quiet", args->quiet, "No table and no progress bar");
#ifdef FORMATION_HAVE_RENDERER
  cmd->add_option("--size", args->size, "Size of one panel of compare.png, pixels")->capture_default_str()->check(size_validator());
  add_view_option(cmd, args->view, true);
  add_viewport_option(cmd, args->viewport);
#else
  cmd->add_option("--view", args->view, "FILE.html: also write formation view's page of the runs side by side");
#endif
  cmd->callback([args, &code] {
    // Every world is loaded first, so a bad file fails before anything runs.
    std::vector<World> worlds;
    for (const std::string& path : args->worlds) worlds.push_back(load_world_file(path, stop_requested, overrides(args->sets)));
    // --view FILE.html: every run into a hidden folder beside the page, then one page of them all.
    const std::string page = is_html_path(args->view) ? args->view : "";
    if (!page.empty()) refuse_existing(page, args->force);
    std::unique_ptr<TemporaryFolder> scratch;
    if (!page.empty()) scratch = std::make_unique<TemporaryFolder>(page);
    std::vector<std::string> run_dirs;
    std::unique_ptr<OutputDir> out;
    if (!args->out.empty()) out = std::make_unique<OutputDir>(args->out, args->force);
    std::vector<Row> rows;
#ifdef FORMATION_HAVE_RENDERER
    PictureArgs picture;
    picture.size = args->size;
    picture.view = viewport_of(args->view, args->viewport);
    std::vector<Picture> panels;
    // compare.png's bottom row: shape error and the smallest robot-robot and robot-obstacle
    // clearances against time, a line per world, from its recorded states.
    ChartPanel shape_chart{"", "t (s)", "shape error (m)", {}},
        robots_chart{"", "t (s)", "robot-robot clearance (m)", {}},
        obstacles_chart{"", "t (s)", "robot-obstacle clearance (m)", {}};
#endif
    for (const World& w : worlds) {
      Progress progress(!args->quiet);
      RunOptions opt = cancellable_run();
      opt.progress = [&progress](std::int64_t d, std::int64_t t) { progress(d, t); };
      if (scratch) {
        opt.out_dir = scratch->path() + "/" + std::to_string(run_dirs.size());
        run_dirs.push_back(opt.out_dir);
      }
#ifdef FORMATION_HAVE_RENDERER
      if (out) {
        Summary s;
        ChartLine shape{w.name, {}, {}}, robots{w.name, {}, {}}, obstacles{w.name, {}, {}};
        FunctionRecorder series([&](const StepView& v) {
          if (v.state.step % w.record_every != 0 && !v.last) return;
          if (v.shape_error) shape.x.push_back(v.state.time), shape.y.push_back(*v.shape_error);
          robots.x.push_back(v.state.time);
          robots.y.push_back(v.clearances.robot_robot);
          obstacles.x.push_back(v.state.time);
          obstacles.y.push_back(v.clearances.robot_obstacle);
        });
        opt.recorders.push_back(&series);
        // One legend for the whole sheet, under the panels; none in each.
        picture.no_legend = true;
        panels.push_back(draw().panel(w, opt, picture, s));
        shape_chart.lines.push_back(std::move(shape));
        robots_chart.lines.push_back(std::move(robots));
        obstacles_chart.lines.push_back(std::move(obstacles));
        rows.push_back(Row{w.name, std::move(s)});
      } else {
        rows.push_back(Row{w.name, run_world(w, opt)});
      }
#else
      rows.push_back(Row{w.name, run_world(w, opt)});
#endif
      progress.clear();
    }
    if (!args->quiet) std::cout << table(rows, false);
    if (out) {
      out->add("compare.csv", csv(rows));
      out->add("compare.md", table(rows, true));
#ifdef FORMATION_HAVE_RENDERER
      // Panels in a grid of up to three columns, left to right, top to bottom.
      const int pw = panels.front().width, ph = panels.front().height;
      const int cols = std::min<int>(3, static_cast<int>(panels.size()));
      const int grid_rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
      // Under them, the time-series charts side by side, as wide as the grid.
      // A chart only where some world has a finite value for it (a shape; a pair of bodies).
      std::vector<ChartPanel> charts;
      for (ChartPanel* c : {&shape_chart, &robots_chart, &obstacles_chart})
        if (std::any_of(c->lines.begin(), c->lines.end(), [](const ChartLine& l) {
              return std::any_of(l.y.begin(), l.y.end(), [](double v) { return std::isfinite(v); });
            }))
          charts.push_back(std::move(*c));
      const Picture row = charts.empty() ? Picture{}
                                         : draw().charts(charts, cols * pw / static_cast<int>(charts.size()), ph,
                                                         static_cast<int>(charts.size()));
      std::vector<const World*> all;
      for (const World& w : worlds) all.push_back(&w);
      const Picture key = draw().legend(all, picture, cols * pw, ph);
      Picture sheet;
      sheet.width = cols * pw;
      sheet.height = grid_rows * ph + key.height + row.height;
      sheet.rgba.assign(static_cast<std::size_t>(sheet.width) * sheet.height * 4, 255);
      for (std::size_t k = 0; k < panels.size(); ++k)
        paste(sheet, panels[k], static_cast<int>(k) % cols * pw, static_cast<int>(k) / cols * ph);
      paste(sheet, key, 0, grid_rows * ph);
      paste(sheet, row, 0, grid_rows * ph + key.height);
      out->add("compare.png", draw().png(sheet, 9, 0));
#endif
      out->commit();
      if (!args->quiet)
        std::cout << "wrote " << args->out << "/{compare.csv, compare.md"
#ifdef FORMATION_HAVE_RENDERER
                  << ", compare.png"
#endif
                  << "}\n";
    }
    if (!page.empty()) {
      ViewOptions vo;
      vo.runs = run_dirs;
      vo.cancelled = stop_requested;
      write_view_page(vo, page, true);
      if (!args->quiet) std::cout << "wrote " << page << " (" << run_dirs.size() << " runs side by side)\n";
    }
    code = std::all_of(rows.begin(), rows.end(), [](const Row& r) { return r.summary.expect_passed; }) ? kOk
                                                                                                         : kExpectFailed;
  });
}

}  // namespace formation::cli
