#pragma once
/// @file renderer.hpp
/// Off-screen frames of a world and its states (OSMesa, OpenGL 4.5 core, llvmpipe).
/// The renderer reads a World and States only; it never steps a simulation.
#include <formation/recorder.hpp>
#include <formation/render/image.hpp>
#include <formation/shape.hpp>
#include <formation/state.hpp>
#include <formation/world.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace formation::render {

/// Smallest and largest side of a picture, px.
constexpr int kMinSide = 16;
constexpr int kMaxSide = 8192;

/// What a picture shows, and its size.
struct RenderOptions {
  int width = 1280;   ///< px, 16..8192
  int height = 720;   ///< px, 16..8192
  bool names = false;   ///< robot names beside the robots
  bool trails = true;   ///< each robot's path so far
  bool links = true;    ///< thin lines from the leader to each follower
  bool legend = true;   ///< what each mark means: right of or below the plot, inside it only without room
  /// Each safety filter's correction u - u_hat as an arrow from the robot, 0.5 m per
  /// m/s^2 (docs/safety.md); worlds with a `safety:` filter only.
  bool corrections = false;
  /// Background heat map of the potential U that this robot (an index into
  /// World::robots) would feel at each point, with contour lines; none if empty.
  std::optional<std::size_t> heatmap_robot;
  /// The part of the plane shown, m: {x0, y0, x1, y1} with x0 < x1, y0 < y1. By
  /// default the arena, every body, the goal and the obstacles' influence ranges
  /// (frames and videos, whose run is not known in advance), or for run_figure and
  /// run_panel, with `frame_action`, the action.
  std::optional<std::array<double, 4>> view;
  /// run_figure and run_panel without a `view`: show the action (true: the extent of the
  /// robots' paths, the goal and the obstacles the paths pass, with a 6% margin) or the
  /// whole arena with every body (false, `--view arena`). Frames ignore it.
  bool frame_action = true;
  /// A ring at this robot's sensing range (surface to surface, its `sensing.range` at
  /// the start) around it; none if empty or the range is unlimited.
  std::optional<std::size_t> sensing_ring;
  /// Title above the plot; the world's name if empty.
  std::string title;
  /// Font file for all text; DejaVu Sans by default.
  std::string font;
};

/// What the controller adds to a picture: each robot's slot r_i (a faint ring), the
/// virtual body (virtual_structure), and escape discs. Either pointer may be null.
struct Overlay {
  const Reference* reference = nullptr;
  const std::vector<Obstacle>* virtual_obstacles = nullptr;
  /// Who is in the formation (a frame's state; a figure's last): failed robots get a
  /// cross, the links go from the current leader, cut communication links are dashed.
  const Team* team = nullptr;
  /// A figure's snapshots' teams, one per snapshot, in order (else `team` for all).
  const std::vector<Team>* snapshot_teams = nullptr;
  /// Events to label in the plot's corner: a frame shows those up to its time (the last four), a figure all (up to eight).
  const std::vector<EventRecord>* events = nullptr;
  /// The goal now, when an event has moved it from the world's.
  const Vec2* goal = nullptr;
  /// With RenderOptions::corrections: each robot's safety correction u - u_hat (m/s^2,
  /// docs/safety.md), drawn as an arrow from the robot; a figure's, one vector per snapshot.
  const std::vector<Vec2>* corrections = nullptr;
  const std::vector<std::vector<Vec2>>* snapshot_corrections = nullptr;
  /// The path the leader follows (docs/paths.md), start and goal included, m: drawn
  /// dashed. Null: the world's own (leader's start -> goal.waypoints -> goal), if any.
  const std::vector<Vec2>* path = nullptr;
  /// The carrot the goal term points at, m: a small mark on the path.
  std::optional<Vec2> carrot = std::nullopt;
  /// A figure's snapshots' carrots, one per snapshot, in order (each faded as its snapshot).
  const std::vector<std::optional<Vec2>>* snapshot_carrots = nullptr;
};

/// The heat map's values: log(1 + max(0, U)) at the centre of each cell, U the potential
/// (docs/model.md, m^2/s^2) that RenderOptions::heatmap_robot would feel there, every other
/// body where the state has it, with the team and goal that faults and events have left
/// (Overlay::team, Overlay::goal). Computed on the GPU in single precision, from the same
/// terms as formation::potential; frames colour these values on a fixed scale.
struct HeatMap {
  int width = 0, height = 0;          ///< cells across and up (a cell is about 4 px of the plot)
  std::array<double, 4> area{};       ///< the mapped part of the plane, m: x0, y0, x1, y1
  std::vector<float> value;           ///< width * height values, row by row from the bottom (y0) up
  /// The centre of cell (col, row), m.
  Vec2 cell(int col, int row) const;
};

/// Draws frames of one world. Holds an OpenGL context of its own (made current again
/// by each call that draws); use a Renderer from the thread that made it. `world`
/// must outlive it.
class Renderer {
 public:
  /// Throws RenderOptionError (size out of range, a heat-map robot that does not
  /// exist, a heat map for a controller other than apf, an empty or non-finite view) or RenderError (unusable GALLIUM_DRIVER, no GL context, no font).
  Renderer(const World& world, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Adds a state to the trails; call it with every state, in order, for smooth
  /// trails (points closer than a pixel to the last one are skipped).
  void trace(const State& state);
  /// Adds one point (m) to one robot's trail, as trace(state) does for each robot: for
  /// trails replayed from a recording (run_figure frames the action that way).
  void trace(std::size_t robot, const Vec2& position);
  /// One frame: the trails traced so far and the formation in `state`, with its time,
  /// and the controller's slots and virtual body if `overlay` has them.
  Image frame(const State& state, const Overlay& overlay = {});
  /// A figure: the trails traced so far, and the formation in each snapshot, fading
  /// from the earliest (faint) to the latest (solid), each labelled with its time.
  /// The heat map, if any, is that of the last snapshot; `overlay` (the slots) is drawn
  /// with the last snapshot.
  Image figure(const std::vector<State>& snapshots, const Overlay& overlay = {});

  /// The legend alone, as wide as the picture and centred in it, for a sheet of panels
  /// drawn without their own (formation compare): this world's entries and those of
  /// `others` that it lacks, without the controller's line (each panel names its own).
  /// Throws RenderOptionError when the legend is off or does not fit the picture's
  /// height. Use a Renderer for this alone: it replaces the layout's legend.
  Image legend(const std::vector<const World*>& others = {});

  /// The heat map's values for `state` (see HeatMap), with `overlay`'s team and goal when
  /// it has them (as formation::potential's second form; frames do the same). Throws
  /// RenderOptionError without RenderOptions::heatmap_robot.
  HeatMap heat_map(const State& state, const Overlay& overlay = {});

  /// World point (m) to pixel (column from the left, row from the top, px).
  Vec2 to_pixel(const Vec2& world_point) const;
  /// The part of the plane shown, m: {x0, y0, x1, y1} (the view, widened to the plot's shape).
  std::array<double, 4> shown() const;
  /// Where the last figure() put its time labels, px: {left, top, right, bottom} from the
  /// picture's top-left corner, one per label drawn (a label that fit nowhere has none).
  std::vector<std::array<double, 4>> figure_labels() const;
  /// Name of the OpenGL renderer (such as "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  // Charts (chart.hpp) draw with the same canvas.
  friend Image draw_chart(const std::vector<struct ChartSeries>&, const struct ChartOptions&);
};

}  // namespace formation::render
