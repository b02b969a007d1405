// formation sweep --figure: one metric of runs.csv against one varied key, a line per
// value of another, with 95 % interval bars, drawn by the renderer.
#include "common.hpp"
#include "csv.hpp"

#include <formation/output_dir.hpp>
#include <formation/render/chart.hpp>
#include <formation/sweep.hpp>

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
  // (group, x) -> the runs' values (success: 1 or 0, a failed run counting 0).
  std::vector<std::string> groups;
  std::map<std::string, std::map<double, std::vector<double>>> data;
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    const std::vector<std::string> f = csv_fields(line);
    if (f.size() != head.size()) throw OutputError(a.runs + ":" + std::to_string(row) + ": " + std::to_string(f.size()) +
                                                   " fields, the header has " + std::to_string(head.size()));
    double x = 0, y = 0;
    if (!number(f[xc], x))
      throw CLI::ValidationError("--x", a.x + " must be a number in every run to go on the x axis; row " +
                                            std::to_string(row) + " has '" + f[xc] + "'");
    const std::string g = bc == SIZE_MAX ? "" : f[bc];
    if (!data.count(g)) groups.push_back(g);
    auto& at = data[g][x];
    if (success) at.push_back(f[sc] == "ok" && number(f[yc], y) && y != 0 ? 1.0 : 0.0);
    else if (f[sc] == "ok" && number(f[yc], y)) at.push_back(y);
  }
  std::vector<render::ChartSeries> series;
  for (const std::string& g : groups) {
    render::ChartSeries s;
    s.label = a.by.empty() ? "" : a.by + " = " + g;
    for (const auto& [x, v] : data[g]) {
      if (v.empty()) continue;
      const auto n = static_cast<double>(v.size());
      double sum = 0;
      for (double y : v) sum += y;
      const double mean = sum / n;
      double lo = mean, hi = mean;
      if (success) {
        std::tie(lo, hi) = wilson_interval(static_cast<std::int64_t>(sum), static_cast<std::int64_t>(v.size()));
      } else if (v.size() > 1) {
        double ss = 0;
        for (double y : v) ss += (y - mean) * (y - mean);
        const double half = 1.959963984540054 * std::sqrt(ss / (n - 1) / n);
        lo = mean - half;
        hi = mean + half;
      }
      s.x.push_back(x);
      s.y.push_back(mean);
      s.low.push_back(lo);
      s.high.push_back(hi);
    }
    series.push_back(std::move(s));
  }
  render::ChartOptions o;
  const std::size_t cross = a.size.find('x');
  o.width = std::atoi(a.size.substr(0, cross).c_str());
  o.height = std::atoi(a.size.substr(cross + 1).c_str());
  o.title = a.title;
  o.x_label = a.x;
  o.y_label = success ? "success rate (expect held), 95 % Wilson interval" : a.y + ", mean and 95 % interval of the mean";
  const render::Image img = render::draw_chart(series, o);
  refuse_existing(a.output, a.force);
  render::PngOptions png;
  png.compression = 9;
  png.dpi = a.dpi;
  const std::vector<std::uint8_t> bytes = render::encode_png(img, png);
  write_file_atomically(a.output, std::string(bytes.begin(), bytes.end()));
  if (!a.quiet) std::cout << "wrote " << a.output << " (" << series.size() << " line" << (series.size() == 1 ? "" : "s") << ")\n";
}

}  // namespace formation::cli
