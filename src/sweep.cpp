// Sweeps: the sweep file, its runs as overrides of one base world, the pool that runs
// them, the per-run records, and runs.csv / stats.csv made from the records alone.
#include <formation/output_dir.hpp>
#include <formation/run.hpp>
#include <formation/sweep.hpp>
#include <formation/version.hpp>

#include "output.hpp"
#include "random.hpp"

#include "parallel.hpp"
#include "stats/describe.hpp"
#include "world_spec.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace formation {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

// A file a sweep reads (the sweep file, its base world, sweep.json, a record), through the
// world loader's reader: bounded, and stopped by `cancelled` while a FIFO blocks it.
std::string read_all(const std::string& path, const std::string& what, const CancelCheck& cancelled = {},
                     std::size_t limit = kMaxWorldFileBytes) {
  return detail::read_file(path, what, cancelled, limit);
}

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string number_text(double v) {
  std::string s;
  detail::append_number(s, v);
  return s;
}

// A YAML value as one line of flow text: `2`, `[60, 25]`, `{shape: wedge}`.
std::string flow(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

[[noreturn]] void fail_at(const std::string& file, const YAML::Node& n, const std::string& msg) {
  const YAML::Mark m = n.Mark();
  throw LoadError(file, std::max(m.line, 0) + 1, std::max(m.column, 0) + 1, msg);
}

// Where in the sweep file each run's values stand, to point errors there.
struct SweepMarks {
  std::vector<std::vector<YAML::Mark>> values;  // per key, per value
  std::vector<YAML::Mark> samples;  // per sampled key, its range
  std::vector<YAML::Mark> vary_keys, sample_keys;  // each key itself
  YAML::Mark trials, base;
};

// A dotted key with every list entry named by its index in `base` (robots.leader.mass
// -> robots.0.mass), so that two spellings of one place compare equal. A name the base
// does not hold stays as written (the run's own load reports it).
std::string canonical_key(const YAML::Node& base, const std::string& key) {
  std::string out;
  YAML::Node node = base;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    std::string name = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    YAML::Node next;
    if (node && node.IsSequence()) {
      const bool numeric = !name.empty() && name.find_first_not_of("0123456789") == std::string::npos;
      for (std::size_t e = 0; e < node.size(); ++e) {
        const YAML::Node entry = node[e];
        const bool hit = numeric ? std::to_string(e) == name
                                 : entry.IsMap() && entry["name"] && entry["name"].IsScalar() &&
                                       entry["name"].Scalar() == name;
        if (hit) {
          name = std::to_string(e);
          next.reset(entry);
          break;
        }
      }
    } else if (node && node.IsMap()) {
      const YAML::Node& map = node;  // a const lookup adds no key
      if (map[name]) next.reset(map[name]);
    }
    out += (out.empty() ? "" : ".") + name;
    if (dot == std::string::npos) return out;
    node.reset(next);
    start = dot + 1;
  }
}

// sample: {method: latin_hypercube | uniform, n: N, ranges: {KEY: [LO, HI], ...}, seed: S}.
// Latin hypercube: each key's range cut into N equal strata, one value drawn in each,
// the strata of each key shuffled (Fisher-Yates); uniform: N independent draws. Every
// draw is keyed on (seed, key index, sample, salt), so the rows are a function of the
// sweep file alone.
void parse_sample(const std::string& path, const YAML::Node& v, Sweep& s, SweepMarks& marks) {
  if (!v.IsMap()) fail_at(path, v, "sample must be a mapping: {method: latin_hypercube, n: 100, ranges: {KEY: [LO, HI]}}");
  std::string method = "latin_hypercube";
  long long n = 0, seed = 0;
  YAML::Node ranges;
  for (const auto& kv : v) {
    const std::string k = kv.first.Scalar();
    const YAML::Node& x = kv.second;
    auto whole = [&](const char* what) {
      try {
        return x.as<long long>();
      } catch (const YAML::Exception&) {
        fail_at(path, x, std::string("sample.") + what + " must be a whole number, got '" + flow(x) + "'");
      }
    };
    if (k == "method") {
      method = x.IsScalar() ? x.Scalar() : flow(x);
      if (method != "latin_hypercube" && method != "uniform")
        fail_at(path, x, "sample.method is latin_hypercube or uniform, not '" + method + "'");
    } else if (k == "n") {
      n = whole("n");
      if (n < 1 || n > 1000000) fail_at(path, x, "sample.n must be from 1 to 1000000, got " + std::to_string(n));
    } else if (k == "seed") {
      seed = whole("seed");
      if (seed < 0) fail_at(path, x, "sample.seed must be >= 0, got " + std::to_string(seed));
    } else if (k == "ranges") {
      if (!x.IsMap() || x.size() == 0) fail_at(path, x, "sample.ranges must map each dotted key to [LO, HI]");
      ranges = x;
    } else {
      fail_at(path, kv.first, "unknown key '" + k + "' in sample (allowed: method, n, ranges, seed)");
    }
  }
  if (n == 0) fail_at(path, v, "sample needs 'n', the number of samples");
  if (!ranges) fail_at(path, v, "sample needs 'ranges: {KEY: [LO, HI]}'");
  std::vector<std::pair<double, double>> lims;
  for (const auto& kv : ranges) {
    const YAML::Node& r = kv.second;
    double lo = 0, hi = 0;
    bool ok = r.IsSequence() && r.size() == 2;
    if (ok) {
      try {
        lo = r[0].as<double>();
        hi = r[1].as<double>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok || !std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi))
      fail_at(path, r, "sample.ranges." + kv.first.Scalar() + " must be [LO, HI] with LO <= HI, got " + flow(r));
    // A draw is LO + u (HI - LO): a range wider than a double holds would draw inf.
    if (!std::isfinite(hi - lo))
      fail_at(path, r, "sample.ranges." + kv.first.Scalar() + " is wider than a double can hold (HI - LO overflows), got " +
                           flow(r));
    s.sample_keys.push_back(kv.first.Scalar());
    marks.sample_keys.push_back(kv.first.Mark());
    marks.samples.push_back(r.Mark());
    lims.emplace_back(lo, hi);
  }
  const auto N = static_cast<std::size_t>(n);
  s.samples.assign(N, std::vector<std::string>(lims.size()));
  for (std::size_t d = 0; d < lims.size(); ++d) {
    auto u = [&](std::uint64_t i, std::uint64_t salt) {
      return detail::keyed_uniform(static_cast<std::uint64_t>(seed), detail::Stream::Generators, 0, d, i, salt + 1);
    };
    std::vector<std::size_t> stratum(N);
    for (std::size_t i = 0; i < N; ++i) stratum[i] = i;
    if (method == "latin_hypercube")
      for (std::size_t i = N; i-- > 1;) std::swap(stratum[i], stratum[static_cast<std::size_t>(u(i, 1) * (i + 1))]);
    const auto [lo, hi] = lims[d];
    for (std::size_t i = 0; i < N; ++i) {
      const double f = method == "latin_hypercube" ? (static_cast<double>(stratum[i]) + u(i, 2)) / static_cast<double>(N)
                                                   : u(i, 2);
      s.samples[i][d] = number_text(lo + (hi - lo) * f);
    }
  }
}

