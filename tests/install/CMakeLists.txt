# Proves the exported package works: install the build tree into a scratch
# prefix, then configure, build and run a tiny consumer that does
# find_package(lsmap) and links lsmap::engine, and maps the repository's
# data/e2 files with map_surfaces() as the README shows.
#
# A sanitized tree (LSMAP_SANITIZE) builds the consumer with the same compiler
# and sanitizer flags: the libraries' Eigen then allocates the way the
# consumer's Eigen frees (Eigen picks its aligned allocator by
# __SANITIZE_ADDRESS__), so the test runs under ASan + UBSan like the rest of
# the suite instead of reporting a mismatched free.
set(_consumer_flags "")
if(LSMAP_SANITIZE)
  set(_consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
endif()
add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
    -DDATA_DIR=${PROJECT_SOURCE_DIR}/data/e2
    -DBUILD_TYPE=$<CONFIG>
    -DCONSUMER_CXX=${CMAKE_CXX_COMPILER}
    "-DCONSUMER_FLAGS=${_consumer_flags}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 600)
