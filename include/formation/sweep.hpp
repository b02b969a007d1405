#pragma once
/// @file sweep.hpp
/// Parameter sweeps and Monte Carlo trials: a sweep file names a base world and what
/// varies; every run is the base world with `--set` overrides, run in-process on a pool
/// of threads, each finished run recorded atomically so an interrupted sweep resumes.
#include <formation/cancel.hpp>
#include <formation/world_loader.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace formation {

/// A sweep file, read and checked.
struct Sweep {
  std::string file;  ///< the sweep file, as given
  std::string base;  ///< the base world, resolved against the sweep file's folder
  /// The varied keys in file order, each with its values as YAML text (`2`, `[60, 25]`).
  /// The points are their Cartesian product, the first key varying slowest.
  std::vector<std::pair<std::string, std::vector<std::string>>> vary;
  /// `sample:`: keys drawn together, one row of values per sample, every row combined
  /// with every point of `vary` (the sample varying fastest). Empty without `sample:`.
  std::vector<std::string> sample_keys;
  std::vector<std::vector<std::string>> samples;
  /// Trials per point. With `trials:` given, trial t runs with seed t; without, one trial
  /// with the base world's own seed.
  std::int64_t trials = 1;
  bool seeded = false;
  bool keep_trajectory = false;  ///< keep: [summary, trajectory]: each run's outputs in runs/ID/
  std::string sweep_hash;        ///< FNV-1a 64 of the sweep file's bytes, hex
  std::string base_hash;         ///< FNV-1a 64 of the base world's bytes, hex

  std::int64_t points() const;
  std::int64_t runs() const { return points() * trials; }
  /// The overrides of run `id` (0 .. runs()-1): point id / trials, trial id % trials.
  std::vector<Override> overrides(std::int64_t id) const;
  /// Its varied values in columns() order, as YAML text.
  std::vector<std::string> values(std::int64_t id) const;
  /// The varied keys: those of `vary`, then those of `sample`.
  std::vector<std::string> columns() const;
};

/// Reads a sweep file and loads the world of every run it makes, so that a bad value
/// fails before anything runs. Errors are LoadError at the sweep file's line (with the
/// base world's place, where the value led to an error there). `cancelled` is asked
/// between worlds. With `check_worlds` false the file itself is checked but the runs'
/// worlds are not loaded: a shard task, whose sweep was checked when its folder was
/// prepared, loads only its own runs' worlds, as it runs them.
Sweep load_sweep_file(const std::string& path, const CancelCheck& cancelled = {}, bool check_worlds = true);

/// The metrics of runs.csv, in column order (after run, point, trial, the varied keys and
/// seed, and before status and reason).
const std::vector<std::string>& sweep_metrics();

/// How to run a sweep.
struct SweepOptions {
  std::string out_dir;   ///< required
  int jobs = 0;          ///< worker threads; 0: every core
  bool resume = false;   ///< keep the runs already recorded in out_dir and do the rest
  bool force = false;    ///< start over in an out_dir made by another sweep (its records are removed)
  /// Run only the runs i with i % shards == shard (0-based), for a cluster's job array.
  std::int64_t shard = 0, shards = 1;
  /// Called after each finished run with (runs done, runs to do in this call).
  std::function<void(std::int64_t, std::int64_t)> progress;
  CancelCheck cancelled;  ///< checked between steps; the runs under way stop unrecorded
};

/// What a call to run_sweep did.
struct SweepResult {
  std::int64_t ran = 0;      ///< runs done in this call
  std::int64_t skipped = 0;  ///< runs found recorded already (--resume)
  std::int64_t failed = 0;   ///< runs of this call that failed (recorded with their reason)
  std::int64_t succeeded = 0;  ///< runs over the whole sweep whose expect held
  std::int64_t total = 0;    ///< runs of the sweep
  double wall_seconds = 0;
  bool complete = false;     ///< every run is recorded, so runs.csv and stats.csv were written
  /// One line per record file found that was not a finished run of this sweep (it did not
  /// parse, named another run or sweep, or lacked a field): it was not counted.
  std::vector<std::string> warnings;
};

/// Checks options.out_dir as run_sweep does (refusing another sweep's folder unless
/// `force`, and this sweep's unless `resume`, `force` or a shard), creates it and writes
/// sweep.json: what a cluster's job array needs before its tasks start.
void prepare_sweep(const Sweep& sweep, const SweepOptions& options);

/// Runs what is missing of a sweep into options.out_dir:
/// - `sweep.json`: the sweep, its hashes, the version, timing;
/// - `runs/ID.json`: one record per finished run, written aside and renamed in;
/// - once every run is recorded, `runs.csv` (a row per run) and `stats.csv` (a row per
///   point), byte-identical for the same sweep at any number of jobs or shards.
/// Throws OutputError for an out_dir that cannot be used, Cancelled when stopped.
SweepResult run_sweep(const Sweep& sweep, const SweepOptions& options);

/// Writes runs.csv and stats.csv of out_dir from its records (after the shards of a
/// cluster run have all finished). Throws OutputError naming the missing runs.
SweepResult merge_sweep(const std::string& out_dir);

/// Paired comparisons in a finished sweep folder `dir` (docs/sweeps.md "Paired
/// comparisons"): every run with `key` = a paired with the run of `key` = b that shares its
/// other values and its seed. Returns CSV: per rate (success, collision_free, ..., each
/// expect key) the two rates and McNemar's exact p; per metric the mean of each side and
/// the paired difference b - a with its sd and 95 % Student t interval. OutputError when
/// the folder, the key or a value is not there, or no run has a partner.
std::string compare_sweep(const std::string& dir, const std::string& key, const std::string& a, const std::string& b);

/// The statistics of a finished sweep folder as a table to paste: `format` "md" or
/// "latex"; a row per point with its varied values, n, the success rate with its Wilson
/// interval, and for each of `metrics` (default: time_to_goal, the clearances, path length
/// and effort) mean +- the half-width of its t interval (or, for a rate, rate [low, high]).
std::string sweep_table(const std::string& dir, const std::string& format, const std::vector<std::string>& metrics = {});

/// The 95 % Student t interval of the mean of `values`: mean -+ t(0.975, n - 1) sd / sqrt(n),
/// sd the sample standard deviation (NaN, NaN) for fewer than two values.
std::pair<double, double> mean_interval(const std::vector<double>& values);

/// A 95 % Wilson score interval for k successes in n trials: (low, high); (0, 1) for n = 0.
std::pair<double, double> wilson_interval(std::int64_t k, std::int64_t n);

}  // namespace formation
