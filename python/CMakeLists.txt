# The Python module: `import formation` from build/python, or from where
# `cmake --install` puts it (FORMATION_PYTHON_DIR under the prefix).
find_package(pybind11 2.6 CONFIG REQUIRED)  # Debian: pybind11-dev
# pybind11_add_module adds -flto unless CMAKE_INTERPROCEDURAL_OPTIMIZATION is defined. The
# modules are thin bindings over libformation, so LTO buys nothing measurable, while g++
# then links each module in one serial LTRANS job: tens of seconds of a 2-core build.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)

# Debian's python3 reads /usr/lib/python3/dist-packages and /usr/local/lib/python3.X/dist-packages.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_py_dir "lib/python3/dist-packages")
else()
  set(_py_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
endif()
set(FORMATION_PYTHON_DIR "${_py_dir}" CACHE STRING "Where under the install prefix the formation package goes")

pybind11_add_module(formation_python MODULE core.cpp)
set_target_properties(formation_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/formation)
target_link_libraries(formation_python PRIVATE formation_core)
target_compile_options(formation_python PRIVATE -Wall -Wextra)
if(FORMATION_BUILD_RENDERER)
  target_compile_definitions(formation_python PRIVATE FORMATION_HAVE_RENDERER=1)
  # Drawing is a module of its own, imported on first use: `import formation` maps no GL.
  pybind11_add_module(formation_python_render MODULE render.cpp)
  set_target_properties(formation_python_render PROPERTIES OUTPUT_NAME _render
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/formation)
  target_link_libraries(formation_python_render PRIVATE formation_render formation_core)
  target_compile_options(formation_python_render PRIVATE -Wall -Wextra)
endif()
configure_file(formation/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/formation/__init__.py COPYONLY)

file(RELATIVE_PATH _py_rpath "${CMAKE_INSTALL_PREFIX}/${FORMATION_PYTHON_DIR}/formation" "${CMAKE_INSTALL_FULL_LIBDIR}")
set_target_properties(formation_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_py_rpath}")
install(TARGETS formation_python LIBRARY DESTINATION ${FORMATION_PYTHON_DIR}/formation)
if(FORMATION_BUILD_RENDERER)
  set_target_properties(formation_python_render PROPERTIES INSTALL_RPATH "$ORIGIN/${_py_rpath}")
  install(TARGETS formation_python_render LIBRARY DESTINATION ${FORMATION_PYTHON_DIR}/formation)
endif()
install(FILES formation/__init__.py DESTINATION ${FORMATION_PYTHON_DIR}/formation)
