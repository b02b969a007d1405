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
  const std::string probe = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                            "-of csv=p=0 " + f.string() + " > " + (d / "n.txt").string();
  if (std::system(probe.c_str()) == 0) {
    std::ifstream in(d / "n.txt");
    int n = 0;
    in >> n;
    EXPECT_EQ(n, 12);
  }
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
