#pragma once
// The command's drawing, in a module of its own (formation_draw.so) that is loaded on
// first use: a command that draws nothing never maps OSMesa, LLVM or FreeType. Only
// core and CLI types cross this interface; the module turns the renderer's errors into
// DrawError.
#include "common.hpp"

#include <formation/run.hpp>
#include <formation/world.hpp>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace formation::cli {

// The renderer failed: `no_renderer` (exit 4) when it cannot work here (no OpenGL
// context, no font, no ffmpeg), else an option it cannot honour (exit 2).
class DrawError : public std::runtime_error {
 public:
  DrawError(const std::string& what, bool no_renderer) : std::runtime_error(what), no_renderer(no_renderer) {}
  bool no_renderer;
};

// An RGBA picture, rows from the top.
struct Picture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};

// Copies `p` into `sheet` with its top-left corner at (x0, y0), px; it must fit.
inline void paste(Picture& sheet, const Picture& p, int x0, int y0) {
  for (int y = 0; y < p.height; ++y)
    std::copy_n(&p.rgba[static_cast<std::size_t>(y) * p.width * 4], static_cast<std::size_t>(p.width) * 4,
                &sheet.rgba[(static_cast<std::size_t>(y0 + y) * sheet.width + x0) * 4]);
}

struct FrameArgs {
  std::string frames_dir, video;
  std::int64_t every = 0;
  double fps = 30;
  bool force = false;
};

// Changes with any change to DrawApi, so a stale module is refused instead of called.
constexpr int kDrawAbi = 2;

struct DrawApi {
  int abi;
  // formation run --frames/--video: runs the world, drawing; returns the frames drawn.
  std::int64_t (*run_recorded)(const World& w, const RunOptions& run, const FrameArgs& frames,
                               const PictureArgs& picture, Summary& summary);
  // formation figure: runs the world and draws one figure; `drawn` gets its times.
  Picture (*figure)(const World& w, const std::vector<double>& times, const PictureArgs& picture,
                    const RunOptions& run, Summary& summary, std::vector<double>& drawn);
  // formation compare: runs the world and draws its panel (trails and the last formation).
  Picture (*panel)(const World& w, const RunOptions& run, const PictureArgs& picture, Summary& summary);
  // PNG bytes of a picture (zlib level 0..9; dpi > 0 is stored).
  std::string (*png)(const Picture& p, int compression, double dpi);
  // formation sweep --figure.
  void (*sweep_figure)(const SweepFigureArgs& args);
  // Time-series charts (formation plot, compare.png's bottom row): each panel a chart of
  // width x height px, `columns` side by side, filling rows from the top.
  Picture (*charts)(const std::vector<ChartPanel>& panels, int width, int height, int columns);
  // compare.png's one legend: the entries of every world, in a strip `width` px wide,
  // with the text size of a panel `height` px high, cut to the rows it fills.
  Picture (*legend)(const std::vector<const World*>& worlds, const PictureArgs& picture, int width, int height);
};

// The drawing module, loaded on the first call: beside the executable, or in
// ../lib/formation/ from it (installed), or FORMATION_DRAW_MODULE. Throws DrawError
// (exit 4) when it cannot be loaded.
const DrawApi& draw();

}  // namespace formation::cli
