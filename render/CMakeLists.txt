# The renderer: OSMesa (no libGL, ever), FreeType with DejaVu Sans, libpng.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)  # Debian: libosmesa6-dev; no CMake config
find_package(Freetype REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_file(FORMATION_FONT DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu
          DOC "Font for all text in frames (Debian: fonts-dejavu-core)" REQUIRED)

add_library(formation_render
  src/gl_context.cpp
  src/layout.cpp
  src/png.cpp
  src/frame_sequence.cpp
  src/record.cpp
  src/renderer.cpp
  src/draw.cpp
  src/scene.cpp
  src/heatmap.cpp
  src/text.cpp
  src/chart.cpp
)
add_library(formation::render ALIAS formation_render)
target_include_directories(formation_render
  PUBLIC  ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formation_render
  PUBLIC  formation_core
  PRIVATE PkgConfig::OSMESA Freetype::Freetype PNG::PNG Threads::Threads OpenMP::OpenMP_CXX)
target_compile_definitions(formation_render PRIVATE FORMATION_FONT_PATH="${FORMATION_FONT}")
target_compile_options(formation_render PRIVATE -Wall -Wextra)
