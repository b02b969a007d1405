cmake_minimum_required(VERSION 3.25)
project(formation VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Leader-follower APF formation control on Box2D")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FORMATION_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FORMATION_BUILD_RENDERER "Build the OSMesa renderer: frames, figures, videos" ON)
option(FORMATION_BUILD_BENCHMARKS "Build the Google Benchmark target (run on purpose, never by ctest)" OFF)
option(FORMATION_BUILD_FUZZERS "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)

# Every dependency is a Debian 12 package found through its CMake config.
find_package(box2d 2.4 CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(spectra 1.0 CONFIG REQUIRED)

# The core library: world loading, controller, Box2D adapter, recorders.
add_library(formation_core
  src/world_loader.cpp
  src/world_compiler.cpp
  src/geometry/clearances.cpp
  src/geometry/shape.cpp
  src/geometry/assignment.cpp
  src/geometry/graph.cpp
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
  src/stall.cpp
  src/simulation.cpp
  src/box2d_bodies.cpp
  src/metrics.cpp
  src/output.cpp
  src/run.cpp
  src/sweep.cpp
  src/version.cpp
)
add_library(formation::core ALIAS formation_core)
target_include_directories(formation_core
  PUBLIC  ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formation_core
  PUBLIC  Eigen3::Eigen
  PRIVATE box2d::box2d yaml-cpp nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX Spectra::Spectra)
target_compile_definitions(formation_core PUBLIC FORMATION_VERSION="${PROJECT_VERSION}"
  PRIVATE FORMATION_BOX2D_VERSION="${box2d_VERSION}" FORMATION_YAML_CPP_VERSION="${yaml-cpp_VERSION}")
# Same arithmetic in every build type, so golden hashes hold for Debug and Release alike.
target_compile_options(formation_core PRIVATE -Wall -Wextra -ffp-contract=off)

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
)
if(FORMATION_BUILD_RENDERER)
  target_sources(formation PRIVATE apps/formation/figure.cpp apps/formation/sweep_figure.cpp)
endif()
target_link_libraries(formation PRIVATE formation_core CLI11::CLI11)
target_compile_options(formation PRIVATE -Wall -Wextra)
if(FORMATION_BUILD_RENDERER)
  target_link_libraries(formation PRIVATE formation_render)
  target_compile_definitions(formation PRIVATE FORMATION_HAVE_RENDERER=1)
endif()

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
