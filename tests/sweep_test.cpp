// Sweeps (src/sweep.cpp): the runs a sweep file makes, its errors at the sweep file's
// line, byte-identical tables at any job count, shard split or resume, and the Wilson
// interval against known values.
#include <formation/output_dir.hpp>
#include <formation/sweep.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "stats/describe.hpp"
#include "test_files.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <algorithm>
#include <fstream>

using formation::LoadError;
using formation::Sweep;
using formation::SweepOptions;
using formation::test::read;
using formation::test::TempDir;
using testing::HasSubstr;

namespace fs = std::filesystem;

namespace {

// A 3-second world whose obstacles come from the seed, so trials differ.
const char* kBase =
    "time: {dt: 0.01, duration: 3}\ncontroller: {type: apf}\ngoal: {position: [20, 0], tolerance: 1}\n"
    "robots:\n  - {name: L, position: [0, 0], leader: true}\n  - {name: f, position: [-2, 0]}\n"
    "obstacles:\n  - {generate: random, name: o, count: 3, radius: 0.5, region: {min: [5, -4], max: [15, 4]}}\n"
    "expect: {collision_free: true}\n";

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

struct Files {
  TempDir tmp;
  fs::path sweep;
  explicit Files(const std::string& sweep_text, const std::string& base = kBase) {
    write(tmp.path() / "base.yaml", base);
    sweep = tmp.path() / "s.yaml";
    write(sweep, sweep_text);
  }
  fs::path out(const std::string& name) const { return tmp.path() / name; }
};

const char* kSweep = "base: base.yaml\nvary:\n  controller.beta: [0.5, 2]\n  goal.position: [[20, 0], [20, 3]]\ntrials: 3\n";

std::string tables(const fs::path& dir) { return read(dir / "runs.csv") + "\n--\n" + read(dir / "stats.csv"); }

formation::SweepResult run(const Sweep& s, const fs::path& dir, int jobs, bool resume = false, std::int64_t shard = 0,
                           std::int64_t shards = 1) {
  SweepOptions o;
  o.out_dir = dir.string();
  o.jobs = jobs;
  o.resume = resume;
  o.shard = shard;
  o.shards = shards;
  return formation::run_sweep(s, o);
}

std::string sweep_error(const std::string& sweep_text, const std::string& base = kBase) {
  Files f(sweep_text, base);
  try {
    formation::load_sweep_file(f.sweep.string());
  } catch (const LoadError& e) {
    // The temporary folder's name varies; keep what follows it.
    const std::string w = e.what();
    return w.substr(w.find("s.yaml"));
  }
  return "no error";
}

}  // namespace

TEST(Sweep, RunsAreTheCartesianProductTimesTrialsWithTheirOverrides) {
  Files f(kSweep);
  const Sweep s = formation::load_sweep_file(f.sweep.string());
  EXPECT_EQ(s.points(), 4);
  EXPECT_EQ(s.runs(), 12);
  // The first key varies slowest; trial t runs with seed t.
  const auto o = s.overrides(3 * 3 + 2);
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[0].key, "controller.beta");
  EXPECT_EQ(o[0].value, "2");
  EXPECT_EQ(o[1].key, "goal.position");
  EXPECT_EQ(o[1].value, "[20, 3]");
  EXPECT_EQ(o[2].key, "seed");
  EXPECT_EQ(o[2].value, "2");
}