// The metrics of one run, in sweep_metrics() order (null where there is none).
std::vector<std::optional<double>> metrics_of(const World& w, const Summary& s) {
  auto b = [](bool v) { return std::optional<double>(v ? 1.0 : 0.0); };
  auto i = [](std::int64_t v) { return std::optional<double>(static_cast<double>(v)); };
  const std::optional<FormationSummary>& f = s.formation;
  const std::optional<SafetySummary>& k = s.safety;
  const std::optional<double> none;
  return {b(s.expect_passed),
          b(s.reached_goal),
          s.time_to_goal,
          s.final_goal_distance,
          b(s.contacts_robot_robot + s.contacts_robot_obstacle == 0),
          i(s.contacts_robot_robot),
          i(s.contacts_robot_obstacle),
          s.min_clearance_robot_robot,
          s.min_clearance_robot_obstacle,
          s.path_length_total,
          s.control_effort,
          f ? f->formed_at : none,
          f ? std::optional<double>(f->shape_error_final) : none,
          f ? std::optional<double>(f->shape_error_mean) : none,
          f ? std::optional<double>(f->tracking_error_final) : none,
          b(s.stall.has_value()),
          s.network.lambda2_min,
          i(s.steps),
          // Since the statistics issue: the rest of summary.json's numbers.
          i(s.contacts_robot_robot + s.contacts_robot_obstacle),
          f && w.formation ? b(f->shape_error_final <= w.formation->formed_tolerance) : none,
          f ? f->shape_error_max_after_formed : none,
          f ? i(static_cast<std::int64_t>(f->reformed.size())) : none,
          s.max_follower_distance,
          s.stall ? i(s.stall->stalls) : i(0),
          s.stall ? i(s.stall->escapes) : i(0),
          i(s.network.components_max),
          s.network.longest_disconnected,
          s.network.first_disconnected_at,
          b(s.network.connected_at_end),
          k ? i(k->interventions) : none,
          k ? i(k->infeasible) : none,
          k ? i(k->over_max_accel) : none,
          k ? std::optional<double>(k->max_correction) : none,
          k ? k->min_barrier : none,
          b(s.at_goal_at_end)};
}

// The expect keys a world states, in the block's order (expect_keys_order() has them all).
std::vector<std::string> expect_keys(const Expect& x) {
  std::vector<std::string> out;
  auto add = [&](bool set, const char* key) {
    if (set) out.push_back(key);
  };
  add(x.collision_free.has_value(), "collision_free");
  add(x.reach_goal_within.has_value(), "reach_goal_within");
  add(x.touch_goal_within.has_value(), "touch_goal_within");
  add(x.formed_within.has_value(), "formed_within");
  add(x.shape_error_below.has_value(), "shape_error_below");
  add(x.stalled.has_value(), "stalled");
  add(x.recovered_within.has_value(), "recovered_within");
  add(x.connected.has_value(), "connected");
  add(x.leader_after.has_value(), "leader_after");
  add(x.connected_at_end.has_value(), "connected_at_end");
  add(x.formed_at_end.has_value(), "formed_at_end");
  add(x.formed_after.has_value(), "formed_after");
  add(x.goal_distance_below.has_value(), "goal_distance_below");
  add(x.follower_distance_below.has_value(), "follower_distance_below");
  add(x.contacts_at_most.has_value(), "contacts_at_most");
  add(x.safety_infeasible_below.has_value(), "safety_infeasible_below");
  return out;
}

// The metrics that are rates (1 or 0 per run): stats.csv gives each a Wilson interval.
const std::vector<std::string> kRates = {"collision_free", "reached_goal", "at_goal_at_end", "formed_at_end", "stalled",
                                         "connected_at_end"};
