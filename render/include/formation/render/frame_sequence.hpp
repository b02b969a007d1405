#pragma once
/// @file frame_sequence.hpp
/// Numbered PNG frames and an ffmpeg video, written behind the simulation's back:
/// frames are encoded on worker threads, and nothing appears until commit().
#include <formation/render/image.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace formation::render {

/// Writes DIR/frame_000000.png, frame_000001.png, ... numbered without gaps in the
/// order pushed. Frames are encoded by worker threads into a hidden folder beside DIR
/// and moved into DIR by commit(); a sequence destroyed before that leaves nothing.
class FrameSequence {
 public:
  /// Checks DIR (a non-empty DIR is refused without `force`; throws formation::OutputError).
  /// `threads` >= 1 encoders; push() blocks while 2 * threads frames wait.
  FrameSequence(const std::string& dir, bool force, const PngOptions& png = {}, int threads = 2);
  ~FrameSequence();
  FrameSequence(const FrameSequence&) = delete;
  FrameSequence& operator=(const FrameSequence&) = delete;

  /// Queues the next frame. Throws formation::OutputError if an earlier frame could not be written.
  void push(Image frame);
  /// Frames pushed so far.
  std::int64_t count() const;
  /// A file to put into DIR beside the frames at commit (such as an index), replacing
  /// one of that name.
  void add_file(const std::string& name, const std::string& contents);
  /// Waits for every frame and writes the added files, all aside: what can fail does so
  /// here, before DIR is touched. Throws formation::OutputError. commit() calls it if
  /// it was not called.
  void prepare();
  /// Removes DIR's old frame_*.png (with `force`) and moves the new ones in. Throws
  /// formation::OutputError.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The ffmpeg on PATH, or "" if there is none.
std::string find_ffmpeg();

/// An H.264 video (yuv420p, any player) fed frame by frame to ffmpeg through a pipe,
/// from a thread of its own. Written aside and renamed into place by commit().
class VideoWriter {
 public:
  /// Starts ffmpeg. Throws RenderError if ffmpeg is not installed or cannot start, and
  /// formation::OutputError if `path` exists without `force`.
  VideoWriter(const std::string& path, int width, int height, double fps, bool force);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Queues the next frame (blocks while a few frames wait). Throws formation::OutputError
  /// if ffmpeg stopped taking frames.
  void push(Image frame);
  /// Finishes the file aside: waits for ffmpeg. Throws formation::OutputError if it
  /// failed to write it. commit() calls it if it was not called.
  void prepare();
  /// Moves the finished file to its path. Throws formation::OutputError.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formation::render
