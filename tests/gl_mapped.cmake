# Whether a command maps OSMesa, as the dynamic loader reports it (LD_DEBUG=libs):
#   cmake -DEXPECT=no|yes -P gl_mapped.cmake -- COMMAND ARGS...
# A command that draws nothing must start without OSMesa and LLVM (the drawing module
# is loaded on first use); one that draws must load it, which shows the check sees it.
set(cmd "")
set(seen FALSE)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE 1 ${last})
  if(seen)
    list(APPEND cmd "${CMAKE_ARGV${i}}")
  elseif("${CMAKE_ARGV${i}}" STREQUAL "--")
    set(seen TRUE)
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_DEBUG=libs ${cmd} RESULT_VARIABLE code
                OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "${cmd} failed (${code})")
endif()
string(REGEX MATCH "calling init: [^\n]*libOSMesa[^\n]*" osmesa "${err}")
if(EXPECT STREQUAL "no" AND osmesa)
  message(FATAL_ERROR "${cmd} mapped OSMesa though it draws nothing: ${osmesa}")
endif()
if(EXPECT STREQUAL "yes" AND NOT osmesa)
  message(FATAL_ERROR "${cmd} draws but no OSMesa was seen loading: the check is blind")
endif()
message(STATUS "OSMesa: ${EXPECT} as expected")