bool is_rate(const std::string& m) {
  return m == "expect_passed" || std::find(kRates.begin(), kRates.end(), m) != kRates.end();
}

// Every expect key, in the block's order.
const std::vector<std::string>& expect_keys_order() {
  static const std::vector<std::string> all = [] {
    Expect x;
    x.collision_free = x.stalled = x.connected = x.connected_at_end = x.formed_at_end = true;
    x.reach_goal_within = x.touch_goal_within = x.formed_within = x.shape_error_below = x.recovered_within = x.formed_after =
        x.goal_distance_below = x.follower_distance_below = 1.0;
    x.leader_after = "";
    x.contacts_at_most = x.safety_infeasible_below = 1;
    return expect_keys(x);
  }();
  return all;
}

struct Layout {
  std::vector<std::string> keys;
  std::int64_t runs = 0, trials = 1;
  std::string identity;  // the sweep file's and the base world's hashes: which sweep a record is of
};

std::string identity_of(const Sweep& s) { return s.sweep_hash + ":" + s.base_hash; }
Layout layout_of(const Sweep& s) { return Layout{s.columns(), s.runs(), s.trials, identity_of(s)}; }

// What sweep.json's layout_hash covers: everything a merge trusts it for.
std::string layout_hash(const Layout& l) {
  std::string text = std::to_string(l.runs) + "|" + std::to_string(l.trials) + "|" + l.identity;
  for (const std::string& k : l.keys) text += "|" + k;
  return fnv1a_hex(text);
}

// sweep.json's layout, refused (OutputError) unless it is whole and as the sweep wrote it:
// an edited count would make a merge allocate for 1e15 runs or write empty tables.
Layout layout_of(const json& meta, const std::string& where) {
  Layout l;
  try {
    for (const auto& k : meta.at("columns")) l.keys.push_back(k.get<std::string>());
    l.runs = meta.at("runs").get<std::int64_t>();
    l.trials = meta.at("trials").get<std::int64_t>();
    l.identity = meta.at("sweep_hash").get<std::string>() + ":" + meta.at("base_hash").get<std::string>();
    if (!meta.at("runs").is_number_integer() || !meta.at("trials").is_number_integer())
      throw std::invalid_argument("runs and trials must be whole numbers");
    if (meta.at("layout_hash").get<std::string>() != layout_hash(l))
      throw std::invalid_argument("its runs, trials, columns or hashes were edited (layout_hash does not match)");
  } catch (const std::exception& e) {
    throw OutputError(where + ": not a sweep.json this version wrote, or changed since: " + e.what());
  }
  if (l.trials < 1 || l.runs < l.trials || l.runs > 10000000 || l.runs % l.trials != 0)
    throw OutputError(where + ": runs " + std::to_string(l.runs) + " and trials " + std::to_string(l.trials) +
                      " are not a sweep's");
  return l;
}

fs::path record_path(const fs::path& dir, std::int64_t id) {
  char name[32];
  std::snprintf(name, sizeof name, "%08lld.json", static_cast<long long>(id));
  return dir / "runs" / name;
}

// Why `r`, read from the record file of run `id`, is not a finished run of the sweep `l`
// as write_tables reads it; empty if it is.
std::string record_problem(const json& r, std::int64_t id, const Layout& l) {
  try {
    if (r.at("sweep").get<std::string>() != l.identity) return "it is a record of another sweep";
    if (r.at("run").get<std::int64_t>() != id) return "it says it is run " + r.at("run").dump();
    if (id >= l.runs) return "the sweep has " + std::to_string(l.runs) + " runs";
    if (r.at("point").get<std::int64_t>() != id / l.trials || r.at("trial").get<std::int64_t>() != id % l.trials)
      return "its point and trial are not run " + std::to_string(id) + "'s";
    const json& v = r.at("values");
    if (!v.is_array() || v.size() != l.keys.size()) return "it has other columns than the sweep";
    for (const auto& x : v) x.get<std::string>();
    r.at("seed").get<std::int64_t>();
    r.at("reason").get<std::string>();
    const std::string status = r.at("status").get<std::string>();
    const json& m = r.at("metrics");
    if (!m.is_object()) return "its metrics are not a mapping";
    if (status == "ok") {
      for (const std::string& name : sweep_metrics())
        if (!m.contains(name) || !(m.at(name).is_null() || m.at(name).is_number())) return "it lacks the metric " + name;
      for (const char* list : {"expect", "expect_failed"}) {
        const json& e = r.at(list);
        if (!e.is_array()) return std::string("its ") + list + " is not a list";
        for (const auto& x : e) x.get<std::string>();
      }
    } else if (status != "failed") {
      return "its status is '" + status + "'";
    }
  } catch (const std::exception& e) {
    return std::string("it is not a whole record (") + e.what() + ")";
  }
  return {};
}

