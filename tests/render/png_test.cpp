#include "../temp_name_spy.hpp"
#include <formation/render/image.hpp>
#include <formation/run.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_worlds.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>

namespace fs = std::filesystem;
using formation::render::Image;
using formation::render::PngOptions;
using formation::render::RenderError;
using testing::HasSubstr;

namespace {

Image gradient(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &img.rgba[(static_cast<std::size_t>(y) * w + x) * 4];
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y * 13);
      p[2] = static_cast<std::uint8_t>(x ^ y);
      p[3] = static_cast<std::uint8_t>(200 + (x + y) % 50);
    }
  return img;
}

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("formation_png_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Png, RgbRoundTripKeepsColoursAndMakesAlphaOpaque) {
  const fs::path f = temp_dir() / "rgb.png";
  const Image in = gradient(37, 23);
  formation::render::write_png(f.string(), in);
  const Image out = formation::render::read_png(f.string());
  ASSERT_EQ(out.width, 37);
  ASSERT_EQ(out.height, 23);
  for (int y = 0; y < 23; ++y)
    for (int x = 0; x < 37; ++x) {
      const auto a = in.at(x, y), b = out.at(x, y);
      ASSERT_EQ(a[0], b[0]);
      ASSERT_EQ(a[1], b[1]);
      ASSERT_EQ(a[2], b[2]);
      ASSERT_EQ(b[3], 255);
    }
}

TEST(Png, RgbaRoundTripIsExact) {
  const fs::path f = temp_dir() / "rgba.png";
  const Image in = gradient(16, 9);
  PngOptions o;
  o.alpha = true;
  o.compression = 9;
  formation::render::write_png(f.string(), in, o);
  EXPECT_EQ(formation::render::read_png(f.string()).rgba, in.rgba);
}

TEST(Png, EncodingIsDeterministicAndStoresTheDpi) {
  const Image in = gradient(20, 20);
  PngOptions o;
  o.dpi = 300;
  const auto a = formation::render::encode_png(in, o), b = formation::render::encode_png(in, o);
  EXPECT_EQ(a, b);
  const std::string bytes(a.begin(), a.end());
  const std::size_t at = bytes.find("pHYs");
  ASSERT_NE(at, std::string::npos);
  const auto u = [&](std::size_t i) { return static_cast<unsigned char>(bytes[i]); };
  const unsigned ppm = (u(at + 4) << 24) | (u(at + 5) << 16) | (u(at + 6) << 8) | u(at + 7);
  EXPECT_EQ(ppm, 11811u);  // 300 / 0.0254, rounded
}

TEST(Png, BadInputIsAClearError) {
  const fs::path d = temp_dir();
  std::ofstream(d / "not.png") << "hello";
  EXPECT_THROW(formation::render::read_png((d / "not.png").string()), RenderError);
  EXPECT_THROW(formation::render::read_png((d / "missing.png").string()), RenderError);
  try {
    formation::render::write_png((d / "no_such_dir" / "x.png").string(), gradient(4, 4));
    FAIL() << "wrote into a missing folder";
  } catch (const formation::OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write"));
  }
  EXPECT_FALSE(fs::exists(d / "no_such_dir"));
  Image empty;
  EXPECT_THROW(formation::render::encode_png(empty), RenderError);
}

TEST(Png, WriteNeverFollowsAPlantedSymlink) {
  // A link planted at the output's own name is replaced, not written through; and the
  // temporary file is made by mkstemp (O_EXCL at a fresh name), never at a name an
  // attacker could guess and plant first. A writer that opened either name itself fails.
  const auto dir = formation::render::test::fresh("png_symlink");
  std::filesystem::create_directories(dir);
  const auto victim = dir / "victim.txt";
  std::ofstream(victim) << "precious";
  const auto out = dir / "figure.png";
  std::filesystem::create_symlink(victim, out);
  Image img;
  img.width = img.height = 16;
  img.rgba.assign(16 * 16 * 4, 200);
  formation::test::clear_temp_templates();
  formation::render::write_png(out.string(), img);
  const auto templates = formation::test::temp_templates();
  ASSERT_EQ(templates.size(), 1u) << "the PNG was not staged through mkstemp";
  EXPECT_EQ(templates[0], out.string() + ".partial-XXXXXX");
  std::ifstream in(victim);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "precious");
  EXPECT_FALSE(std::filesystem::is_symlink(out));
  EXPECT_EQ(formation::render::read_png(out.string()).width, 16);
}
