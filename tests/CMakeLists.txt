include(GoogleTest)

# Where tests find real meshes: the project's shared data (never copied into
# the repository) and CGAL's data set unpacked by scripts/setup.sh.
set(LSMAP_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "shared/data folder")
set(LSMAP_CGAL_DATA_DIR "${PROJECT_SOURCE_DIR}/.cache/cgal-data/data/meshes" CACHE PATH "CGAL meshes folder")

add_library(lsmap_test_support STATIC support/test_data.cpp)
target_include_directories(lsmap_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(lsmap_test_support PRIVATE
  LSMAP_SHARED_DATA_DIR="${LSMAP_SHARED_DATA_DIR}"
  LSMAP_CGAL_DATA_DIR="${LSMAP_CGAL_DATA_DIR}"
  LSMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lsmap_test_support PUBLIC lsmap::core GTest::gtest PRIVATE lsmap_build_flags)

# lsmap_add_test(<module> LIBS ...): one executable test_<module> from tests/<module>/*.cpp.
function(lsmap_add_test module)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(test_${module} ${_src})
  target_link_libraries(test_${module} PRIVATE ${T_LIBS} lsmap_test_support GTest::gtest_main lsmap_build_flags)
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endfunction()

lsmap_add_test(core LIBS lsmap::core)
lsmap_add_test(mesh LIBS lsmap::mesh)
if(TARGET lsmap::io)
  lsmap_add_test(io LIBS lsmap::io)
endif()
if(TARGET lsmap::laplacian)
  lsmap_add_test(laplacian LIBS lsmap::laplacian lsmap::io)
endif()
if(TARGET lsmap::solve)
  lsmap_add_test(solve LIBS lsmap::solve lsmap::laplacian lsmap::io)
endif()
if(TARGET lsmap::lsmesh)
  lsmap_add_test(lsmesh LIBS lsmap::lsmesh lsmap::io)
endif()
if(TARGET lsmap::spatial)
  lsmap_add_test(spatial LIBS lsmap::spatial)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/install/CMakeLists.txt)
  add_subdirectory(install)
endif()