// Reads every record of out_dir that is a finished run of the sweep `l` (by run id, in
// order). A record that does not parse, names another run or another sweep, or lacks a
// field is left out, so a resume redoes its run and a merge names it missing; each one
// adds a line to `warnings` naming its file.
std::map<std::int64_t, json> read_records(const fs::path& dir, const Layout& l, std::vector<std::string>& warnings) {
  std::map<std::int64_t, json> out;
  std::error_code ec;
  if (!fs::is_directory(dir / "runs", ec)) return out;
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    const std::string name = e.path().filename().string();
    if (name.size() != 13 || name.substr(8) != ".json") continue;  // temporaries start with '.'
    if (name.find_first_not_of("0123456789") != 8) continue;      // not a record's name
    const std::int64_t id = std::stoll(name.substr(0, 8));
    std::string problem;
    json r;
    try {
      r = json::parse(read_all(e.path().string(), "run record", {}, std::size_t{1} << 20));
      problem = record_problem(r, id, l);
    } catch (const std::exception& x) {
      problem = std::string("it does not parse (") + x.what() + ")";
    }
    if (problem.empty()) out.emplace(id, std::move(r));
    else warnings.push_back(e.path().string() + ": not a finished run of this sweep, so it is not counted (its run is done again): " + problem);
  }
  return out;
}

// runs.csv and stats.csv from the records: only they count, so a resumed or merged sweep
// writes the same bytes as one that ran at once.
void write_tables(const fs::path& dir, const Layout& l, const std::map<std::int64_t, json>& records) {
  const std::vector<std::string>& metrics = sweep_metrics();
  std::string runs = "run,point,trial";
  for (const std::string& k : l.keys) runs += "," + detail::csv_field(k);
  runs += ",seed,status";
  for (const std::string& m : metrics) runs += "," + m;
  runs += ",expect_failed,reason\n";
  auto cell = [](const json& v) { return v.is_null() ? std::string() : number_text(v.get<double>()); };
  for (const auto& [id, r] : records) {
    runs += std::to_string(id) + "," + std::to_string(r.at("point").get<std::int64_t>()) + "," +
            std::to_string(r.at("trial").get<std::int64_t>());
    for (const auto& v : r.at("values")) runs += "," + detail::csv_field(v.get<std::string>());
    runs += "," + std::to_string(r.at("seed").get<std::int64_t>()) + "," + r.at("status").get<std::string>();
    const json& m = r.at("metrics");
    for (const std::string& name : metrics) runs += "," + (m.contains(name) ? cell(m.at(name)) : std::string());
    std::string failed;
    if (r.contains("expect_failed"))
      for (const auto& k : r.at("expect_failed")) failed += (failed.empty() ? "" : " ") + k.get<std::string>();
    runs += "," + detail::csv_field(failed) + "," + detail::csv_field(r.at("reason").get<std::string>()) + "\n";
  }

  // The expect keys of any run, in the block's order: a rate each.
  std::set<std::string> stated;
  for (const auto& [id, r] : records)
    if (r.contains("expect"))
      for (const auto& k : r.at("expect")) stated.insert(k.get<std::string>());
  std::vector<std::string> expects;
  for (const std::string& k : expect_keys_order())
    if (stated.count(k)) expects.push_back(k);
  std::vector<std::string> described;
  for (const std::string& m : metrics)
    if (!is_rate(m)) described.push_back(m);

  std::string stats = "point";
  for (const std::string& k : l.keys) stats += "," + detail::csv_field(k);
  stats += ",runs,failed,successes,success_rate,success_low,success_high";
  auto rate_columns = [&](const std::string& name) {
    for (const char* part : {"_n", "_count", "_rate", "_low", "_high"}) stats += "," + name + part;
  };
  for (const std::string& r : kRates) rate_columns(r);
  for (const std::string& k : expects) rate_columns("expect_" + k);
  for (const std::string& m : described)
    for (const char* part : {"_n", "_mean", "_sd", "_median", "_mean_low", "_mean_high", "_median_low", "_median_high",
                             "_range_low", "_range_high"})
      stats += "," + m + part;
  stats += "\n";
  auto rate = [&](std::int64_t k, std::int64_t n) {
    const auto [lo, hi] = detail::stats::wilson(k, n);
    stats += "," + std::to_string(n) + "," + std::to_string(k) + "," +
             (n > 0 ? number_text(static_cast<double>(k) / static_cast<double>(n)) : std::string()) + "," +
             number_text(lo) + "," + number_text(hi);
  };
  auto num = [](double v) { return std::isfinite(v) ? number_text(v) : std::string(); };
  // Per point, what its finished runs measured.
  struct Point {
    std::int64_t n = 0, failed = 0, ok = 0;
    std::map<std::string, std::vector<double>> values;
    std::map<std::string, std::pair<std::int64_t, std::int64_t>> held;  // expect key: (passed, stated)
    std::vector<std::string> varied;
  };
  const std::int64_t points = l.trials > 0 ? l.runs / l.trials : 0;
  std::vector<Point> at(static_cast<std::size_t>(points));
  for (std::int64_t p = 0; p < points; ++p) {
    Point& pt = at[static_cast<std::size_t>(p)];
    for (std::int64_t t = 0; t < l.trials; ++t) {
      const auto it = records.find(p * l.trials + t);
      if (it == records.end()) continue;
      const json& r = it->second;
      if (pt.varied.empty())
        for (const auto& v : r.at("values")) pt.varied.push_back(v.get<std::string>());
      ++pt.n;
      if (r.at("status") != "ok") {
        ++pt.failed;
        continue;
      }
      const json& m = r.at("metrics");
      if (m.at("expect_passed").get<double>() != 0) ++pt.ok;
      for (const std::string& name : metrics)
        if (!m.at(name).is_null()) pt.values[name].push_back(m.at(name).get<double>());
      std::set<std::string> failed_keys;
      for (const auto& k : r.at("expect_failed")) failed_keys.insert(k.get<std::string>());
      for (const auto& k : r.at("expect")) {
        auto& [pass, of] = pt.held[k.get<std::string>()];
        ++of;
        pass += failed_keys.count(k.get<std::string>()) ? 0 : 1;
      }
    }
  }
  // The descriptions, (point, metric) each on its own draws, over the cores: the
  // bootstrap is most of a table's time, and each result depends on its values alone.
  const std::size_t dn = described.size();
  std::vector<detail::stats::Description> desc(static_cast<std::size_t>(points) * dn);
  static const std::vector<double> kNone;
  detail::parallel_for(desc.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const auto& values = at[k / dn].values;  // read only here: the threads share it
      const auto it = values.find(described[k % dn]);
      desc[k] = detail::stats::describe(it == values.end() ? kNone : it->second, k);
    }
  });
  for (std::int64_t p = 0; p < points; ++p) {
    Point& pt = at[static_cast<std::size_t>(p)];
    stats += std::to_string(p);
    for (const std::string& v : pt.varied) stats += "," + detail::csv_field(v);
    stats += "," + std::to_string(pt.n) + "," + std::to_string(pt.failed) + "," + std::to_string(pt.ok) + ",";
    stats += pt.n > 0 ? number_text(static_cast<double>(pt.ok) / static_cast<double>(pt.n)) : std::string();
    const auto [lo, hi] = detail::stats::wilson(pt.ok, pt.n);
    stats += "," + number_text(lo) + "," + number_text(hi);
    for (const std::string& r : kRates) {
      std::int64_t k = 0;
      for (double x : pt.values[r]) k += x != 0;
      rate(k, static_cast<std::int64_t>(pt.values[r].size()));
    }
    for (const std::string& k : expects) rate(pt.held[k].first, pt.held[k].second);
    for (std::size_t mi = 0; mi < dn; ++mi) {
      const detail::stats::Description& d = desc[static_cast<std::size_t>(p) * dn + mi];
      stats += "," + std::to_string(d.n);
      for (double x : {d.mean, d.sd, d.median, d.mean_low, d.mean_high, d.median_low, d.median_high, d.range_low,
                       d.range_high})
        stats += "," + num(x);
    }
    stats += "\n";
  }
  write_file_atomically(dir / "runs.csv", runs);
  write_file_atomically(dir / "stats.csv", stats);
}

