// What a finished sweep folder gives a paper: paired comparisons of two values of one
// key over the same seeds (formation sweep --compare), and its statistics as a table to
// paste (formation sweep --table). Both read runs.csv and stats.csv, which the records
// made, so they work on any finished, resumed or merged sweep.
#include <formation/output_dir.hpp>
#include <formation/sweep.hpp>

#include "csv_file.hpp"
#include "output.hpp"
#include "stats/describe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace formation {
namespace sweep_report {
namespace {

using Table = detail::CsvFile;
using detail::read_csv_file;

bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(v);
}

std::string num(double v) {
  std::string s;
  if (std::isfinite(v)) detail::append_number(s, v);
  return s;
}

// The varied keys of a sweep's runs.csv: the columns between trial and seed.
std::vector<std::string> varied_keys(const Table& runs, const std::string& file) {
  const std::size_t trial = runs.column("trial", file), seed = runs.column("seed", file);
  return std::vector<std::string>(runs.head.begin() + static_cast<std::ptrdiff_t>(trial + 1),
                                  runs.head.begin() + static_cast<std::ptrdiff_t>(seed));
}

const std::vector<std::string> kRates = {"expect_passed", "collision_free", "reached_goal", "at_goal_at_end",
                                         "formed_at_end", "stalled", "connected_at_end"};

}  // namespace

std::string compare(const std::string& dir, const std::string& key, const std::string& a, const std::string& b) {
  const std::string file = dir + "/runs.csv";
  const Table runs = read_csv_file(file);
  const std::vector<std::string> keys = varied_keys(runs, file);
  if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
    std::string list;
    for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
    throw OutputError(file + ": '" + key + "' is not a varied key of this sweep (it varies: " + list + ")");
  }
  const std::size_t kc = runs.column(key, file), tc = runs.column("trial", file), sc = runs.column("status", file);
  const std::size_t seed_c = runs.column("seed", file), ef = runs.column("expect_failed", file);
  const std::vector<std::string>& metrics = sweep_metrics();
  // Each run of A and of B by everything else it varies and its trial: the pairs share
  // their other values and their seed.
  std::map<std::vector<std::string>, const std::vector<std::string>*> side[2];
  std::set<std::string> seen_values;
  for (const auto& row : runs.rows) {
    seen_values.insert(row[kc]);
    const int s = row[kc] == a ? 0 : row[kc] == b ? 1 : -1;
    if (s < 0 || row[sc] != "ok") continue;
    std::vector<std::string> id;
    for (const std::string& k : keys)
      if (k != key) id.push_back(row[runs.column(k, file)]);
    id.push_back(row[tc]);
    id.push_back(row[seed_c]);
    side[s][id] = &row;
  }
  for (const std::string& v : {a, b})
    if (!seen_values.count(v))
      throw OutputError(file + ": no run has " + key + " = " + v + " (its values: " +
                        [&] {
                          std::string l;
                          for (const std::string& x : seen_values) l += (l.empty() ? "" : ", ") + x;
                          return l;
                        }() + ")");
  std::vector<std::pair<const std::vector<std::string>*, const std::vector<std::string>*>> pairs;
  for (const auto& [id, ra] : side[0]) {
    const auto it = side[1].find(id);
    if (it != side[1].end()) pairs.emplace_back(ra, it->second);
  }
  if (pairs.empty())
    throw OutputError(file + ": no run of " + key + " = " + a + " has a partner of " + key + " = " + b +
                      " with the same other values and seed (vary it over trials: the same seeds for both)");
  std::string out =
      "kind,metric,pairs,mean_a,mean_b,difference_mean,difference_sd,difference_low,difference_high,a_only,b_only,"
      "p_mcnemar\n";
  // Rates: each key of the world's expect block too, from expect_failed.
  std::vector<std::string> rates(kRates.begin(), kRates.end());
  for (const auto& [ra, rb] : pairs)
    for (const auto* r : {ra, rb}) {
      std::istringstream f((*r)[ef]);
      for (std::string k; f >> k;)
        if (std::find(rates.begin(), rates.end(), "expect_" + k) == rates.end()) rates.push_back("expect_" + k);
    }
  for (const std::string& rate : rates) {
    const bool expect_key = rate.rfind("expect_", 0) == 0 && rate != "expect_passed";
    std::int64_t n = 0, ka = 0, kb = 0, only_a = 0, only_b = 0;
    for (const auto& [ra, rb] : pairs) {
      double x = 0, y = 0;
      if (expect_key) {
        // Held unless named in expect_failed (worlds of a sweep state the same keys).
        const std::string k = rate.substr(7);
        auto held = [&](const std::vector<std::string>& r) {
          std::istringstream f(r[ef]);
          for (std::string w; f >> w;)
            if (w == k) return 0.0;
          return 1.0;
        };
        x = held(*ra);
        y = held(*rb);
      } else {
        const std::size_t c = runs.column(rate, file);
        if (!number((*ra)[c], x) || !number((*rb)[c], y)) continue;
      }
      ++n;
      ka += x != 0;
      kb += y != 0;
      only_a += x != 0 && y == 0;
      only_b += x == 0 && y != 0;
    }
    if (n == 0) continue;
    out += "rate," + (rate == "expect_passed" ? std::string("success") : rate) + "," + std::to_string(n) + "," +
           num(static_cast<double>(ka) / static_cast<double>(n)) + "," + num(static_cast<double>(kb) / static_cast<double>(n)) +
           ",,,,," + std::to_string(only_a) + "," + std::to_string(only_b) + "," +
           num(detail::stats::mcnemar_exact(only_a, only_b)) + "\n";
  }
  for (const std::string& m : metrics) {
    if (std::find(kRates.begin(), kRates.end(), m) != kRates.end()) continue;
    const std::size_t c = runs.column(m, file);
    std::vector<double> d;
    double sa = 0, sb = 0;
    for (const auto& [ra, rb] : pairs) {
      double x = 0, y = 0;
      if (!number((*ra)[c], x) || !number((*rb)[c], y)) continue;
      d.push_back(y - x);
      sa += x;
      sb += y;
    }
    if (d.empty()) continue;
    const detail::stats::Description s = detail::stats::describe(d, 0, false);
    const double n = static_cast<double>(d.size());
    out += "metric," + m + "," + std::to_string(d.size()) + "," + num(sa / n) + "," + num(sb / n) + "," + num(s.mean) +
           "," + num(s.sd) + "," + num(s.mean_low) + "," + num(s.mean_high) + ",,,\n";
  }
  return out;
}

