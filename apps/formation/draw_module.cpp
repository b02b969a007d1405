// formation_draw.so: everything the command draws, behind the DrawApi of draw.hpp.
#include "draw.hpp"

#include <formation/render/chart.hpp>
#include <formation/render/image.hpp>
#include <formation/render/record.hpp>
#include <formation/render/renderer.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace formation::cli {
namespace {

render::RenderOptions picture_options(const World& w, const PictureArgs& a) {
  render::RenderOptions o;
  char x = 0;
  std::sscanf(a.size.c_str(), "%d%c%d", &o.width, &x, &o.height);
  o.names = a.names;
  o.trails = !a.no_trails;
  o.links = !a.no_links;
  o.legend = !a.no_legend;
  o.corrections = a.corrections;
  if (a.corrections && w.safety.type == SafetyType::None)
    throw CLI::ValidationError("--corrections", w.source + " has no safety filter (give it safety: {type: cbf} or orca, "
                                                           "or --set safety.type=cbf)");
  o.title = a.title;
  if (a.view == "arena") {
    o.frame_action = false;
  } else if (!a.view.empty()) {
    std::array<double, 4> v{};
    if (!parse_view(a.view, v)) throw CLI::ValidationError("--view", "must be 'arena' or X0,Y0,X1,Y1 in metres");
    o.view = v;
  }
  if (!a.heatmap.empty()) {
    for (std::size_t i = 0; i < w.robots.size(); ++i)
      if (w.robots[i].name == a.heatmap) o.heatmap_robot = i;
    if (!o.heatmap_robot)
      throw CLI::ValidationError("--heatmap", "no robot named '" + a.heatmap + "' in " + w.source +
                                                  " (the leader is '" + w.robots[w.leader].name + "')");
  }
  if (!a.sensing_ring.empty()) {
    for (std::size_t i = 0; i < w.robots.size(); ++i)
      if (w.robots[i].name == a.sensing_ring) o.sensing_ring = i;
    if (!o.sensing_ring)
      throw CLI::ValidationError("--sensing-ring", "no robot named '" + a.sensing_ring + "' in " + w.source);
    if (!std::isfinite(w.sensing[*o.sensing_ring].range))
      throw CLI::ValidationError("--sensing-ring", "robot '" + a.sensing_ring + "' senses without a range in " +
                                                        w.source + " (give it sensing: {range: M})");
  }
  return o;
}

Picture picture(render::Image&& img) {
  Picture p;
  p.width = img.width;
  p.height = img.height;
  p.rgba = std::move(img.rgba);
  return p;
}

// Runs f, turning the renderer's errors into DrawError.
template <class F>
auto guarded(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const render::RenderOptionError& e) {
    throw DrawError(e.what(), false);
  } catch (const render::RenderError& e) {
    throw DrawError(e.what(), true);
  }
}

std::int64_t run_recorded(const World& w, const RunOptions& run, const FrameArgs& f, const PictureArgs& a,
                          Summary& summary) {
  return guarded([&] {
    render::FrameOutput fo;
    fo.frames_dir = f.frames_dir;
    fo.video_path = f.video;
    fo.every = f.every;
    fo.fps = f.fps;
    fo.force = f.force;
    fo.render = picture_options(w, a);
    render::Recording rec = render::run_recorded(w, run, fo);
    summary = std::move(rec.summary);
    return rec.frames;
  });
}

Picture figure(const World& w, const std::vector<double>& times, const PictureArgs& a, const RunOptions& run,
               Summary& summary, std::vector<double>& drawn) {
  return guarded([&] { return picture(render::run_figure(w, times, picture_options(w, a), run, &summary, &drawn)); });
}

Picture panel(const World& w, const RunOptions& run, const PictureArgs& a, Summary& summary) {
  return guarded([&] { return picture(render::run_panel(w, picture_options(w, a), run, &summary)); });
}

std::string png(const Picture& p, int compression, double dpi) {
  return guarded([&] {
    render::Image img;
    img.width = p.width;
    img.height = p.height;
    img.rgba = p.rgba;
    render::PngOptions o;
    o.compression = compression;
    o.dpi = dpi;
    const std::vector<std::uint8_t> bytes = render::encode_png(img, o);
    return std::string(bytes.begin(), bytes.end());
  });
}

void chart(const SweepFigureArgs& args) {
  guarded([&] { sweep_figure(args); });
}

Picture charts(const std::vector<ChartPanel>& panels, int width, int height, int columns) {
  return guarded([&] {
    const int cols = std::max(1, std::min<int>(columns, static_cast<int>(panels.size())));
    const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
    Picture sheet;
    sheet.width = cols * width;
    sheet.height = rows * height;
    sheet.rgba.assign(static_cast<std::size_t>(sheet.width) * sheet.height * 4, 255);
    // Stacked or side by side, the charts keep their plots in line when any has a legend.
    const bool labelled = std::any_of(panels.begin(), panels.end(), [](const ChartPanel& p) {
      return std::any_of(p.lines.begin(), p.lines.end(), [](const ChartLine& l) { return !l.label.empty(); });
    });
    const double legend_room = labelled ? 0.14 : 0;
    for (std::size_t k = 0; k < panels.size(); ++k) {
      std::vector<render::ChartSeries> series;
      for (const ChartLine& l : panels[k].lines) {
        render::ChartSeries s;
        s.label = l.label;
        s.x = l.x;
        s.y = l.y;
        series.push_back(std::move(s));
      }
      render::ChartOptions o;
      o.width = width;
      o.height = height;
      o.title = panels[k].title;
      o.x_label = panels[k].x_label;
      o.y_label = panels[k].y_label;
      o.markers = false;
      o.legend_room = legend_room;
      paste(sheet, picture(render::draw_chart(series, o)), static_cast<int>(k) % cols * width,
            static_cast<int>(k) / cols * height);
    }
    return sheet;
  });
}

Picture legend(const std::vector<const World*>& worlds, const PictureArgs& a, int width, int height) {
  return guarded([&] {
    PictureArgs strip = a;
    strip.size = std::to_string(width) + "x" + std::to_string(height);
    strip.no_legend = false;
    render::Renderer r(*worlds.front(), picture_options(*worlds.front(), strip));
    Picture p = picture(r.legend(std::vector<const World*>(worlds.begin() + 1, worlds.end())));
    // Cut to the rows the legend fills, with a margin.
    auto blank = [&p](int y) {
      for (int x = 0; x < p.width; ++x)
        for (int c = 0; c < 3; ++c)
          if (p.rgba[(static_cast<std::size_t>(y) * p.width + x) * 4 + c] != 255) return false;
      return true;
    };
    int top = 0, bottom = p.height - 1;
    while (top < bottom && blank(top)) ++top;
    while (bottom > top && blank(bottom)) --bottom;
    const int margin = std::max(4, height / 60);
    top = std::max(0, top - margin);
    bottom = std::min(p.height - 1, bottom + margin);
    Picture cut;
    cut.width = p.width;
    cut.height = bottom - top + 1;
    cut.rgba.assign(p.rgba.begin() + static_cast<std::ptrdiff_t>(top) * p.width * 4,
                    p.rgba.begin() + static_cast<std::ptrdiff_t>(bottom + 1) * p.width * 4);
    return cut;
  });
}

const DrawApi kApi = {kDrawAbi, run_recorded, figure, panel, png, chart, charts, legend};

}  // namespace
}  // namespace formation::cli

extern "C" const formation::cli::DrawApi* formation_draw_api() { return &formation::cli::kApi; }