ordered_json sweep_meta(const Sweep& s) {
  ordered_json j;
  j["version"] = version();
  j["sweep_file"] = s.file;
  j["sweep_hash"] = s.sweep_hash;
  j["base"] = s.base;
  j["base_hash"] = s.base_hash;
  ordered_json vary = ordered_json::array();
  for (const auto& [k, vs] : s.vary) vary.push_back({{"key", k}, {"values", vs}});
  j["vary"] = vary;
  if (!s.sample_keys.empty()) j["sample"] = {{"keys", s.sample_keys}, {"rows", s.samples}};
  j["columns"] = s.columns();
  j["trials"] = s.trials;
  j["seeded"] = s.seeded;
  j["points"] = s.points();
  j["runs"] = s.runs();
  j["layout_hash"] = layout_hash(layout_of(s));
  return j;
}

}  // namespace

std::int64_t Sweep::points() const {
  std::int64_t p = samples.empty() ? 1 : static_cast<std::int64_t>(samples.size());
  for (const auto& kv : vary) p *= static_cast<std::int64_t>(kv.second.size());
  return p;
}

std::vector<std::string> Sweep::columns() const {
  std::vector<std::string> out;
  for (const auto& kv : vary) out.push_back(kv.first);
  out.insert(out.end(), sample_keys.begin(), sample_keys.end());
  return out;
}

std::vector<std::string> Sweep::values(std::int64_t id) const {
  std::int64_t point = id / trials;
  std::vector<std::string> out(vary.size());
  std::int64_t row = 0;
  if (!samples.empty()) {
    row = point % static_cast<std::int64_t>(samples.size());
    point /= static_cast<std::int64_t>(samples.size());
  }
  for (std::size_t k = vary.size(); k-- > 0;) {
    const auto n = static_cast<std::int64_t>(vary[k].second.size());
    out[k] = vary[k].second[static_cast<std::size_t>(point % n)];
    point /= n;
  }
  if (!samples.empty()) out.insert(out.end(), samples[row].begin(), samples[row].end());
  return out;
}

std::vector<Override> Sweep::overrides(std::int64_t id) const {
  std::vector<Override> out;
  const std::vector<std::string> v = values(id);
  const std::vector<std::string> keys = columns();
  for (std::size_t k = 0; k < keys.size(); ++k) out.push_back(Override{keys[k], v[k]});
  if (seeded) out.push_back(Override{"seed", std::to_string(id % trials)});
  return out;
}

const std::vector<std::string>& sweep_metrics() {
  static const std::vector<std::string> m = {
      "expect_passed",     "reached_goal",     "time_to_goal",  "final_goal_distance",
      "collision_free",    "contacts_robot_robot", "contacts_robot_obstacle", "min_clearance_robot_robot",
      "min_clearance_robot_obstacle", "path_length_total", "control_effort", "formed_at",
      "shape_error_final", "shape_error_mean", "tracking_error_final", "stalled",
      "lambda2_min",       "steps",
      "contacts",          "formed_at_end",    "shape_error_max_after_formed", "reformed",
      "max_follower_distance", "stalls",       "escapes",       "components_max",
      "longest_disconnected", "first_disconnected_at", "connected_at_end",
      "safety_interventions", "safety_infeasible", "safety_over_max_accel", "safety_max_correction",
      "safety_min_barrier", "at_goal_at_end"};
  return m;
}