TEST(Sweep, SameTablesAtAnyJobCountAndAfterResumingOrMergingShards) {
  Files f(kSweep);
  const Sweep s = formation::load_sweep_file(f.sweep.string());
  const auto one = run(s, f.out("j1"), 1);
  EXPECT_TRUE(one.complete);
  EXPECT_EQ(one.ran, 12);
  run(s, f.out("j2"), 2);
  const std::string expected = tables(f.out("j1"));
  EXPECT_EQ(tables(f.out("j2")), expected);
  // Trials differ (other obstacle fields), so the check above compares real numbers: the
  // three trials of each point give three different rows once their indices are cut off,
  // and the four points differ too.
  const std::string runs = read(f.out("j1") / "runs.csv");
  EXPECT_THAT(runs, HasSubstr("\n0,0,0,0.5,\"[20, 0]\",0,ok,"));
  EXPECT_THAT(runs, HasSubstr("\"[20, 3]\""));
  std::vector<std::string> rows;
  {
    std::istringstream in(runs);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), 12u);
  // What follows the status "ok," is the run's metrics.
  auto metrics = [](const std::string& row) { return row.substr(row.find(",ok,") + 4); };
  std::set<std::string> distinct;
  for (const std::string& r : rows) distinct.insert(metrics(r));
  EXPECT_EQ(distinct.size(), 12u) << runs;

  // An interrupted sweep: some records gone; --resume redoes exactly those.
  fs::copy(f.out("j1"), f.out("resumed"), fs::copy_options::recursive);
  fs::remove(f.out("resumed") / "runs.csv");
  fs::remove(f.out("resumed") / "runs" / "00000004.json");
  fs::remove(f.out("resumed") / "runs" / "00000011.json");
  const auto again = run(s, f.out("resumed"), 2, true);
  EXPECT_EQ(again.ran, 2);
  EXPECT_EQ(again.skipped, 10);
  EXPECT_EQ(tables(f.out("resumed")), expected);

  // Three shards, then a merge.
  for (int i = 0; i < 3; ++i) {
    const auto r = run(s, f.out("sharded"), 1, false, i, 3);
    EXPECT_EQ(r.ran, 4);
    EXPECT_EQ(r.complete, i == 2);
  }
  fs::remove(f.out("sharded") / "runs.csv");
  fs::remove(f.out("sharded") / "stats.csv");
  EXPECT_TRUE(formation::merge_sweep(f.out("sharded").string()).complete);
  EXPECT_EQ(tables(f.out("sharded")), expected);
}

TEST(Sweep, MergeNamesTheRunsStillMissing) {
  Files f(kSweep);
  const Sweep s = formation::load_sweep_file(f.sweep.string());
  run(s, f.out("part"), 1, false, 1, 4);
  try {
    formation::merge_sweep(f.out("part").string());
    FAIL() << "merged an unfinished sweep";
  } catch (const formation::OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("9 of 12 runs are not recorded yet (0, 2, 3, 4, 6, 7, 8, 10, 11)"));
  }
}

TEST(Sweep, AFolderOfAnotherSweepOrOfThisOneIsRefusedWithoutForceOrResume) {
  Files f(kSweep);
  const Sweep s = formation::load_sweep_file(f.sweep.string());
  run(s, f.out("d"), 1);
  EXPECT_THROW(run(s, f.out("d"), 1), formation::OutputError);  // this sweep: needs --resume or --force
  EXPECT_EQ(run(s, f.out("d"), 1, true).ran, 0);
  write(f.sweep, std::string(kSweep) + "# another sweep file\n");
  const Sweep other = formation::load_sweep_file(f.sweep.string());
  try {
    run(other, f.out("d"), 1, true);
    FAIL() << "resumed another sweep's folder";
  } catch (const formation::OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("another sweep file or base world; pass --force"));
  }
  SweepOptions o;
  o.out_dir = f.out("d").string();
  o.force = true;
  EXPECT_EQ(formation::run_sweep(other, o).ran, 12);
  fs::create_directories(f.out("plain"));
  write(f.out("plain") / "notes.txt", "mine");
  EXPECT_THROW(run(s, f.out("plain"), 1), formation::OutputError);
  EXPECT_EQ(read(f.out("plain") / "notes.txt"), "mine");
}

