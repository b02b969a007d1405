#include "gl.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

using formation::render::RenderError;
using testing::HasSubstr;

TEST(GlContext, CoreProfile45IsAvailable) {
  formation::render::detail::GlContext gl;
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  EXPECT_GE(major * 10 + minor, 45);
}

TEST(GlContext, NoContextIsAClearError) {
  // No OSMesa driver offers OpenGL 9.9: context creation fails, and says so.
  try {
    formation::render::detail::GlContext gl(9, 9);
    FAIL() << "made a GL 9.9 context";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot create an OpenGL 9.9 core context"));
  }
}
