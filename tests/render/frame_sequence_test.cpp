#include <formation/render/frame_sequence.hpp>
#include <formation/run.hpp>

#include "test_worlds.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;
using formation::OutputError;
using formation::render::FrameSequence;
using formation::render::Image;
using formation::render::RenderError;
using formation::render::VideoWriter;
using formation::render::test::entries;
using formation::render::test::fresh;
using testing::HasSubstr;

namespace {

Image solid(int w, int h, std::uint8_t v) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(static_cast<std::size_t>(w) * h * 4, v);
  return img;
}

}  // namespace

TEST(FrameSequence, WritesNumberedFramesOnlyOnCommit) {
  const fs::path d = fresh("commit") / "frames";
  {
    FrameSequence seq(d.string(), false);
    for (int k = 0; k < 5; ++k) seq.push(solid(20, 10, static_cast<std::uint8_t>(k * 40)));
    EXPECT_EQ(seq.count(), 5);
    EXPECT_FALSE(fs::exists(d)) << "nothing in place before commit";
    seq.commit();
  }
  EXPECT_THAT(entries(d), testing::ElementsAre("frame_000000.png", "frame_000001.png", "frame_000002.png",
                                               "frame_000003.png", "frame_000004.png"));
  // In the order pushed.
  for (int k = 0; k < 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    const Image img = formation::render::read_png((d / name).string());
    EXPECT_EQ(img.width, 20);
    EXPECT_EQ(img.at(3, 3)[0], k * 40);
  }
  EXPECT_THAT(entries(d.parent_path()), testing::ElementsAre("frames")) << "the staging folder is gone";
}

TEST(FrameSequence, LeavesNothingWithoutCommit) {
  const fs::path root = fresh("abandon");
  const fs::path d = root / "a" / "frames";
  {
    FrameSequence seq(d.string(), false);
    seq.push(solid(20, 10, 1));
    seq.push(solid(20, 10, 2));
  }
  EXPECT_FALSE(fs::exists(root / "a")) << "neither the frames nor the folders made for them remain";
}

TEST(FrameSequence, RefusesANonEmptyFolderWithoutForce) {
  const fs::path d = fresh("nonempty");
  fs::create_directories(d);
  std::ofstream(d / "notes.txt") << "mine\n";
  try {
    FrameSequence seq(d.string(), false);
    FAIL() << "accepted a non-empty folder";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not empty; pass --force"));
  }
  EXPECT_THAT(entries(d), testing::ElementsAre("notes.txt"));
}

TEST(FrameSequence, ForceReplacesOldFramesAndKeepsOtherFiles) {
  const fs::path d = fresh("force");
  fs::create_directories(d);
  std::ofstream(d / "notes.txt") << "mine\n";
  std::ofstream(d / "frame_000009.png") << "stale";
  FrameSequence seq(d.string(), true);
  seq.push(solid(16, 16, 7));
  seq.commit();
  EXPECT_THAT(entries(d), testing::ElementsAre("frame_000000.png", "notes.txt"));
}

TEST(FrameSequence, AFailedWriteIsReported) {
  const fs::path d = fresh("fail") / "frames";
  FrameSequence seq(d.string(), false);
  seq.push(solid(16, 16, 1));
  // Replace the staging folder, under the workers, by a file of the same name.
  std::vector<fs::path> staged;
  for (const auto& e : fs::directory_iterator(d.parent_path())) staged.push_back(e.path());
  ASSERT_EQ(staged.size(), 1u);
  std::error_code ec;
  for (int tries = 0; tries < 100 && fs::exists(staged[0]); ++tries) fs::remove_all(staged[0], ec);
  std::ofstream(staged[0]) << "in the way\n";
  EXPECT_THROW(
      {
        for (int k = 0; k < 50; ++k) seq.push(solid(16, 16, 1));
        seq.commit();
      },
      OutputError);
}

TEST(VideoWriter, WithoutFfmpegSaysSo) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", "/nonexistent", 1);
  try {
    VideoWriter v((fresh("novideo").string() + ".mp4"), 32, 32, 30, false);
    ADD_FAILURE() << "started without ffmpeg";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs ffmpeg, which is not on PATH"));
  }
  ::setenv("PATH", saved.c_str(), 1);
}

