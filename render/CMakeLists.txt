# The renderer: OSMesa (no libGL, ever), FreeType with DejaVu Sans, libpng.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)  # Debian: libosmesa6-dev; no CMake config
find_package(Freetype REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_file(FORMATION_FONT DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu
          DOC "Font for all text in frames (Debian: fonts-dejavu-core)" REQUIRED)

# The heat-map shader evaluates the controller's own potential terms: the file is
# C++ and GLSL at once, embedded here as the shader's source (re-read when it changes).
set(potential_glsl ${PROJECT_SOURCE_DIR}/src/control/potential_terms.glsl)
file(READ ${potential_glsl} FORMATION_POTENTIAL_GLSL)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${potential_glsl})
configure_file(src/potential_glsl.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/potential_glsl.hpp @ONLY)

add_library(formation_render SHARED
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
set_target_properties(formation_render PROPERTIES OUTPUT_NAME formation_render VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} EXPORT_NAME render)
target_include_directories(formation_render
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated
          ${PROJECT_SOURCE_DIR}/src)  # file_mode.hpp, shared with the core's writers
target_link_libraries(formation_render
  PUBLIC  formation_core
  PRIVATE PkgConfig::OSMESA Freetype::Freetype PNG::PNG Threads::Threads)
target_compile_definitions(formation_render PRIVATE FORMATION_FONT_PATH="${FORMATION_FONT}")
target_compile_options(formation_render PRIVATE -Wall -Wextra)

install(TARGETS formation_render EXPORT formation-render-targets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/formation/render DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/formation)
install(EXPORT formation-render-targets NAMESPACE formation:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/formation)
