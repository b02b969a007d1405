// formation sweep: parameter sweeps and Monte Carlo trials of one base world, in-process
// on a pool of threads, resumable, and split into shards for a cluster.
#include "common.hpp"

#include <formation/sweep.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

namespace formation::cli {
namespace {

struct SweepArgs {
  std::string sweep, out, shard, merge;
  int jobs = 0;
  bool resume = false, force = false, quiet = false;
};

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
      "  trials: 20                      # seeds 0..19 per point (without it: one run, the world's seed)\n"
      "  keep: [summary]                 # or [summary, trajectory]: each run's outputs in DIR/runs/ID/\n"
      "Every run is the base world with --set KEY=VALUE for its values (and seed=TRIAL); all of\n"
      "them are loaded and checked before the first runs. It writes into DIR:\n"
      "  sweep.json      the sweep, the hashes of its file and base world, the version, timing\n"
      "  runs/ID.json    one record per finished run, written whole; --resume keeps them\n"
      "  runs.csv        run,point,trial,<varied keys>,seed,status,<metrics>,reason: one row per run\n"
      "  stats.csv       per point: success rate (expect held) with its 95% Wilson interval; n, mean,\n"
      "                  median and 2.5-97.5% range of time to goal, clearances, shape error, path length\n"
      "runs.csv and stats.csv are byte-identical at any -j and for any split into shards.\n"
      "On a cluster: --shard I/K in each task of a job array, then --merge DIR.\n"
      "Examples:\n"
      "  formation sweep worlds/sweeps/paper_beta.yaml --out out/beta -j 2\n"
      "  formation sweep worlds/sweeps/paper_beta.yaml --out out/beta --resume\n"
      "  formation sweep worlds/sweeps/paper_beta.yaml --out out/beta --shard 3/8\n"
      "  formation sweep --merge out/beta\n");
  cmd->add_option("sweep", args->sweep, "Sweep file (YAML)");
  cmd->add_option("-o,--out", args->out, "Folder for sweep.json, runs/, runs.csv and stats.csv");
  cmd->add_option("-j,--jobs", args->jobs, "Runs at a time, each on its own thread (default: every core)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--resume", args->resume, "Keep the runs recorded in --out and do only the missing ones");
  cmd->add_flag("-f,--force", args->force, "Start over in a --out folder made by another sweep (its records go)");
  cmd->add_option("--shard", args->shard, "Run only shard I of K (runs whose id % K == I), e.g. 3/8");
  cmd->add_option("--merge", args->merge, "Write runs.csv and stats.csv of a sweep folder whose shards all finished");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar and no summary line");
  cmd->callback([args, &code] {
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
    const Sweep s = load_sweep_file(args->sweep, stop_requested);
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