std::string table(const std::string& dir, const std::string& format, const std::vector<std::string>& wanted) {
  if (format != "md" && format != "latex") throw OutputError("--table takes md or latex, not '" + format + "'");
  const std::string file = dir + "/stats.csv";
  const Table st = read_csv_file(file);
  // The varied keys: the columns between point and runs.
  const std::size_t rc = st.column("runs", file);
  const std::vector<std::string> keys(st.head.begin() + 1, st.head.begin() + static_cast<std::ptrdiff_t>(rc));
  std::vector<std::string> metrics = wanted;
  if (metrics.empty())
    for (const char* m : {"time_to_goal", "min_clearance_robot_robot", "min_clearance_robot_obstacle", "path_length_total",
                          "control_effort"})
      metrics.push_back(m);
  for (const std::string& m : metrics)
    if (!st.has(m + "_mean") && !st.has(m + "_rate"))
      throw OutputError(file + ": no statistics of '" + m + "' (a metric of runs.csv, or a rate such as collision_free)");
  const bool md = format == "md";
  auto escape = [&](const std::string& s) {
    if (md) {
      std::string o;
      for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
      return o;
    }
    std::string o;
    for (char c : s) {
      if (std::string("&%$#_{}").find(c) != std::string::npos) o += '\\';
      if (c == '~' || c == '^' || c == '\\') o += c == '\\' ? "\\textbackslash{}" : std::string("\\") + c + "{}";
      else o += c;
    }
    return o;
  };
  // The half-width to two significant digits, the mean to the same last place (three
  // significant digits without an interval).
  auto pm = [&](double mean, double lo, double hi) {
    if (!std::isfinite(mean)) return std::string("-");
    char b[128];
    if (!(std::isfinite(lo) && std::isfinite(hi)) || hi - lo <= 0) {
      std::snprintf(b, sizeof b, "%.3g", mean);
      return std::string(b);
    }
    const double h = (hi - lo) / 2;
    const int places = std::clamp(1 - static_cast<int>(std::floor(std::log10(h))), 0, 12);
    std::snprintf(b, sizeof b, md ? "%.*f ± %.*f" : "%.*f $\\pm$ %.*f", places, mean, places, h);
    return std::string(b);
  };
  auto rate_cell = [&](double r, double lo, double hi) {
    if (!std::isfinite(r)) return std::string("-");
    char b[96];
    std::snprintf(b, sizeof b, "%.2f [%.2f, %.2f]", r, lo, hi);
    return std::string(b);
  };
  std::vector<std::string> head = keys;
  head.push_back("n");
  head.push_back("success [95% CI]");
  for (const std::string& m : metrics) head.push_back(m);
  std::vector<std::vector<std::string>> body;
  auto value = [&](const std::vector<std::string>& row, const std::string& col) {
    double v = NAN;
    if (st.has(col)) number(row[st.column(col, file)], v);
    return v;
  };
  for (const auto& row : st.rows) {
    std::vector<std::string> r;
    for (std::size_t k = 1; k < rc; ++k) r.push_back(row[k]);
    r.push_back(row[rc]);
    r.push_back(rate_cell(value(row, "success_rate"), value(row, "success_low"), value(row, "success_high")));
    for (const std::string& m : metrics)
      r.push_back(st.has(m + "_mean") ? pm(value(row, m + "_mean"), value(row, m + "_mean_low"), value(row, m + "_mean_high"))
                                      : rate_cell(value(row, m + "_rate"), value(row, m + "_low"), value(row, m + "_high")));
    body.push_back(std::move(r));
  }
  std::string out;
  if (md) {
    auto line = [&](const std::vector<std::string>& cells) {
      out += "|";
      for (const std::string& c : cells) out += " " + escape(c) + " |";
      out += "\n";
    };
    line(head);
    out += "|";
    for (std::size_t k = 0; k < head.size(); ++k) out += k < keys.size() ? "---|" : "---:|";
    out += "\n";
    for (const auto& r : body) line(r);
    out += "\nMeans with the half-width of their 95 % Student t interval; rates with their 95 % Wilson interval.\n";
  } else {
    out += "\\begin{tabular}{" + std::string(keys.size(), 'l') + std::string(head.size() - keys.size(), 'r') + "}\n\\hline\n";
    auto line = [&](const std::vector<std::string>& cells, bool raw) {
      for (std::size_t k = 0; k < cells.size(); ++k) out += (k ? " & " : "") + (raw ? cells[k] : escape(cells[k]));
      out += " \\\\\n";
    };
    std::vector<std::string> h = head;
    h[keys.size() + 1] = "success [95\\% CI]";
    for (std::size_t k = 0; k < h.size(); ++k)
      if (k != keys.size() + 1) h[k] = escape(h[k]);
    line(h, true);
    out += "\\hline\n";
    for (const auto& r : body) {
      std::vector<std::string> cells = r;
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (k <= keys.size()) cells[k] = escape(cells[k]);
      line(cells, true);
    }
    out += "\\hline\n\\end{tabular}\n% Means with the half-width of their 95 % Student t interval; rates with their 95 % Wilson interval.\n";
  }
  return out;
}

}  // namespace sweep_report

std::string compare_sweep(const std::string& dir, const std::string& key, const std::string& a, const std::string& b) {
  return sweep_report::compare(dir, key, a, b);
}

std::string sweep_table(const std::string& dir, const std::string& format, const std::vector<std::string>& metrics) {
  return sweep_report::table(dir, format, metrics);
}

}  // namespace formation
