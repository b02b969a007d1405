cmake_minimum_required(VERSION 3.25)
project(formation VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Multi-robot formation control on Box2D: six strategies, robot models, rooms, safety filters")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FORMATION_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FORMATION_BUILD_RENDERER "Build the OSMesa renderer: frames, figures, videos" ON)
option(FORMATION_BUILD_BENCHMARKS "Build the Google Benchmark target (run on purpose, never by ctest)" OFF)
option(FORMATION_BUILD_PYTHON "Build the Python module (pybind11, NumPy)" ON)
option(FORMATION_BUILD_FUZZERS "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# Shared libraries: a plug-in loaded by `formation --plugin` and the program that loads it
# must share one controller registry (plugin.hpp).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
file(RELATIVE_PATH _formation_rpath "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/${_formation_rpath}")

# Every dependency is a Debian 12 package found through its CMake config.
find_package(box2d 2.4 CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(spectra 1.0 CONFIG REQUIRED)
find_package(PNG REQUIRED)
# Student's t quantile for sweep statistics (header-only Boost.Math: libboost-math-dev).
find_package(Boost 1.74 REQUIRED)
# MCAP logs: zstd chunks (libzstd-dev) and CRC-32 (zlib).
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

# The core library: world loading, controller, Box2D adapter, recorders.
add_library(formation_core SHARED
  src/names.cpp
  src/world_loader.cpp
  src/loader/model_block.cpp
  src/loader/expect_block.cpp
  src/loader/shape_block.cpp
  src/loader/map_block.cpp
  src/loader/safety_block.cpp
  src/loader/path_block.cpp
  src/loader/schema.cpp
  src/world_compiler.cpp
  src/geometry/clearances.cpp
  src/geometry/shape.cpp
  src/geometry/assignment.cpp
  src/geometry/graph.cpp
  src/geometry/polygon.cpp
  src/geometry/occupancy.cpp
  src/plan/grid.cpp
  src/plan/astar.cpp
  src/plan/planner.cpp
  src/plan/path.cpp
  src/plan/run_path.cpp
  src/control/network.cpp
  src/control/sensing.cpp
  src/control/team.cpp
  src/control/registry.cpp
  src/control/apf_terms.cpp
  src/control/apf.cpp
  src/control/leader_follower.cpp
  src/control/virtual_structure.cpp
  src/control/consensus.cpp
  src/control/distance.cpp
  src/control/behavior.cpp
  src/control/plugin.cpp
  src/stall.cpp
  src/escape.cpp
  src/simulation.cpp
  src/robots/registry.cpp
  src/robots/control_point.cpp
  src/robots/double_integrator.cpp
  src/robots/unicycle.cpp
  src/robots/differential_drive.cpp
  src/box2d_bodies.cpp
  src/metrics.cpp
  src/output.cpp
  src/run.cpp
  src/run_json.cpp
  src/safety/lp.cpp
  src/safety/cbf.cpp
  src/safety/orca.cpp
  src/safety/filter.cpp
  src/stats/describe.cpp
  src/sweep_report.cpp
  src/mcap/writer.cpp
  src/mcap/schemas.cpp
  src/mcap/export.cpp
  src/sweep.cpp
  src/version.cpp
  src/parallel.cpp
  src/box2d_timer.cpp
)
add_library(formation::core ALIAS formation_core)
# Every file includes Eigen, and most nlohmann_json or yaml-cpp: compiled in batches of
# seven, those headers are parsed four times instead of 28, which takes a third off the
# 2-core build (docs/performance.md). The arithmetic is the same as file by file
# (-ffp-contract=off, no fast-math), so every golden hash holds.
set_target_properties(formation_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)
# Its Impl holds a type of its own anonymous namespace, which g++ flags inside a batch.
set_source_files_properties(src/simulation.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
set_target_properties(formation_core PROPERTIES OUTPUT_NAME formation VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} EXPORT_NAME core)
target_include_directories(formation_core
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formation_core
  PUBLIC  Eigen3::Eigen
  PRIVATE box2d::box2d yaml-cpp nlohmann_json::nlohmann_json Threads::Threads Spectra::Spectra PNG::PNG Boost::headers ZLIB::ZLIB PkgConfig::ZSTD
          ${CMAKE_DL_LIBS})
target_compile_definitions(formation_core PRIVATE FORMATION_VERSION="${PROJECT_VERSION}"
  FORMATION_BOX2D_VERSION="${box2d_VERSION}" FORMATION_YAML_CPP_VERSION="${yaml-cpp_VERSION}")
# Same arithmetic in every build type, so golden hashes hold for Debug and Release alike.
target_compile_options(formation_core PRIVATE -Wall -Wextra -ffp-contract=off)
# Calls inside the library stay direct (and inlinable), as in a static one.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(formation_core PRIVATE -fno-semantic-interposition)
endif()

# Separate and optional: reads worlds and states, never steps them.
if(FORMATION_BUILD_RENDERER)
  add_subdirectory(render)
endif()

# The command line sits above the libraries: one file per subcommand.
add_executable(formation
  apps/formation/main.cpp
  apps/formation/common.cpp
  apps/formation/run.cpp
  apps/formation/sweep.cpp
  apps/formation/check.cpp
  apps/formation/validate.cpp
  apps/formation/compare.cpp
  apps/formation/view.cpp
  apps/formation/view_page.cpp
  apps/formation/export.cpp
)
# formation view's page carries its script and style (apps/formation/view/), embedded here.
set(_view_assets ${CMAKE_CURRENT_BINARY_DIR}/generated/view_assets.hpp)
add_custom_command(
  OUTPUT ${_view_assets}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_view_assets} -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/apps/formation/view/viewer.js
          -DSTYLE=${CMAKE_CURRENT_SOURCE_DIR}/apps/formation/view/viewer.css -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_view.cmake
  DEPENDS apps/formation/view/viewer.js apps/formation/view/viewer.css cmake/embed_view.cmake
  COMMENT "Embedding the view page's script and style")
target_sources(formation PRIVATE ${_view_assets})
target_include_directories(formation PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_source_files_properties(apps/formation/view_page.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(formation PRIVATE formation_core CLI11::CLI11 nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_options(formation PRIVATE -Wall -Wextra)
# CLI11 (2.1, header-only) costs about 5 s of compiling in every file that includes it:
# two unity batches compile it twice instead of ten times, one batch per core.
set_target_properties(formation PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
if(FORMATION_BUILD_RENDERER)
  # What the command draws is a module loaded on first use (draw.hpp), so a command that
  # draws nothing starts without OSMesa, LLVM and FreeType.
  add_library(formation_draw MODULE apps/formation/draw_module.cpp apps/formation/sweep_figure.cpp)
  set_target_properties(formation_draw PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(formation_draw PRIVATE formation_render formation_core CLI11::CLI11)
  target_compile_definitions(formation_draw PRIVATE FORMATION_HAVE_RENDERER=1)
  target_compile_options(formation_draw PRIVATE -Wall -Wextra)
  set_target_properties(formation_draw PROPERTIES UNITY_BUILD ON)  # both files include CLI11
  target_sources(formation PRIVATE apps/formation/figure.cpp apps/formation/plot.cpp apps/formation/draw_loader.cpp)
  file(RELATIVE_PATH _formation_draw_rel "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}/formation")
  target_compile_definitions(formation PRIVATE FORMATION_HAVE_RENDERER=1 FORMATION_DRAW_RELATIVE="${_formation_draw_rel}")
  add_dependencies(formation formation_draw)
  file(RELATIVE_PATH _formation_draw_rpath "${CMAKE_INSTALL_FULL_LIBDIR}/formation" "${CMAKE_INSTALL_FULL_LIBDIR}")
  set_target_properties(formation_draw PROPERTIES INSTALL_RPATH "$ORIGIN/${_formation_draw_rpath}")
  install(TARGETS formation_draw LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/formation)
endif()

if(FORMATION_BUILD_PYTHON)
  # Debian's python3 (with python3-numpy and python3-pytest), not one earlier on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  add_subdirectory(python)
endif()

# `cmake --install build --prefix P`: headers, libraries, the command, and a CMake package
# (find_package(formation 0.2 [COMPONENTS render])).
install(TARGETS formation_core EXPORT formation-targets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/formation DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS formation RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(FORMATION_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/formation)
install(EXPORT formation-targets NAMESPACE formation:: DESTINATION ${FORMATION_CMAKE_DIR})
configure_package_config_file(cmake/formationConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/formationConfig.cmake
                              INSTALL_DESTINATION ${FORMATION_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/formationConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/formationConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/formationConfigVersion.cmake
        DESTINATION ${FORMATION_CMAKE_DIR})

if(FORMATION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FORMATION_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(FORMATION_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