TEST(Sweep, ErrorsPointAtTheSweepFile) {
  EXPECT_EQ(sweep_error("base: base.yaml\nvary:\n  controller.beta: [1, abc]\n"),
            "s.yaml:3:24: error: controller.beta must be a number, got 'abc' (vary.controller.beta)");
  EXPECT_THAT(sweep_error("base: base.yaml\nvary:\n  controller.betta: [1]\n"),
              HasSubstr("s.yaml:3:22: error: unknown key 'betta' in controller"));
  EXPECT_THAT(sweep_error("base: base.yaml\nvary:\n  robots.f.radius: [0.5, 3]\n"),
              HasSubstr("s.yaml:1:1: error: the world made with robots.f.radius=3 is bad: "));
  EXPECT_THAT(sweep_error("base: nowhere.yaml\nvary: {controller.beta: [1]}\n"),
              HasSubstr("s.yaml:1:7: error: cannot read the base world"));
  EXPECT_THAT(sweep_error("base: base.yaml\nvary: {controller.beta: []}\n"), HasSubstr("s.yaml:2:25: error: vary.controller.beta must be a non-empty list"));
  EXPECT_THAT(sweep_error("base: base.yaml\ntrials: 0\n"), HasSubstr("s.yaml:2:9: error: trials must be from 1"));
  EXPECT_THAT(sweep_error("base: base.yaml\nkeep: [frames]\n"), HasSubstr("s.yaml:2:8: error: keep takes summary and trajectory"));
  EXPECT_THAT(sweep_error("base: base.yaml\nvarry: {}\n"), HasSubstr("s.yaml:2:1: error: unknown key 'varry' in the sweep"));
  EXPECT_THAT(sweep_error("vary: {controller.beta: [1]}\n"), HasSubstr("s.yaml:1:1: error: the sweep needs 'base:"));
}

TEST(Sweep, WilsonIntervalMatchesKnownValues) {
  // Known values (z = 1.96): 0 of 10 -> [0, 0.2775]; 5 of 10 -> [0.2366, 0.7634]; 10 of 10 -> [0.7225, 1].
  auto [a, b] = formation::wilson_interval(0, 10);
  EXPECT_NEAR(a, 0.0, 1e-12);
  EXPECT_NEAR(b, 0.27754, 1e-4);
  std::tie(a, b) = formation::wilson_interval(5, 10);
  EXPECT_NEAR(a, 0.23659, 1e-4);
  EXPECT_NEAR(b, 0.76341, 1e-4);
  std::tie(a, b) = formation::wilson_interval(10, 10);
  EXPECT_NEAR(a, 0.72246, 1e-4);
  EXPECT_NEAR(b, 1.0, 1e-12);
}

TEST(Sweep, LatinHypercubePutsOneSampleInEveryStratumOfEveryKey) {
  Files f("base: base.yaml\nvary: {controller.beta: [1, 2]}\n"
          "sample: {method: latin_hypercube, n: 50, seed: 3, ranges: {controller.rho0: [1, 4], controller.alpha: [0.01, 0.05]}}\n");
  const Sweep s = formation::load_sweep_file(f.sweep.string());
  EXPECT_EQ(s.points(), 100);  // 2 values of beta x 50 samples
  EXPECT_EQ(s.columns(), (std::vector<std::string>{"controller.beta", "controller.rho0", "controller.alpha"}));
  const double lo[] = {1, 0.01}, hi[] = {4, 0.05};
  for (int d = 0; d < 2; ++d) {
    std::vector<int> hits(50, 0);
    for (std::int64_t p = 0; p < 50; ++p) {
      const double v = std::stod(s.values(p)[1 + d]);
      ASSERT_GE(v, lo[d]);
      ASSERT_LT(v, hi[d]);
      ++hits[static_cast<std::size_t>((v - lo[d]) / (hi[d] - lo[d]) * 50)];
    }
    EXPECT_EQ(hits, std::vector<int>(50, 1)) << "key " << d;
  }
  // The second value of beta reuses the same rows; another seed draws other ones.
  EXPECT_EQ(s.values(7)[1], s.values(57)[1]);
  write(f.sweep, "base: base.yaml\nsample: {n: 50, seed: 4, ranges: {controller.rho0: [1, 4]}}\n");
  EXPECT_NE(formation::load_sweep_file(f.sweep.string()).values(7)[0], s.values(7)[1]);
  // Independent uniform draws do not stratify: some stratum of 50 is hit twice.
  write(f.sweep, "base: base.yaml\nsample: {method: uniform, n: 50, ranges: {controller.rho0: [1, 4]}}\n");
  const Sweep u = formation::load_sweep_file(f.sweep.string());
  std::vector<int> hits(50, 0);
  for (std::int64_t p = 0; p < 50; ++p) ++hits[static_cast<std::size_t>((std::stod(u.values(p)[0]) - 1) / 3 * 50)];
  EXPECT_GT(*std::max_element(hits.begin(), hits.end()), 1);
}