TEST(VideoWriter, EncodesEveryFrame) {
  if (formation::render::find_ffmpeg().empty()) GTEST_SKIP() << "ffmpeg is not installed";
  const fs::path d = fresh("video");
  fs::create_directories(d);
  const fs::path f = d / "clip.mp4";
  {
    VideoWriter v(f.string(), 64, 48, 10, false);
    for (int k = 0; k < 12; ++k) v.push(solid(64, 48, static_cast<std::uint8_t>(k * 20)));
    EXPECT_FALSE(fs::exists(f));
    v.commit();
  }
  ASSERT_TRUE(fs::exists(f));
  EXPECT_THAT(entries(d), testing::ElementsAre("clip.mp4"));
  // ffprobe comes with ffmpeg: a file it cannot read fails the test (before, a corrupt
  // video passed whenever ffprobe failed on it).
  const std::string probe = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                            "-of csv=p=0 " + f.string() + " > " + (d / "n.txt").string();
  ASSERT_EQ(std::system(probe.c_str()), 0) << "ffprobe cannot read " << f;
  std::ifstream in(d / "n.txt");
  int n = 0;
  in >> n;
  EXPECT_EQ(n, 12);
}

// The names the writers used before (with this process's id) are predictable: a link
// planted there must not receive the frames or the video. The writers now make fresh
// names with mkdtemp and mkstemps, and ffmpeg writes its file through a descriptor.
TEST(FrameSequence, NeverWritesThroughALinkPlantedAtAStagingName) {
  const fs::path d = fresh("planted_frames");
  // The victim holds a file of a frame's name: a writer that goes through the link meets
  // it (and, before, stopped with "cannot write"); one that never goes there does not.
  fs::create_directories(d / "victim");
  std::ofstream(d / "victim" / "frame_000000.png") << "precious\n";
  fs::create_directory_symlink(d / "victim", d / (".frames.frames-partial-" + std::to_string(::getpid())));
  {
    FrameSequence seq((d / "frames").string(), false, {}, 1);
    seq.push(solid(8, 8, 10));
    seq.push(solid(8, 8, 20));
    EXPECT_NO_THROW(seq.commit()) << "the frames went through the planted link";
  }
  EXPECT_THAT(entries(d / "victim"), testing::ElementsAre("frame_000000.png"));
  std::ifstream precious(d / "victim" / "frame_000000.png");
  std::string text;
  std::getline(precious, text);
  EXPECT_EQ(text, "precious");
  EXPECT_THAT(entries(d / "frames"), testing::ElementsAre("frame_000000.png", "frame_000001.png"));
}

TEST(VideoWriter, NeverWritesThroughALinkPlantedAtATemporaryName) {
  if (formation::render::find_ffmpeg().empty()) GTEST_SKIP() << "ffmpeg is not installed";
  const fs::path d = fresh("planted_video");
  fs::create_directories(d);
  std::ofstream(d / "victim.txt") << "precious\n";
  fs::create_symlink(d / "victim.txt", d / (".clip.partial-" + std::to_string(::getpid()) + ".mp4"));
  {
    VideoWriter v((d / "clip.mp4").string(), 64, 48, 10, false);
    for (int k = 0; k < 3; ++k) v.push(solid(64, 48, static_cast<std::uint8_t>(k * 60)));
    v.commit();
  }
  std::ifstream victim(d / "victim.txt");
  std::string text;
  std::getline(victim, text);
  EXPECT_EQ(text, "precious") << "ffmpeg wrote through the planted link";
  const std::string probe = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                            "-of csv=p=0 " + (d / "clip.mp4").string() + " > " + (d / "n.txt").string();
  ASSERT_EQ(std::system(probe.c_str()), 0);
  std::ifstream in(d / "n.txt");
  int n = 0;
  in >> n;
  EXPECT_EQ(n, 3);
}

TEST(VideoWriter, AbandonedVideoLeavesNothing) {
  if (formation::render::find_ffmpeg().empty()) GTEST_SKIP() << "ffmpeg is not installed";
  const fs::path d = fresh("video_abandon");
  fs::create_directories(d);
  {
    VideoWriter v((d / "clip.mp4").string(), 64, 48, 10, false);
    v.push(solid(64, 48, 1));
  }
  EXPECT_TRUE(entries(d).empty());
}
