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

# Bare Box2D loops over a run's bodies (bench/end_to_end.py): with Box2D's own profiling
# timers, as a user's program runs it, and with the project's no-ops (src/box2d_timer.cpp).
add_executable(formation_bare_box2d bare_box2d.cpp)
target_link_libraries(formation_bare_box2d PRIVATE box2d::box2d nlohmann_json::nlohmann_json)
add_executable(formation_bare_box2d_untimed bare_box2d.cpp ${PROJECT_SOURCE_DIR}/src/box2d_timer.cpp)
target_link_libraries(formation_bare_box2d_untimed PRIVATE box2d::box2d nlohmann_json::nlohmann_json)
