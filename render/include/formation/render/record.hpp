#pragma once
/// @file record.hpp
/// Running a world while drawing it: frame sequences, videos, figures.
#include <formation/render/image.hpp>
#include <formation/render/renderer.hpp>
#include <formation/run.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace formation::render {

/// Where the frames of a run go.
struct FrameOutput {
  std::string frames_dir;   ///< PNG frames into this folder; none if empty
  std::string video_path;   ///< an H.264 video through ffmpeg; none if empty
  /// Draw every k-th state (and the last), k >= 1; 0 takes the world's record.every.
  std::int64_t every = 0;
  double fps = 30;          ///< video frame rate, frames/s, > 0
  bool force = false;       ///< replace the frames in a non-empty folder, or an existing video
  int encoder_threads = 2;  ///< PNG encoders working behind the simulation, >= 1
  PngOptions png;
  RenderOptions render;
};

/// What a recorded run produced.
struct Recording {
  Summary summary;
  std::int64_t frames = 0;  ///< frames drawn: steps/k + 1, plus 1 if k does not divide steps
};

/// Runs `world` as formation::run_world does, drawing states 0, k, 2k, ... and the last
/// into frames. Frames and video appear only if the run completes. Throws what
/// run_world throws, RenderError, RenderOptionError and OutputError.
Recording run_recorded(const World& world, const RunOptions& run, const FrameOutput& frames);

/// Runs `world` and draws one figure: every trail, and the formation at each time in
/// `times` (s, 0..duration; rounded to the nearest step), fading from early to late.
/// Times after a run that stopped early (stop_at_goal) show its last state. Empty
/// `times`: five times evenly spread from 0 to when the leader reached the goal (to
/// the end of the run if it never did), each the nearest of about 200 states kept.
/// Throws RenderOptionError for a time outside 0..duration, and what run_world throws.
/// `drawn`, if given, receives the times of the states drawn, s. Without
/// RenderOptions::view the figure frames the action (RenderOptions::frame_action).
/// `shown`, if given, receives the part of the plane drawn, m: {x0, y0, x1, y1};
/// `labels` where the time labels went (Renderer::figure_labels).
Image run_figure(const World& world, const std::vector<double>& times, const RenderOptions& options,
                 const RunOptions& run = {}, Summary* summary = nullptr, std::vector<double>* drawn = nullptr,
                 std::array<double, 4>* shown = nullptr, std::vector<std::array<double, 4>>* labels = nullptr);

/// Runs `world` and draws one panel of a comparison (formation compare): every trail,
/// and at the end the formation, its slots and the virtual body, framed as run_figure
/// frames. Throws what run_figure throws.
Image run_panel(const World& world, const RenderOptions& options, const RunOptions& run = {},
                Summary* summary = nullptr, std::array<double, 4>* shown = nullptr);

}  // namespace formation::render
