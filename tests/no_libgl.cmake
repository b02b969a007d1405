# Fails if the binary after "--" loads libGL: with -lGL next to -lOSMesa every frame
# comes out blank, without a GL error. cmake -P no_libgl.cmake -- BINARY
math(EXPR last "${CMAKE_ARGC} - 1")
set(binary "${CMAKE_ARGV${last}}")
execute_process(COMMAND ldd ${binary} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "ldd ${binary} failed: ${err}")
endif()
if(out MATCHES "libGL\\.so" OR out MATCHES "libGLX")
  message(FATAL_ERROR "${binary} links libGL next to OSMesa:\n${out}")
endif()
if(NOT out MATCHES "libOSMesa\\.so")
  message(FATAL_ERROR "${binary} does not link libOSMesa:\n${out}")
endif()
