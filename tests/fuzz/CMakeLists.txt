# libFuzzer targets (clang only). Configure the whole tree with
#   -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined"
# so the libraries are instrumented too; scripts/fuzz.sh does all of it.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FORMATION_BUILD_FUZZERS needs clang (libFuzzer): CXX=clang++")
endif()
foreach(target loader run sweep numbers)
  add_executable(formation_fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(formation_fuzz_${target} PRIVATE formation_core)
  target_compile_options(formation_fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(formation_fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
