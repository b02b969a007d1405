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

# Bare Box2D loops over a run's bodies (bench/end_to_end.py), made by the simulator's own
# src/box2d_bodies.cpp: with Box2D's own profiling timers, as a user's program runs it,
# and with the project's no-ops (src/box2d_timer.cpp). Neither links libformation.
set(_bare_sources bare_box2d.cpp ${PROJECT_SOURCE_DIR}/src/box2d_bodies.cpp)
add_executable(formation_bare_box2d ${_bare_sources})
add_executable(formation_bare_box2d_untimed ${_bare_sources} ${PROJECT_SOURCE_DIR}/src/box2d_timer.cpp)
foreach(bare formation_bare_box2d formation_bare_box2d_untimed)
  target_include_directories(${bare} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(${bare} PRIVATE box2d::box2d nlohmann_json::nlohmann_json Eigen3::Eigen)
endforeach()

# Rooms at scale (docs/performance.md "Rooms"): a warehouse map against discs, and a big map's load.
add_executable(formation_rooms_bench rooms_bench.cpp)
target_link_libraries(formation_rooms_bench PRIVATE formation_core)
target_compile_definitions(formation_rooms_bench PRIVATE FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FORMATION_BINARY="$<TARGET_FILE:formation>")

# The planner alone (docs/performance.md "Paths"): the warehouse at 0.05 m, and the big map.
add_executable(formation_paths_bench paths_bench.cpp)
target_include_directories(formation_paths_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formation_paths_bench PRIVATE formation_core)
target_compile_definitions(formation_paths_bench PRIVATE FORMATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The safety filters against the bare Box2D step (docs/performance.md "Safety filters").
add_executable(formation_safety_bench safety_bench.cpp ${PROJECT_SOURCE_DIR}/src/box2d_bodies.cpp)
target_include_directories(formation_safety_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formation_safety_bench PRIVATE formation_core box2d::box2d)

# Our orca against RVO2 2.0's own doStep (docs/performance.md "Safety filters"), only with
# -DFORMATION_RVO2_SOURCE=DIR, a checkout of RVO2 2.0 the user brings; no test uses it.
set(FORMATION_RVO2_SOURCE "" CACHE PATH "A checkout of RVO2 2.0, for bench/rvo2_bench.cpp (optional)")
if(FORMATION_RVO2_SOURCE)
  file(GLOB _rvo2_sources ${FORMATION_RVO2_SOURCE}/src/*.cc)
  if(NOT _rvo2_sources)
    message(FATAL_ERROR "FORMATION_RVO2_SOURCE=${FORMATION_RVO2_SOURCE} has no src/*.cc: give a checkout of RVO2 2.0")
  endif()
  find_package(OpenMP)
  add_executable(formation_rvo2_bench rvo2_bench.cpp ${_rvo2_sources} ${PROJECT_SOURCE_DIR}/src/box2d_bodies.cpp)
  target_include_directories(formation_rvo2_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${FORMATION_RVO2_SOURCE}/src)
  target_link_libraries(formation_rvo2_bench PRIVATE formation_core box2d::box2d)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(formation_rvo2_bench PRIVATE OpenMP::OpenMP_CXX)  # RVO2's doStep is an OpenMP loop
  endif()
endif()