TEST(Sweep, SampleErrorsPointAtTheSweepFile) {
  EXPECT_THAT(sweep_error("base: base.yaml\nsample: {n: 4, ranges: {controller.rho0: [3, 1]}}\n"),
              HasSubstr("s.yaml:2:42: error: sample.ranges.controller.rho0 must be [LO, HI] with LO <= HI"));
  EXPECT_THAT(sweep_error("base: base.yaml\nsample: {method: sobol, n: 4, ranges: {controller.rho0: [1, 3]}}\n"),
              HasSubstr("s.yaml:2:18: error: sample.method is latin_hypercube or uniform, not 'sobol'"));
  EXPECT_THAT(sweep_error("base: base.yaml\nsample: {ranges: {controller.rho0: [1, 3]}}\n"), HasSubstr("sample needs 'n'"));
  // A sampled value the world refuses is reported at its range.
  EXPECT_THAT(sweep_error("base: base.yaml\nsample: {n: 4, ranges: {controller.rho0: [-3, -1]}}\n"),
              HasSubstr("s.yaml:2:42: error: controller.rho0 must be > 0"));
}

// ---- the statistics of stats.csv (src/stats/describe.cpp), against independent values --

// Student's t quantiles from printed tables (to the digits given), the t interval and the
// standard deviation by hand on a small sample, the range quantiles by type 7, Wilson
// against its closed form written out here, and McNemar against the binomial sum in
// exact integers. The controls: a z quantile (1.96) in place of t, or n in place of n - 1
// in the standard deviation, would miss each check by far more than its tolerance.
TEST(SweepStats, EachFigureAgainstAnIndependentComputation) {
  namespace st = formation::detail::stats;
  EXPECT_NEAR(st::t975(1), 12.706204736, 1e-8);
  EXPECT_NEAR(st::t975(4), 2.776445105, 1e-8);
  EXPECT_NEAR(st::t975(9), 2.262157163, 1e-8);
  EXPECT_NEAR(st::t975(29), 2.045229642, 1e-8);
  EXPECT_GT(st::t975(9) - 1.959963985, 0.3);
  const std::vector<double> v = {4, 8, 6, 5, 7};  // mean 6, squares about it 10, sd sqrt(10 / 4)
  const st::Description d = st::describe(v, 3);
  EXPECT_EQ(d.n, 5u);
  EXPECT_DOUBLE_EQ(d.mean, 6);
  EXPECT_NEAR(d.sd, std::sqrt(2.5), 1e-15);
  EXPECT_GT(std::abs(d.sd - std::sqrt(2.0)), 0.1);  // dividing by n would be this far off
  const double half = 2.776445105 * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_NEAR(d.mean_low, 6 - half, 1e-8);
  EXPECT_NEAR(d.mean_high, 6 + half, 1e-8);
  EXPECT_DOUBLE_EQ(d.median, 6);
  EXPECT_DOUBLE_EQ(d.range_low, 4 + 0.025 * 4 * 1);  // type 7: h = 0.025 (n - 1) = 0.1 between 4 and 5
  EXPECT_DOUBLE_EQ(d.range_high, 7 + 0.9 * 1);       // h = 3.9: between 7 and 8
  // The bootstrap's interval holds the median and lies within the values.
  EXPECT_LE(d.median_low, d.median);
  EXPECT_GE(d.median_high, d.median);
  EXPECT_GE(d.median_low, 4);
  EXPECT_LE(d.median_high, 8);
  // One value: no sd and no interval; none: nothing.
  const st::Description one = st::describe({2.5}, 0);
  EXPECT_DOUBLE_EQ(one.mean, 2.5);
  EXPECT_TRUE(std::isnan(one.sd) && std::isnan(one.mean_low));
  EXPECT_TRUE(std::isnan(st::describe({}, 0).mean));
  // Wilson: (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n).
  for (const auto& [k, n] : std::vector<std::pair<int, int>>{{0, 10}, {3, 10}, {7, 20}, {20, 20}, {1, 3}}) {
    const double z = 1.959963984540054, p = static_cast<double>(k) / n;
    const double c = (p + z * z / (2.0 * n)) / (1 + z * z / n);
    const double h = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z * z / n);
    const auto [lo, hi] = st::wilson(k, n);
    EXPECT_NEAR(lo, std::max(0.0, c - h), 1e-15) << k << "/" << n;
    EXPECT_NEAR(hi, std::min(1.0, c + h), 1e-15) << k << "/" << n;
  }
  // McNemar: 2 sum_{k <= min(b, c)} C(b + c, k) / 2^(b + c), the binomial coefficients exact.
  for (const auto& [b, c] : std::vector<std::pair<int, int>>{{0, 8}, {3, 9}, {10, 10}, {1, 20}, {12, 30}}) {
    const int n = b + c;
    unsigned long long coef = 1, sum = 0;  // C(n, k) for k = 0, 1, ... (n <= 42: fits)
    for (int k = 0; k <= std::min(b, c); ++k) {
      sum += coef;
      coef = coef * static_cast<unsigned long long>(n - k) / static_cast<unsigned long long>(k + 1);
    }
    const double want = std::min(1.0, 2 * static_cast<double>(sum) / std::pow(2.0, n));
    EXPECT_NEAR(st::mcnemar_exact(b, c), want, 1e-12 * want) << b << ", " << c;
  }
  EXPECT_DOUBLE_EQ(st::mcnemar_exact(0, 8), 2.0 / 256);
  EXPECT_DOUBLE_EQ(st::mcnemar_exact(0, 0), 1.0);
}