std::pair<double, double> wilson_interval(std::int64_t k, std::int64_t n) { return detail::stats::wilson(k, n); }

std::pair<double, double> mean_interval(const std::vector<double>& values) {
  const detail::stats::Description d = detail::stats::describe(values, 0, false);
  return {d.mean_low, d.mean_high};
}

Sweep load_sweep_file(const std::string& path, const CancelCheck& cancelled, bool check_worlds) {
  const std::string text = read_all(path, "sweep file", cancelled);
  detail::check_node_count(text, path, cancelled, kMaxYamlNodes, {}, "the sweep file");  // alias cycles and bombs, before the tree
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw LoadError(path, std::max(e.mark.line, 0) + 1, std::max(e.mark.column, 0) + 1, detail::yaml_problem(e));
  }
  if (!root.IsMap()) throw LoadError(path, 1, 1, "a sweep file is a mapping with 'base' and 'vary' (and 'trials', 'keep')");
  Sweep s;
  s.file = path;
  s.sweep_hash = fnv1a_hex(text);
  SweepMarks marks;
  bool has_base = false;
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) fail_at(path, kv.first, "key '" + key + "' appears twice in the sweep");
    const YAML::Node& v = kv.second;
    if (key == "base") {
      if (!v.IsScalar() || v.Scalar().empty()) fail_at(path, v, "base must name a world file");
      const fs::path p(v.Scalar());
      s.base = (p.is_absolute() ? p : fs::path(path).parent_path() / p).lexically_normal().string();
      marks.base = v.Mark();
      has_base = true;
    } else if (key == "vary") {
      if (!v.IsMap()) fail_at(path, v, "vary must map each dotted key to a list of values (controller.beta: [0.5, 1, 2])");
      for (const auto& e : v) {
        const std::string k = e.first.Scalar();
        marks.vary_keys.push_back(e.first.Mark());
        if (!e.second.IsSequence() || e.second.size() == 0)
          fail_at(path, e.second, "vary." + k + " must be a non-empty list of values");
        std::vector<std::string> values;
        std::vector<YAML::Mark> at;
        for (const auto& x : e.second) {
          values.push_back(flow(x));
          at.push_back(x.Mark());
        }
        s.vary.emplace_back(k, values);
        marks.values.push_back(at);
      }
    } else if (key == "sample") {
      parse_sample(path, v, s, marks);
    } else if (key == "trials") {
      long long t = 0;
      try {
        t = v.as<long long>();
      } catch (const YAML::Exception&) {
        fail_at(path, v, "trials must be a whole number, got '" + flow(v) + "'");
      }
      if (t < 1 || t > 1000000) fail_at(path, v, "trials must be from 1 to 1000000, got " + std::to_string(t));
      s.trials = t;
      s.seeded = true;
      marks.trials = v.Mark();
    } else if (key == "keep") {
      if (!v.IsSequence()) fail_at(path, v, "keep must be a list: [summary] or [summary, trajectory]");
      for (const auto& x : v) {
        const std::string k = x.IsScalar() ? x.Scalar() : flow(x);
        if (k == "trajectory") s.keep_trajectory = true;
        else if (k != "summary") fail_at(path, x, "keep takes summary and trajectory, not '" + k + "'");
      }
    } else {
      fail_at(path, kv.first, "unknown key '" + key + "' in the sweep (allowed: base, vary, sample, trials, keep)");
    }
  }
  if (!has_base) throw LoadError(path, 1, 1, "the sweep needs 'base: WORLD.yaml', the world it varies");
  // The run count in checked arithmetic, refused at the key that takes it past the cap:
  // a product of list sizes can pass 2^63 (and wrap to a negative or a small count).
  constexpr std::int64_t kMaxRuns = 10000000;
  auto too_many = [&](const YAML::Mark& at) {
    throw LoadError(path, at.line + 1, at.column + 1, "the sweep makes more than 10,000,000 runs; at most 10,000,000");
  };
  std::int64_t count = s.samples.empty() ? 1 : static_cast<std::int64_t>(s.samples.size());
  for (std::size_t k = 0; k < s.vary.size(); ++k)
    if (__builtin_mul_overflow(count, static_cast<std::int64_t>(s.vary[k].second.size()), &count) || count > kMaxRuns)
      too_many(marks.vary_keys[k]);
  if (__builtin_mul_overflow(count, s.trials, &count) || count > kMaxRuns) too_many(marks.trials);
  std::string base_text;
  try {
    base_text = read_all(s.base, "base world", cancelled);
    s.base_hash = fnv1a_hex(base_text);
  } catch (const LoadError& e) {
    throw LoadError(path, marks.base.line + 1, marks.base.column + 1, e.message() + " (" + s.base + ")");
  }
  // One place, one key: two keys that name the same place (robots.0.mass and
  // robots.leader.mass), or one inside the other, would give a column whose value is not
  // what ran; and `seed` is the trial number's when trials is given.
  {
    YAML::Node base;
    try {
      detail::check_node_count(base_text, s.base, cancelled, kMaxYamlNodes);
      base = YAML::Load(base_text);
    } catch (const YAML::Exception&) {
      // Not valid YAML: every run's load below reports it, at its line.
    }
    std::vector<std::pair<std::string, YAML::Mark>> places;
    for (std::size_t k = 0; k < s.vary.size(); ++k) places.emplace_back(s.vary[k].first, marks.vary_keys[k]);
    for (std::size_t k = 0; k < s.sample_keys.size(); ++k) places.emplace_back(s.sample_keys[k], marks.sample_keys[k]);
    std::vector<std::string> canon;
    for (std::size_t i = 0; i < places.size(); ++i) {
      const auto& [key, at] = places[i];
      canon.push_back(canonical_key(base, key));
      if (s.seeded && canon.back() == "seed")
        throw LoadError(path, at.line + 1, at.column + 1,
                        "seed cannot be varied beside trials: trial T runs with seed T; drop one of them");
      for (std::size_t j = 0; j < i; ++j) {
        const std::string& a = canon[j];
        const std::string& b = canon[i];
        const bool same = a == b;
        const bool inside = b.rfind(a + ".", 0) == 0 || a.rfind(b + ".", 0) == 0;
        if (same || inside)
          throw LoadError(path, at.line + 1, at.column + 1,
                          "'" + key + "' " + (same ? "names the same place as" : "overlaps") + " '" + places[j].first +
                              "' (both " + (same ? "are " + b : "set " + (a.size() < b.size() ? a : b)) +
                              "): each place may be varied once");
      }
    }
  }
  // Every run's world, loaded as it will be run: the first bad one is reported, once.
  for (std::int64_t id = 0; check_worlds && id < s.runs(); ++id) {
    if (cancelled && cancelled()) throw Cancelled("stopped while checking the sweep's worlds");
    const std::vector<Override> o = s.overrides(id);
    try {
      load_world_file(s.base, cancelled, o);
    } catch (const LoadError& e) {
      std::string made;
      for (const Override& x : o) made += (made.empty() ? "" : ", ") + x.key + "=" + x.value;
      const std::string& f = e.file();
      if (f.rfind("--set ", 0) == 0) {
        // The value came from the sweep file: point at it there.
        const std::string arg = f.substr(6);
        const std::vector<std::string> v = s.values(id);
        for (std::size_t k = 0; k < s.vary.size(); ++k)
          if (arg == s.vary[k].first + "=" + v[k]) {
            const auto& vs = s.vary[k].second;
            const std::size_t at = static_cast<std::size_t>(std::find(vs.begin(), vs.end(), v[k]) - vs.begin());
            const YAML::Mark m = marks.values[k][at];
            throw LoadError(path, m.line + 1, m.column + 1, e.message() + " (vary." + s.vary[k].first + ")");
          }
        for (std::size_t k = 0; k < s.sample_keys.size(); ++k)
          if (arg.rfind(s.sample_keys[k] + "=", 0) == 0) {
            const YAML::Mark m = marks.samples[k];
            throw LoadError(path, m.line + 1, m.column + 1, e.message() + " (sample." + s.sample_keys[k] + ")");
          }
        throw LoadError(path, marks.trials.line + 1, marks.trials.column + 1, e.message() + " (with " + made + ")");
      }
      throw LoadError(path, 1, 1, (made.empty() ? "the base world is bad: " : "the world made with " + made + " is bad: ") +
                                      e.what());
    }
  }
  return s;
}

