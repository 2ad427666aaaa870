include(GoogleTest)

# Where tests find real meshes: the project's shared data (never copied into
# the repository) and CGAL's data set unpacked by scripts/setup.sh.
set(LSMAP_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "shared/data folder")
set(LSMAP_CGAL_DATA_DIR "${PROJECT_SOURCE_DIR}/.cache/cgal-data/data/meshes" CACHE PATH "CGAL meshes folder")

add_library(lsmap_test_support STATIC support/test_data.cpp support/generated_meshes.cpp)
target_include_directories(lsmap_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(lsmap_test_support PRIVATE
  LSMAP_SHARED_DATA_DIR="${LSMAP_SHARED_DATA_DIR}"
  LSMAP_CGAL_DATA_DIR="${LSMAP_CGAL_DATA_DIR}"
  LSMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lsmap_test_support PUBLIC lsmap::mesh GTest::gtest PRIVATE lsmap_build_flags)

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
lsmap_add_test(mesh LIBS lsmap::mesh lsmap::io)
lsmap_add_test(io LIBS lsmap::io)
lsmap_add_test(laplacian LIBS lsmap::laplacian lsmap::io)
lsmap_add_test(solve LIBS lsmap::solve lsmap::laplacian lsmap::io)
lsmap_add_test(lsmesh LIBS lsmap::lsmesh lsmap::io)
lsmap_add_test(spatial LIBS lsmap::spatial)
lsmap_add_test(metrics LIBS lsmap::metrics lsmap::spatial lsmap::io)
lsmap_add_test(landmarks LIBS lsmap::landmarks lsmap::spatial lsmap::io)
lsmap_add_test(render LIBS lsmap::render lsmap::io)
lsmap_add_test(tools LIBS lsmap_cli_files lsmap::engine)
add_subdirectory(cli)
add_subdirectory(pick)
add_subdirectory(install)
lsmap_add_test(enrich LIBS lsmap::enrich lsmap::io)
lsmap_add_test(pairing LIBS lsmap::pairing lsmap::metrics lsmap::io)
lsmap_add_test(register LIBS lsmap::register lsmap::lsmesh)
lsmap_add_test(pipeline LIBS lsmap::pipeline lsmap::io lsmap::landmarks)
lsmap_add_test(transfer LIBS lsmap::transfer lsmap::pipeline lsmap::io lsmap::metrics)
add_test(NAME cli.transfer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/transfer/transfer_cli_test.sh $<TARGET_FILE:lsmap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.transfer PROPERTIES LABELS "cli;transfer" TIMEOUT 300)

# The floors of docs/architecture.md: scripts/check_layers.py must refuse planted violations.
add_test(NAME layers.check_script
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layers.check_script PROPERTIES LABELS layers)