// The bootstrap draws from its documented seed alone: the same values and group give the
// same interval, bit for bit, in any order; another group draws other resamples (the
// control: a bootstrap that ignored its seed would give the same interval there too).
TEST(SweepStats, TheBootstrapIsDeterministicAndKeyedByItsGroup) {
  namespace st = formation::detail::stats;
  std::vector<double> v;
  for (int k = 0; k < 40; ++k) v.push_back(std::sin(k * 1.7) * 10 + k * 0.1);
  const st::Description a = st::describe(v, 7);
  std::reverse(v.begin(), v.end());
  const st::Description b = st::describe(v, 7);
  EXPECT_EQ(a.median_low, b.median_low);
  EXPECT_EQ(a.median_high, b.median_high);
  EXPECT_LT(a.median_low, a.median);
  EXPECT_GT(a.median_high, a.median);
  std::sort(v.begin(), v.end());
  const std::vector<double> m7 = st::bootstrap_medians(v, 7), again = st::bootstrap_medians(v, 7), m8 = st::bootstrap_medians(v, 8);
  ASSERT_EQ(m7.size(), 10000u);
  EXPECT_EQ(m7, again);
  EXPECT_NE(m7, m8);
  // Each resample's median is a median of values drawn from the sample: within its range.
  for (double m : m7) ASSERT_TRUE(m >= v.front() && m <= v.back());
}