void prepare_sweep(const Sweep& s, const SweepOptions& o) {
  if (o.out_dir.empty()) throw OutputError("a sweep needs --out DIR");
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
    throw OutputError("--shard I/K needs 0 <= I < K, got " + std::to_string(o.shard) + "/" + std::to_string(o.shards));
  const fs::path dir(o.out_dir);
  std::error_code ec;
  const ordered_json meta = sweep_meta(s);
  if (fs::exists(dir / "sweep.json", ec)) {
    json old;
    try {
      old = json::parse(read_all((dir / "sweep.json").string(), "sweep.json"));
    } catch (const std::exception&) {
      old = json::object();
    }
    const bool same = old.value("sweep_hash", "") == s.sweep_hash && old.value("base_hash", "") == s.base_hash;
    if (!same && !o.force)
      throw OutputError(o.out_dir + ": holds a sweep of another sweep file or base world; pass --force to start over");
    if (same && !o.resume && !o.force && o.shards == 1)
      throw OutputError(o.out_dir + ": holds this sweep already; pass --resume to finish it or --force to start over");
    if (o.force && !(same && o.resume)) {
      fs::remove_all(dir / "runs", ec);
      fs::remove(dir / "runs.csv", ec);
      fs::remove(dir / "stats.csv", ec);
    }
  } else if (fs::exists(dir, ec) && !fs::is_empty(dir, ec) && !o.force) {
    throw OutputError(o.out_dir + ": not empty and not a sweep folder; pass --force to use it");
  }
  fs::create_directories(dir / "runs", ec);
  if (ec) throw OutputError(o.out_dir + ": cannot create: " + ec.message());
  write_file_atomically(dir / "sweep.json", meta.dump(2) + "\n");
}

