#pragma once
// The renderer's state and its jobs, shared by the files that do them: draw.cpp (the
// instanced-quad primitives and text), scene.cpp (what a frame and a figure show),
// heatmap.cpp (the potential under the scene), renderer.cpp (set-up and the public API).
#include <formation/render/renderer.hpp>

#include <formation/shape.hpp>
#include <formation/team.hpp>

#include "gl.hpp"
#include "layout.hpp"
#include "style.hpp"
#include "text.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace formation::render {
namespace detail {

// Per-instance records, laid out as the shaders' attributes.
struct DiscInstance {
  float x, y, r, stroke_w;
  Rgba fill, stroke;
};
struct SegmentInstance {
  float x0, y0, x1, y1, half_width;
  Rgba color;
};
struct TriangleVertex {
  float x, y;
  Rgba color;
};
struct GlyphInstance {
  float x0, y0, x1, y1;
  float u0, v0, u1, v1;
  Rgba color;
};

enum class Align { Left, Center, Right };

// What a legend entry shows.
enum class Mark { Controller, Leader, Follower, Obstacle, Range, Goal, Trail, Link, Slot, Body, Virtual, Heat, Failed, Cut, Sensing, Correction, Heading, Path, Carrot };

inline std::string format_time(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", t);
  return b;
}

// One instanced-quad pipeline: program, vertex array, instance buffer.
struct Pipeline {
  GLuint program = 0, vao = 0, instances = 0;
  GLint viewport = -1;
};

}  // namespace detail

// The renderer's own files use its internal names (style, layout, records) unqualified.
using namespace detail;

struct Renderer::Impl {
  const World& world;
  RenderOptions opt;
  detail::GlContext gl;
  detail::Font font;
  Layout L;
  std::vector<std::pair<Mark, std::string>> legend_rows;
  double legend_line = 0, legend_pad = 0, legend_symbol = 0;

  GLuint quad = 0, empty_vao = 0;
  Pipeline disc, segment, glyph;
  // Filled polygons: plain triangles (not instanced), drawn before everything else.
  GLuint tri_program = 0, tri_vao = 0, tri_vbo = 0;
  GLint tri_viewport = -1;
  std::vector<TriangleVertex> triangles;
  // The frame is drawn into out_fbo, starting as a copy of the static layer, in which
  // the trails accumulate. With a heat map, that layer is transparent over the plot and
  // the map is drawn under it.
  GLuint atlas_tex = 0, static_tex = 0, static_fbo = 0, heat_tex = 0;
  GLuint out_tex = 0, out_fbo = 0;
  std::vector<std::uint8_t> scratch;
  // The heat map (heatmap.cpp): its values are computed on the GPU into heat_tex
  // (heat_grid's cells, through heat_fbo) from the bodies in heat_bodies, an SSBO.
  // Bodies are binned into tiles of kHeatTile x kHeatTile cells (heat_tiles, in the
  // SSBO heat_tile_buffer), so that a cell adds the repulsion of nearby bodies only.
  static constexpr int kHeatTile = 16;
  // Tiles needed for `cells` cells in a row or column.
  static int tiles_across(int cells) { return (cells + kHeatTile - 1) / kHeatTile; }
  GLuint heat = 0, heat_values_program = 0, heat_fbo = 0, heat_bodies = 0, heat_tile_buffer = 0;
  std::vector<int> heat_tiles;
  std::vector<double> heat_reach;  // per body in heat_upload: its barrier's reach from its centre, m
  std::vector<Vec2> heat_pulls;    // the bodies that attract, m from heat_origin
  std::vector<std::pair<Vec2, Vec2>> heat_ends;  // per body in heat_upload: its capsule's ends, m from heat_origin
  HeatMap heat_grid;  // its size and area; values in heat_values
  Vec2 heat_origin = Vec2::Zero();  // m; the shader's coordinates are relative to it
  bool heat_scaled = false;
  double heat_lo = 0, heat_hi = 1;
  std::vector<double> heat_upload;
  std::vector<float> heat_values;

  std::vector<Vec2> trail_last;  // px, GL convention; NaN until the first trace
  std::vector<Box> label_boxes;  // px, GL convention: where the last figure put its time labels
  std::vector<SegmentInstance> trail_pending, leader_trail_pending;  // the leader's drawn last, on top

  std::vector<DiscInstance> discs;
  std::vector<SegmentInstance> segments;
  std::vector<GlyphInstance> glyphs;

  Impl(const World& w, const RenderOptions& o);
  ~Impl();

  // ---- setup ---------------------------------------------------------------------------
  void build_legend();
  int legend_px() const { return detail::text_px(opt.width, opt.height); }
  detail::LegendSize legend_size();

  Pipeline make_pipeline(const char* vs, const char* fs, const char* name);
  static void instance_attribute(GLuint loc, int n, GLenum type, std::size_t stride, std::size_t offset);

  GLuint make_layer(GLuint* fbo, Rgba clear = {0, 0, 0, 0});

  void make_pipelines();

