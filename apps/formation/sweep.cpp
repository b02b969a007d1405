// formation sweep: parameter sweeps and Monte Carlo trials of one base world, in-process
// on a pool of threads, resumable, and split into shards for a cluster.
#include "common.hpp"
#include "draw.hpp"

#include <formation/plugin.hpp>

#include <formation/output_dir.hpp>
#include <formation/sweep.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

namespace formation::cli {
namespace {

struct SweepArgs {
  std::string sweep, out, shard, merge;
  int jobs = 0;
  bool resume = false, force = false, quiet = false;
  // Slurm
  bool slurm = false, submit = false;
  std::int64_t array_size = 0, shards = 0;
  int cpus = 1;
  std::string partition, time;
  SweepFigureArgs figure;
  std::string table, compare, metrics;  // --table md|latex, --compare KEY=A,B, --metrics a,b
};

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The --plugin arguments that load, in a shard's command, the plug-ins this one loaded.
std::string plugin_arguments() {
  std::string out;
  for (const std::string& p : loaded_plugins()) out += " --plugin " + shell_quote(p);
  return out;
}

std::string absolute(const std::string& p) { return std::filesystem::absolute(p).lexically_normal().string(); }

// A path that goes into a script or a printed command: refused if it holds a control
// character (a newline would end an #SBATCH line and start a command), else absolute.
std::string script_path(const std::string& p, const char* option) {
  for (const unsigned char c : p)
    if (c < 0x20 || c == 0x7f)
      throw CLI::ValidationError(option, "the path holds a control character (a newline, a tab...); a script cannot "
                                         "carry it safely: rename it");
  return absolute(p);
}

// An #SBATCH file name: double-quoted for sbatch's own parsing of the line, with each '%'
// doubled (Slurm's literal percent), so spaces and '%' in the folder stay what they are.
// '"' and '\\' have no safe spelling there and are refused.
std::string sbatch_file(const std::string& dir, const std::string& pattern) {
  if (dir.find_first_of("\"\\") != std::string::npos)
    throw CLI::ValidationError("--out", "a Slurm output folder may not hold '\"' or '\\': rename it");
  std::string out = "\"";
  for (const char c : dir) out += c == '%' ? std::string("%%") : std::string(1, c);
  return out + "/" + pattern + "\"";
}

// Runs `command`, returning its standard output; throws OutputError when it fails.
std::string capture(const std::string& command) {
  std::FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) throw OutputError("cannot start: " + command);
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (status != 0) throw OutputError(command + " failed: " + (out.empty() ? "exit status " + std::to_string(status) : out));
  return out;
}

// DIR/sweep.sbatch (a job array, task I running --shard I/K) and DIR/merge.sbatch (the
// merge, to run after every task), and with --submit both through sbatch.
void write_slurm(const Sweep& s, const SweepArgs& a, int& code) {
  const std::int64_t k = a.array_size > 0 ? std::min<std::int64_t>(a.array_size, s.runs())
                                          : std::min<std::int64_t>(s.runs(), 100);
  for (const auto& [opt, v] : {std::pair<const char*, const std::string*>{"--partition", &a.partition}, {"--time", &a.time}})
    if (v->find_first_of("\n\r") != std::string::npos) throw CLI::ValidationError(opt, "must be one line");
  SweepOptions o;
  o.out_dir = a.out;
  o.resume = a.resume;
  o.force = a.force;
  o.shards = k;  // the folder is for shards: each task adds its own runs
  // The names the scripts will carry, checked before the folder is made.
  const std::string exe = script_path(std::filesystem::read_symlink("/proc/self/exe").string(), "formation");
  const std::string dir = script_path(a.out, "--out"), sweep = script_path(a.sweep, "sweep");
  for (const std::string& p : loaded_plugins()) script_path(p, "--plugin");
  sbatch_file(dir, "");
  prepare_sweep(s, o);
  std::string head = "#!/bin/sh\n";
  if (!a.partition.empty()) head += "#SBATCH --partition=" + a.partition + "\n";
  if (!a.time.empty()) head += "#SBATCH --time=" + a.time + "\n";
  std::string array = head + "#SBATCH --job-name=formation-sweep\n#SBATCH --array=0-" + std::to_string(k - 1) +
                      "\n#SBATCH --cpus-per-task=" + std::to_string(a.cpus) + "\n#SBATCH --output=" +
                      sbatch_file(dir, "slurm-%A_%a.out") + "\n"
                      "# Task I runs the runs whose id % " + std::to_string(k) + " == I into the shared folder,\n"
                      "# on the CPUs Slurm gave the task.\n"
                      "FORMATION_THREADS=\"${SLURM_CPUS_PER_TASK:-" + std::to_string(a.cpus) + "}\"\n"
                      "export FORMATION_THREADS\n"
                      "exec " + shell_quote(exe) + " sweep" + plugin_arguments() + " " + shell_quote(sweep) + " --out " + shell_quote(dir) +
                      " --shard \"$SLURM_ARRAY_TASK_ID/" + std::to_string(k) + "\" -j " + std::to_string(a.cpus) +
                      " --resume -q\n";
  std::string merge = head + "#SBATCH --job-name=formation-merge\n#SBATCH --output=" +
                      sbatch_file(dir, "slurm-merge-%j.out") + "\n"
                      "exec " + shell_quote(exe) + " sweep" + plugin_arguments() + " --merge " + shell_quote(dir) + "\n";
  // Atomically, and never through a link planted at either name: a new file takes its place.
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"sweep.sbatch", array}, {"merge.sbatch", merge}})
    write_file_atomically(std::filesystem::path(dir) / name, text);
  if (!a.quiet)
    std::cout << "wrote " << dir << "/sweep.sbatch (" << k << " tasks for " << s.runs() << " runs) and merge.sbatch\n";
  if (a.submit) {
    const std::string id = capture("sbatch --parsable " + shell_quote(dir + "/sweep.sbatch"));
    const std::string job = id.substr(0, id.find(';'));
    const std::string mid =
        capture("sbatch --parsable --dependency=afterok:" + job + " " + shell_quote(dir + "/merge.sbatch"));
    std::cout << "submitted job array " << job << " and merge job " << mid.substr(0, mid.find(';')) << "\n";
  } else if (!a.quiet) {
    std::cout << "submit with: jid=$(sbatch --parsable " << shell_quote(dir + "/sweep.sbatch")
              << ") && sbatch --dependency=afterok:${jid%%;*} " << shell_quote(dir + "/merge.sbatch") << "\n";
  }
  code = kOk;
}