SweepResult run_sweep(const Sweep& s, const SweepOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  prepare_sweep(s, o);
  const fs::path dir(o.out_dir);
  const ordered_json meta = sweep_meta(s);

  // The base world as it was checked: read once, and refused if it changed since.
  const std::string base_text = read_all(s.base, "base world", o.cancelled);
  if (fnv1a_hex(base_text) != s.base_hash) throw OutputError(s.base + ": changed since the sweep was checked");
  SweepResult result;
  const std::map<std::int64_t, json> before = read_records(dir, layout_of(s), result.warnings);
  std::vector<std::int64_t> todo;
  result.total = s.runs();
  for (std::int64_t id = o.shard; id < s.runs(); id += o.shards) {
    if (before.count(id)) ++result.skipped;
    else todo.push_back(id);
  }
  // By default one job per CPU that no other formation run or sweep holds, for as long as
  // this sweep runs.
  std::optional<detail::CpuClaim> claim;
  if (o.jobs <= 0) claim.emplace();
  const int jobs = std::max(1, o.jobs > 0 ? o.jobs : claim->count());
  std::atomic<std::size_t> next{0};
  std::atomic<std::int64_t> done{0}, failed{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::exception_ptr error;
  auto cancelled = [&] { return stop.load() || (o.cancelled && o.cancelled()); };
  auto worker = [&] {
    // Several runs at once already use the cores: each run keeps to its own thread.
    const detail::SerialScope serial(jobs > 1);
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size() || cancelled()) return;
      const std::int64_t id = todo[k];
      ordered_json r;
      r["run"] = id;
      r["sweep"] = identity_of(s);
      r["point"] = id / s.trials;
      r["trial"] = id % s.trials;
      r["values"] = s.values(id);
      try {
        const World w = load_world_string(base_text, s.base, cancelled, s.overrides(id));
        r["seed"] = w.seed;
        RunOptions ro;
        ro.cancelled = cancelled;
        if (s.keep_trajectory) {
          char name[32];
          std::snprintf(name, sizeof name, "%08lld", static_cast<long long>(id));
          ro.out_dir = (dir / "runs" / name).string();
          ro.force = true;
        }
        const Summary sum = run_world(w, ro);
        const std::vector<std::optional<double>> m = metrics_of(w, sum);
        ordered_json mj;
        for (std::size_t i = 0; i < m.size(); ++i)
          mj[sweep_metrics()[i]] = m[i] ? ordered_json(*m[i]) : ordered_json(nullptr);
        r["status"] = "ok";
        r["reason"] = "";
        r["metrics"] = mj;
        r["expect"] = expect_keys(w.expect);
        r["expect_failed"] = sum.expect_failed;
      } catch (const Cancelled&) {
        stop = true;
        return;
      } catch (const OutputError& e) {
        // A folder or disk that cannot take the outputs stops the sweep: every run would fail.
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      } catch (const std::exception& e) {
        if (!r.contains("seed")) r["seed"] = s.seeded ? id % s.trials : 0;
        r["status"] = "failed";
        r["reason"] = e.what();
        r["metrics"] = ordered_json::object();
        ++failed;
      }
      try {
        write_file_atomically(record_path(dir, id), r.dump() + "\n");
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
      const std::int64_t d = ++done;
      if (o.progress) {
        std::lock_guard<std::mutex> lock(mu);
        o.progress(d, static_cast<std::int64_t>(todo.size()));
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min<int>(jobs, static_cast<int>(todo.size())); ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (cancelled()) throw Cancelled("sweep stopped; " + std::to_string(done.load()) + " runs recorded, --resume finishes it");
  result.ran = done;
  result.failed = failed;
  std::vector<std::string> unread;  // our own records, all read a moment ago: none is expected
  const std::map<std::int64_t, json> records = read_records(dir, layout_of(s), unread);
  result.complete = static_cast<std::int64_t>(records.size()) == s.runs();
  for (const auto& [id, r] : records)
    if (r.at("status") == "ok" && r.at("metrics").at("expect_passed").get<double>() != 0) ++result.succeeded;
  if (result.complete) write_tables(dir, layout_of(s), records);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ordered_json timed = meta;
  timed["timing"] = {{"wall_seconds", result.wall_seconds},
                     {"runs_this_call", result.ran},
                     {"jobs", jobs},
                     {"runs_per_second", result.wall_seconds > 0 ? result.ran / result.wall_seconds : 0.0}};
  write_file_atomically(dir / "sweep.json", timed.dump(2) + "\n");
  return result;
}

SweepResult merge_sweep(const std::string& out_dir) {
  const fs::path dir(out_dir);
  json meta;
  try {
    meta = json::parse(read_all((dir / "sweep.json").string(), "sweep.json"));
  } catch (const std::exception&) {
    throw OutputError(out_dir + ": no sweep.json; not a sweep folder");
  }
  const Layout l = layout_of(meta, (dir / "sweep.json").string());
  SweepResult result;
  const std::map<std::int64_t, json> records = read_records(dir, l, result.warnings);
  result.total = l.runs;
  const std::int64_t missing = l.runs - static_cast<std::int64_t>(records.size());
  if (missing > 0) {
    std::string list;
    int listed = 0;
    for (std::int64_t id = 0; id < l.runs && listed < 10; ++id)
      if (!records.count(id)) list += (listed++ ? ", " : "") + std::to_string(id);
    std::string why;
    for (const std::string& w : result.warnings) why += "\n  " + w;
    throw OutputError(out_dir + ": " + std::to_string(missing) + " of " + std::to_string(l.runs) +
                      " runs are not recorded yet (" + list + (missing > 10 ? ", ..." : "") + ")" + why);
  }
  for (const auto& [id, r] : records)
    if (r.at("status") == "ok" && r.at("metrics").at("expect_passed").get<double>() != 0) ++result.succeeded;
  write_tables(dir, l, records);
  result.complete = true;
  return result;
}

}  // namespace formation
