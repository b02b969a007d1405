// formation sweep --figure: one metric of runs.csv against one varied key, a line per
// value of another, with 95 % interval bars, drawn by the renderer.
#include "common.hpp"
#include "csv.hpp"

#include <formation/output_dir.hpp>
#include <formation/render/chart.hpp>
#include <formation/sweep.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace formation::cli {
namespace {

bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v);
}

}  // namespace

void sweep_figure(const SweepFigureArgs& a) {
  std::ifstream in(a.runs);
  if (!in) throw OutputError(a.runs + ": cannot read");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = csv_fields(line);
  auto column = [&](const std::string& name, const char* option) -> std::size_t {
    for (std::size_t k = 0; k < head.size(); ++k)
      if (head[k] == name) return k;
    std::string names;
    for (const std::string& h : head) names += (names.empty() ? "" : ", ") + h;
    throw CLI::ValidationError(option, "runs.csv has no column '" + name + "' (columns: " + names + ")");
  };
  if (head.empty() || head[0] != "run") throw OutputError(a.runs + ": not a runs.csv of formation sweep");
  const std::size_t xc = column(a.x, "--x");
  const bool success = a.y == "success";
  const std::size_t yc = success ? column("expect_passed", "--y") : column(a.y, "--y");
  const std::size_t sc = column("status", "--y");
  const std::size_t bc = a.by.empty() ? SIZE_MAX : column(a.by, "--by");
  // (group, x) -> the runs' values (success: 1 or 0, a failed run counting 0), x as text
  // in the order the runs have it.
  std::vector<std::string> groups, xs;
  std::map<std::string, std::map<std::string, std::vector<double>>> data;
  bool numeric = true;
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    const std::vector<std::string> f = csv_fields(line);
    if (f.size() != head.size()) throw OutputError(a.runs + ":" + std::to_string(row) + ": " + std::to_string(f.size()) +
                                                   " fields, the header has " + std::to_string(head.size()));
    double x = 0, y = 0;
    numeric = numeric && number(f[xc], x);
    if (std::find(xs.begin(), xs.end(), f[xc]) == xs.end()) xs.push_back(f[xc]);
    const std::string g = bc == SIZE_MAX ? "" : f[bc];
    if (!data.count(g)) groups.push_back(g);
    auto& at = data[g][f[xc]];
    if (success) at.push_back(f[sc] == "ok" && number(f[yc], y) && y != 0 ? 1.0 : 0.0);
    else if (f[sc] == "ok" && number(f[yc], y)) at.push_back(y);
  }
  // Lines for numbers on x; bars (or boxes) for categories (safety.type: none, cbf, orca).
  const std::string kind = !a.kind.empty() ? a.kind : numeric ? "lines" : "bars";
  if (kind == "lines" && !numeric)
    throw CLI::ValidationError("--kind", "lines need numbers on the x axis, and " + a.x +
                                             " has names: --kind bars or --kind box");
  if (kind == "box" && success)
    throw CLI::ValidationError("--kind", "a box plot shows a metric's spread; success is a rate (draw it as bars)");
  if (numeric && kind == "lines")
    std::stable_sort(xs.begin(), xs.end(), [](const std::string& p, const std::string& q) {
      return std::strtod(p.c_str(), nullptr) < std::strtod(q.c_str(), nullptr);
    });
  std::vector<render::ChartSeries> series;
  for (const std::string& g : groups) {
    render::ChartSeries s;
    s.label = a.by.empty() ? "" : a.by + " = " + g;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const auto it = data[g].find(xs[k]);
      if (it == data[g].end() || it->second.empty()) continue;
      std::vector<double> v = it->second;
      const auto n = static_cast<double>(v.size());
      double sum = 0;
      for (double y : v) sum += y;
      const double mean = sum / n;
      double lo = mean, hi = mean, mid = mean, q1 = NAN, q3 = NAN;
      if (kind == "box") {
        // Tukey's box: quartiles (type 7), the median, whiskers to the furthest values
        // within 1.5 IQR of the box.
        std::sort(v.begin(), v.end());
        auto q = [&](double p) {
          const double h = p * (n - 1);
          const std::size_t i = static_cast<std::size_t>(std::floor(h)), j = std::min(i + 1, v.size() - 1);
          return v[i] + (h - static_cast<double>(i)) * (v[j] - v[i]);
        };
        q1 = q(0.25);
        q3 = q(0.75);
        mid = q(0.5);
        const double reach = 1.5 * (q3 - q1);
        lo = *std::find_if(v.begin(), v.end(), [&](double y) { return y >= q1 - reach; });
        hi = *std::find_if(v.rbegin(), v.rend(), [&](double y) { return y <= q3 + reach; });
      } else if (success) {
        std::tie(lo, hi) = wilson_interval(static_cast<std::int64_t>(sum), static_cast<std::int64_t>(v.size()));
      } else if (v.size() > 1) {
        std::tie(lo, hi) = mean_interval(v);
      }
      s.x.push_back(kind == "lines" ? std::strtod(xs[k].c_str(), nullptr) : static_cast<double>(k));
      s.y.push_back(mid);
      s.low.push_back(lo);
      s.high.push_back(hi);
      if (kind == "box") {
        s.q1.push_back(q1);
        s.q3.push_back(q3);
      }
    }
    series.push_back(std::move(s));
  }
  render::ChartOptions o;
  const std::size_t cross = a.size.find('x');
  o.width = std::atoi(a.size.substr(0, cross).c_str());
  o.height = std::atoi(a.size.substr(cross + 1).c_str());
  o.title = a.title;
  o.x_label = a.x;
  o.y_label = success           ? "success rate (expect held), 95 % Wilson interval"
              : kind == "box"   ? a.y + ": median, quartiles, whiskers to 1.5 IQR"
                                : a.y + ", mean and 95 % Student t interval of the mean";
  if (kind != "lines") {
    o.x_categories = xs;
    o.kind = kind == "box" ? render::ChartKind::Boxes : render::ChartKind::Bars;
    o.markers = false;
  }
  const render::Image img = render::draw_chart(series, o);
  refuse_existing(a.output, a.force);
  render::PngOptions png;
  png.compression = 9;
  png.dpi = a.dpi;
  const std::vector<std::uint8_t> bytes = render::encode_png(img, png);
  write_file_atomically(a.output, std::string(bytes.begin(), bytes.end()));
  const char* what = kind == "lines" ? " line" : kind == "box" ? " set of boxes" : " set of bars";
  if (!a.quiet)
    std::cout << "wrote " << a.output << " (" << series.size() << what
              << (series.size() == 1 || kind != "lines" ? "" : "s") << ")\n";
}

}  // namespace formation::cli