  // ---- drawing primitives --------------------------------------------------------------
  template <class T>
  void flush(Pipeline& p, std::vector<T>& items) {
    if (items.empty()) return;
    glUseProgram(p.program);
    glUniform2f(p.viewport, static_cast<float>(opt.width), static_cast<float>(opt.height));
    glBindVertexArray(p.vao);
    glBindBuffer(GL_ARRAY_BUFFER, p.instances);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(items.size() * sizeof(T)), items.data(), GL_STREAM_DRAW);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(items.size()));
    items.clear();
  }
  // Discs, then segments, then text, each in one draw call.
  void flush_all();

  void add_disc(double x, double y, double r, Rgba fill, Rgba stroke, double stroke_w);
  void add_segment(double x0, double y0, double x1, double y1, double half_width, Rgba c,
                   std::vector<SegmentInstance>* to = nullptr);
  // A filled rectangle, drawn as a glyph of the atlas' one solid texel.
  void add_rect(const Box& b, Rgba c);
  // A filled convex polygon (px, GL convention), as a fan of triangles.
  void add_convex(const std::vector<Vec2>& px, Rgba c);
  void flush_triangles();

  // An obstacle's shape standing at `at` (docs/rooms.md "Drawing"): boxes and polygons
  // filled, walls as capsules, a map as its cells; each outlined.
  void draw_shape(const Obstacle& o, const Vec2& at, double alpha);
  // Its influence region, the shape grown by `range` (m), filled in `c`.
  void draw_shape_range(const Obstacle& o, const Vec2& at, double range, Rgba c);
  // Text with its baseline at y, starting at, centred on or ending at x (px, GL convention).
  void add_text(const std::string& s, double x, double y, int px, Rgba c, Align align = Align::Left);

  // Confines drawing to the plot, so that bodies outside a view stay off the margins.
  void clip(bool on);

  // ---- the picture -----------------------------------------------------------------
  double px_x(double x) const { return L.px_x(x); }
  double px_y(double y) const { return L.px_y(y); }
  // Widths, px: half-width of thin lines, of trails, and disc outlines (obstacles bolder).
  double line_w() const { return std::max(0.5, opt.height / 1440.0); }
  double trail_w() const { return std::max(0.75, opt.height / 720.0); }
  double stroke_w() const { return std::max(1.0, 2 * line_w()); }
  double obstacle_stroke_w() const { return std::max(1.0, 3 * line_w()); }
  double robot_px(const Robot& r) const { return std::max(1.5, r.radius * L.scale); }

  void goal_marker(double x, double y, double tolerance_px, double arm);

  // Everything that does not change during a run: grid, obstacles, goal, axes, labels.
  void draw_static_layer();

  void draw_legend();

  void make_heat();
  // Computes log(1 + U) per cell into heat_tex: raw, or mapped by the colour scale; U as
  // formation::potential with the overlay's team and goal (the world's start without).
  void evaluate_heat(const State& s, const Overlay& o, bool scaled);
  // Reads heat_tex back into heat_values.
  void read_heat();
  // The map for s, scaled (the scale fixed on the first call), drawn into out_fbo under
  // what it holds.
  void update_heat(const State& s, const Overlay& o);
  HeatMap heat_map(const State& s, const Overlay& o);

  void trace(const State& s);
  Image legend_strip(const std::vector<const World*>& others);
  static std::vector<std::pair<Mark, std::string>> legend_rows_for(const World& world, const RenderOptions& opt);
  void trace(std::size_t robot, const Vec2& position);

  // The parts every picture shares: background, heat map, static layer, trails.
  void begin(const State& heat_state, const Overlay& o);

  // The virtual body: a cross of four short arms and a small ring.
  void body_marker(double x, double y, double r);

  // The controller's slots r_i, its virtual body and escape discs.
  void overlay(const Overlay& o);

  // Links and robots of one state, at an opacity; failed robots crossed out (with a team).
  void formation(const State& s, double alpha, const Team* team = nullptr);

  // Moving, added or removed obstacles where state s has them.
  void dynamic_obstacles(const State& s, double alpha);
  // A cross over a failed robot.
  void failed_marker(double x, double y, double r, Rgba c);
  // Robots with a heading model: a line from the centre to the rim along the heading, the
  // two wheels of a differential drive, and the control point as a dot when it lies
  // beyond half the radius.
  void headings(const State& s, double alpha);
  // The safety corrections u - u_hat of state s as arrows (Overlay::corrections).
  void corrections(const State& s, const std::vector<Vec2>& c, double alpha);
  // A dashed segment.
  void dashed(double x0, double y0, double x1, double y1, double w, Rgba c);
  // Cut links, the sensing ring and a moved goal, over state s.
  void faults(const State& s, const Overlay& o);
  void path_marks(const Overlay& o);
  void carrot_marker(double x, double y, double r, double alpha = 1.0);
  // Event labels in the plot's top-left corner.
  void event_labels(const std::vector<EventRecord>& events, double up_to, std::size_t most);

  // Draws what is queued for the plot, then the time or title line queued in `caption`,
  // the legend, and reads the picture back.
  void finish(const std::string& caption, Image& out);

  Image frame(const State& s, const Overlay& o);

  Image figure(const std::vector<State>& snapshots, const Overlay& o);

  void check_state(const State& s) const;
};

}  // namespace formation::render
