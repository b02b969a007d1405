# A controller of your own, built against the installed formation package:
#   cmake -S examples/custom_controller -B build-example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-example
#   PREFIX/bin/formation run --plugin build-example/libpursuit.so examples/custom_controller/pursuit.yaml
cmake_minimum_required(VERSION 3.25)
project(custom_controller LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(formation 0.2 REQUIRED OPTIONAL_COMPONENTS render)

# 1. A plug-in: a shared library that `formation --plugin` loads.
add_library(pursuit MODULE pursuit.cpp pursuit_plugin.cpp)
target_link_libraries(pursuit PRIVATE formation::core)

# 2. A program of your own that links the library and registers the controller itself.
add_executable(run_pursuit pursuit.cpp run_pursuit.cpp)
target_link_libraries(run_pursuit PRIVATE formation::core)
if(TARGET formation::render)
  target_link_libraries(run_pursuit PRIVATE formation::render)
  target_compile_definitions(run_pursuit PRIVATE HAVE_RENDER=1)
endif()
