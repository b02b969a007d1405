find_package(benchmark CONFIG REQUIRED)

add_executable(formation_bench formation_bench.cpp)
# Reaches into src/ for the bare-Box2D baseline: the same bodies the Simulation builds.
target_include_directories(formation_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formation_bench PRIVATE formation_core box2d::box2d yaml-cpp benchmark::benchmark)
target_compile_definitions(formation_bench PRIVATE FORMATION_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
  FORMATION_BINARY="$<TARGET_FILE:formation>")

if(FORMATION_BUILD_RENDERER)
  add_executable(formation_render_bench render_bench.cpp)
  target_link_libraries(formation_render_bench PRIVATE formation_render benchmark::benchmark)
  target_compile_definitions(formation_render_bench PRIVATE FORMATION_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
endif()
