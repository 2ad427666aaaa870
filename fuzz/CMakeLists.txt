# libFuzzer harnesses for the input parsers (built only with -DLSMAP_FUZZ=ON, by
# clang; see scripts/fuzz.sh). The engine is instrumented for coverage
# (-fsanitize=fuzzer-no-link) and, through LSMAP_SANITIZE, for ASan + UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LSMAP_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is part of clang")
endif()
if(NOT LSMAP_SANITIZE)
  message(FATAL_ERROR "LSMAP_FUZZ needs -DLSMAP_SANITIZE=ON (fuzzing without ASan/UBSan misses most bugs)")
endif()

# Coverage instrumentation for every lsmap target (they all link lsmap_build_flags).
target_compile_options(lsmap_build_flags INTERFACE -fsanitize=fuzzer-no-link)

# lsmap_add_fuzzer(name LIBS ...): executable fuzz_<name> from fuzz_<name>.cpp.
function(lsmap_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} lsmap_build_flags)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY LSMAP_FUZZERS fuzz_${name})
endfunction()

foreach(fmt obj off ply stl)
  lsmap_add_fuzzer(${fmt} LIBS lsmap::io)
endforeach()
lsmap_add_fuzzer(landmarks_csv LIBS lsmap::landmarks)
lsmap_add_fuzzer(landmarks_json LIBS lsmap::landmarks)
lsmap_add_fuzzer(picked_points LIBS lsmap::landmarks)
lsmap_add_fuzzer(dense_map LIBS lsmap::metrics)

get_property(_fuzzers GLOBAL PROPERTY LSMAP_FUZZERS)
add_custom_target(fuzzers DEPENDS ${_fuzzers})