// "I/K" -> (I, K).
std::pair<std::int64_t, std::int64_t> parse_shard(const std::string& text) {
  long long i = -1, k = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lld/%lld%c", &i, &k, &tail) != 2 || k < 1 || i < 0 || i >= k)
    throw CLI::ValidationError("--shard", "expected I/K with 0 <= I < K, such as 3/8; got '" + text + "'");
  return {i, k};
}

}  // namespace

void setup_sweep(CLI::App& app, int& code) {
  auto args = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Run a parameter sweep or Monte Carlo trials of one world, with statistics");
  cmd->footer(
      "A sweep file names a base world and what varies:\n"
      "  base: ../worlds/paper.yaml      # relative to the sweep file\n"
      "  vary:                           # Cartesian product, first key slowest\n"
      "    controller.beta: [0.5, 1, 2, 4]\n"
      "  sample: {method: latin_hypercube, n: 50, ranges: {controller.rho0: [1, 4]}}   # optional\n"
      "  trials: 20                      # seeds 0..19 per point (without it: one run, the world's seed)\n"
      "  keep: [summary]                 # or [summary, trajectory]: each run's outputs in DIR/runs/ID/\n"
      "Every run is the base world with --set KEY=VALUE for its values (and seed=TRIAL); all of\n"
      "them are loaded and checked before the first runs. It writes into DIR:\n"
      "  sweep.json      the sweep, the hashes of its file and base world, the version, timing\n"
      "  runs/ID.json    one record per finished run, written whole; --resume keeps them\n"
      "  runs.csv        run,point,trial,<varied keys>,seed,status,<metrics>,expect_failed,reason: a row per run\n"
      "  stats.csv       per point: each rate (success: expect held; collision_free, reached_goal, ...,\n"
      "                  each expect key) with its 95% Wilson interval; per metric n, mean, sd, the 95%\n"
      "                  Student t interval of the mean, median with its bootstrap interval, 2.5-97.5% range\n"
      "runs.csv and stats.csv are byte-identical at any -j and for any split into shards.\n"
      "On a cluster: --shard I/K in each task of a job array, then --merge DIR.\n"
      "Examples:\n"
      "  formation sweep worlds/sweeps/paper_beta.yaml --out out/beta -j 2\n"
      "  formation sweep worlds/sweeps/paper_beta.yaml --out out/beta --resume\n"
      "  formation sweep worlds/sweeps/paper_beta.yaml --out out/beta --shard 3/8\n"
      "  formation sweep --merge out/beta\n"
      "  formation sweep --figure out/beta/runs.csv --x controller.beta --y success -o beta.png\n"
      "  formation sweep --table md out/beta\n"
      "  formation sweep --compare safety.type=none,cbf out/filters > paired.csv\n"
      "  formation sweep worlds/sweeps/paper_beta.yaml --out /shared/beta --slurm --array-size 8 --submit\n");
  cmd->add_option("sweep", args->sweep, "Sweep file (YAML)");
  add_plugin_option(cmd);
  cmd->add_option("-o,--out", args->out, "Folder for sweep.json, runs/, runs.csv and stats.csv");
  cmd->add_option("-j,--jobs", args->jobs, "Runs at a time, each on its own thread (default: every core)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--resume", args->resume, "Keep the runs recorded in --out and do only the missing ones");
  cmd->add_flag("-f,--force", args->force, "Start over in a --out folder made by another sweep (its records go)");
  cmd->add_option("--shard", args->shard, "Run only shard I of K (runs whose id % K == I), e.g. 3/8");
  cmd->add_option("--shards", args->shards, "Prepare --out for K shards and print the K commands that run them")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000}));
  cmd->add_option("--merge", args->merge, "Write runs.csv and stats.csv of a sweep folder whose shards all finished");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar and no summary line");
  cmd->add_flag("--slurm", args->slurm, "Write DIR/sweep.sbatch (a Slurm job array of --shard tasks) and DIR/merge.sbatch");
  cmd->add_option("--array-size", args->array_size, "Tasks in the job array (default: runs, at most 100)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000}));
  cmd->add_option("--partition", args->partition, "Slurm partition for both jobs");
  cmd->add_option("--time", args->time, "Slurm time limit of each task, e.g. 00:30:00");
  cmd->add_option("--cpus-per-task", args->cpus, "CPUs each task asks for, and its -j")->check(CLI::Range(1, 1024));
  cmd->add_flag("--submit", args->submit, "With --slurm: submit both with sbatch, the merge after the whole array");
  cmd->add_option("--table", args->table,
                  "Print the statistics of the finished sweep folder (the positional) as a table: md or latex")
      ->check(CLI::IsMember({"md", "latex"}));
  cmd->add_option("--metrics", args->metrics,
                  "With --table: the metrics, comma-separated (default: time to goal, clearances, path length, effort)");
  cmd->add_option("--compare", args->compare,
                  "Paired comparison in the finished sweep folder (the positional): KEY=A,B (B - A, same seeds), as CSV");
#ifdef FORMATION_HAVE_RENDERER
  cmd->add_option("--figure", args->figure.runs, "Draw a runs.csv: --y against --x, a line per value of --by, into -o FILE.png");
  cmd->add_option("--x", args->figure.x,
                  "With --figure: the varied key on the x axis (numbers, or names such as safety.type)");
  cmd->add_option("--y", args->figure.y, "With --figure: 'success' (expect held; Wilson interval) or a metric column (mean, 95% CI)")
      ->capture_default_str();
  cmd->add_option("--by", args->figure.by, "With --figure: one line (or set of bars) per value of this column");
  cmd->add_option("--kind", args->figure.kind, "With --figure: lines (a numeric --x), bars (names: the default) or box")
      ->check(CLI::IsMember({"lines", "bars", "box"}));
  cmd->add_option("--output", args->figure.output, "With --figure: the PNG to write (also -o with --figure)");
  cmd->add_option("--title", args->figure.title, "With --figure: a title above the chart");
  cmd->add_option("--size", args->figure.size, "With --figure: picture size")->capture_default_str()->check(size_validator());
  cmd->add_option("--dpi", args->figure.dpi, "With --figure: resolution stored in the PNG")->capture_default_str()
      ->check(CLI::Range(0.0, 10000.0));
#endif
  cmd->callback([args, &code] {
#ifdef FORMATION_HAVE_RENDERER
    if (!args->figure.runs.empty()) {
      SweepFigureArgs f = args->figure;
      if (f.output.empty()) f.output = args->out;  // -o names the picture with --figure
      if (f.output.empty()) throw CLI::ValidationError("--figure", "name the picture: -o FILE.png");
      if (f.x.empty()) throw CLI::ValidationError("--figure", "name the x axis: --x KEY (a varied key of the sweep)");
      f.force = args->force;
      f.quiet = args->quiet;
      draw().sweep_figure(f);
      code = kOk;
      return;
    }
#endif
    if (!args->table.empty() || !args->compare.empty()) {
      const std::string dir = !args->sweep.empty() ? args->sweep : args->out;
      if (dir.empty())
        throw CLI::ValidationError(args->table.empty() ? "--compare" : "--table",
                                   "name the sweep folder: formation sweep --table md DIR");
      if (!args->table.empty()) {
        std::vector<std::string> metrics;
        std::stringstream list(args->metrics);
        for (std::string m; std::getline(list, m, ',');)
          if (!m.empty()) metrics.push_back(m);
        std::cout << sweep_table(dir, args->table, metrics);
      } else {
        const std::string& c = args->compare;
        const std::size_t eq = c.find('='), comma = c.find(',', eq == std::string::npos ? 0 : eq);
        if (eq == std::string::npos || eq == 0 || comma == std::string::npos || comma == eq + 1 || comma + 1 == c.size())
          throw CLI::ValidationError("--compare", "must be KEY=A,B (two values of one varied key), got '" + c + "'");
        std::cout << compare_sweep(dir, args->compare.substr(0, eq), args->compare.substr(eq + 1, comma - eq - 1),
                                   args->compare.substr(comma + 1));
      }
      code = kOk;
      return;
    }
    if (!args->merge.empty()) {
      if (!args->sweep.empty() || !args->out.empty())
        throw CLI::ValidationError("--merge", "takes the sweep folder alone: formation sweep --merge DIR");
      const SweepResult r = merge_sweep(args->merge);
      if (!args->quiet)
        std::cout << "merged " << r.total << " runs into " << args->merge << "/runs.csv and stats.csv (" << r.succeeded
                  << " succeeded)\n";
      code = kOk;
      return;
    }
    if (args->sweep.empty()) throw CLI::ValidationError("sweep", "name a sweep file (or --merge DIR)");
    if (args->out.empty()) throw CLI::ValidationError("--out", "a sweep needs --out DIR for its records and tables");
    // A shard task's sweep was checked whole when its folder was prepared (--shards,
    // --slurm); it loads only its own runs' worlds, as it runs them.
    const Sweep s = load_sweep_file(args->sweep, stop_requested, args->shard.empty());
    if (args->submit && !args->slurm) throw CLI::ValidationError("--submit", "goes with --slurm");
    if (args->shards > 0 && args->shard.empty() && !args->slurm) {
      // The split is fixed (run id % K), so preparing the folder is all there is to do.
      SweepOptions o;
      o.out_dir = args->out;
      o.resume = args->resume;
      o.force = args->force;
      o.shards = args->shards;
      // Commands to paste: every path quoted and absolute, so they run from anywhere as
      // printed; checked before the folder is made.
      const std::string out = shell_quote(script_path(args->out, "--out"));
      const std::string sweep = shell_quote(script_path(args->sweep, "sweep"));
      for (const std::string& p : loaded_plugins()) script_path(p, "--plugin");
      prepare_sweep(s, o);
      std::cout << "prepared " << args->out << " for " << args->shards << " shards of " << s.runs()
                << " runs; run each, on any machine that sees the folder, then merge:\n";
      for (std::int64_t i = 0; i < args->shards; ++i)
        std::cout << "  formation sweep" << plugin_arguments() << " " << sweep << " --out " << out << " --shard " << i
                  << "/" << args->shards << " --resume\n";
      std::cout << "  formation sweep" << plugin_arguments() << " --merge " << out << "\n";
      code = kOk;
      return;
    }
    if (args->slurm) {
      if (!args->shard.empty()) throw CLI::ValidationError("--slurm", "writes the shards itself; drop --shard");
      write_slurm(s, *args, code);
      return;
    }
    SweepOptions o;
    o.out_dir = args->out;
    o.jobs = args->jobs;
    o.resume = args->resume;
    o.force = args->force;
    if (!args->shard.empty()) std::tie(o.shard, o.shards) = parse_shard(args->shard);
    o.cancelled = stop_requested;
    Progress progress(!args->quiet, "run");
    o.progress = [&](std::int64_t done, std::int64_t total) { progress(done, total); };
    SweepResult r;
    try {
      r = run_sweep(s, o);
    } catch (const Cancelled& e) {
      progress.clear();
      std::cerr << "formation: interrupted: " << e.what() << "\n";
      code = kInterrupted;
      return;
    }
    progress.clear();
    for (const std::string& w : r.warnings) std::cerr << "formation: warning: " << w << "\n";
    if (!args->quiet) {
      std::cout << "sweep " << args->sweep << ": " << s.points() << " points x " << s.trials << " trials = " << r.total
                << " runs; ran " << r.ran << (r.skipped ? ", kept " + std::to_string(r.skipped) + " recorded" : "")
                << (r.failed ? ", " + std::to_string(r.failed) + " failed" : "") << " in " << fmt(r.wall_seconds, 3)
                << " s\n";
      if (r.complete)
        std::cout << "  " << r.succeeded << " of " << r.total << " met their expect block; wrote " << args->out
                  << "/runs.csv and stats.csv\n";
      else
        std::cout << "  shard done; when every shard has finished: formation sweep --merge " << args->out << "\n";
    }
    code = kOk;
  });
}

}  // namespace formation::cli
