include(GoogleTest)

# Where tests find real meshes: the external corpus (data/MANIFEST.md; never
# copied into the repository; LSMAP_TEST_DATA overrides this default at run
# time) and CGAL's data set unpacked by scripts/setup.sh.
set(LSMAP_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
  "corpus folder (default for LSMAP_TEST_DATA)")
set(LSMAP_CGAL_DATA_DIR "${PROJECT_SOURCE_DIR}/.cache/cgal-data/data/meshes" CACHE PATH "CGAL meshes folder")

add_library(lsmap_test_support STATIC support/test_data.cpp support/generated_meshes.cpp)
target_include_directories(lsmap_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(lsmap_test_support PRIVATE
  LSMAP_SHARED_DATA_DIR="${LSMAP_SHARED_DATA_DIR}"
  LSMAP_CGAL_DATA_DIR="${LSMAP_CGAL_DATA_DIR}"
  LSMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lsmap_test_support PUBLIC lsmap::mesh GTest::gtest PRIVATE lsmap_build_flags)

# lsmap_add_test(<module> LIBS ... [CORPUS filter]): one executable test_<module>
# from tests/<module>/*.cpp. CORPUS is the GoogleTest filter ("Suite.Test:Suite.*")
# of the tests that read the external corpus: they get the label `corpus` (and
# skip without it, LSMAP_REQUIRE_CORPUS()); the others run with
# LSMAP_TEST_NOT_CORPUS=1, under which reading the corpus fails the test.
function(lsmap_add_test module)
  cmake_parse_arguments(T "" "CORPUS" "LIBS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(test_${module} ${_src})
  target_link_libraries(test_${module} PRIVATE ${T_LIBS} lsmap_test_support GTest::gtest_main lsmap_build_flags)
  if(T_CORPUS)
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 TEST_FILTER "${T_CORPUS}"
      TEST_LIST test_${module}_corpus PROPERTIES LABELS ${module})
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${T_CORPUS}"
      PROPERTIES LABELS ${module} ENVIRONMENT LSMAP_TEST_NOT_CORPUS=1)
    # A second label cannot pass through gtest_discover_tests (it splits lists),
    # so a CTest include file, read after the discovered tests, adds `corpus`.
    set(_labels "${CMAKE_CURRENT_BINARY_DIR}/test_${module}_corpus_labels.cmake")
    file(WRITE "${_labels}" "foreach(t IN LISTS test_${module}_corpus)\n"
      "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${module};corpus\")\n"
      "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_labels}")
  else()
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS ${module} ENVIRONMENT LSMAP_TEST_NOT_CORPUS=1)
  endif()
endfunction()

lsmap_add_test(core LIBS lsmap::core)
lsmap_add_test(mesh LIBS lsmap::mesh lsmap::io CORPUS
  "TopologyReal.GenusMeshes:TopologyReal.BunnyHasFiveHolesAndUnreferencedVertices:TopologyReal.PaperCowHasOnePinchVertex:TopologyReal.ShrecShape19HasTwoComponents:TopologyReal.HoledMeshes:TopologyReal.DefectiveMeshes")
lsmap_add_test(io LIBS lsmap::io CORPUS
  "RealData.HorseBinaryLittleEndianPly:RealData.CowObj:RealData.BunnyKeepsUnreferencedVertices:RealData.CamelheadOffWithCrlf:RealData.SumnerObjWithPerVertexNormals:RealData.CubeObjWithCornerUvsAndFaceNormals:RoundTrip.RealMeshThroughEveryWriter:Malformed.TruncatedBinaryPly")
lsmap_add_test(laplacian LIBS lsmap::laplacian lsmap::io)
lsmap_add_test(solve LIBS lsmap::solve lsmap::laplacian lsmap::io CORPUS "RealMesh.Cow*")
lsmap_add_test(lsmesh LIBS lsmap::lsmesh lsmap::io)
lsmap_add_test(spatial LIBS lsmap::spatial)
lsmap_add_test(metrics LIBS lsmap::metrics lsmap::spatial lsmap::io CORPUS
  "GroundTruthMapError.IdentityOnToscaCat:DenseMap.Shrec19OneBasedGroundTruth:DenseMap.PyfmLionToCatIsZeroBased")
lsmap_add_test(landmarks LIBS lsmap::landmarks lsmap::landmark_files lsmap::spatial lsmap::io CORPUS
  "ValidateLandmarks.RealMarkerFilesOnTheirMeshes:LandmarkCsv.HorseCamelConsWithCountLine:LandmarkCsv.CatLionMarkersWithComments:LandmarkCsv.PyfmLandmarksSpaceSeparated")
lsmap_add_test(render LIBS lsmap::render lsmap::io nlohmann_json::nlohmann_json)
lsmap_add_test(tools LIBS lsmap_cli_files lsmap::engine)
add_subdirectory(cli)
add_subdirectory(pick)
add_subdirectory(install)
lsmap_add_test(enrich LIBS lsmap::enrich lsmap::io)
lsmap_add_test(pairing LIBS lsmap::pairing lsmap::metrics lsmap::io CORPUS
  "PairGuard.ToscaCatAcceptsGroundTruthAndRejectsSwappedLegs")
lsmap_add_test(register LIBS lsmap::register lsmap::lsmesh)
lsmap_add_test(pipeline LIBS lsmap::pipeline lsmap::io lsmap::landmarks CORPUS
  "RegistrationStage.RegistrationBeatsLandmarksOnlyAndUnfoldsOnAGroundTruthPair:RegistrationStage.CowBullKeepsBothSidesFromTheLandmarksStart")
lsmap_add_test(transfer LIBS lsmap::transfer lsmap::pipeline lsmap::io lsmap::metrics)
add_test(NAME cli.transfer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/transfer/transfer_cli_test.sh $<TARGET_FILE:lsmap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.transfer PROPERTIES LABELS "cli;transfer" TIMEOUT 300)

# A clone without the corpus: corpus tests skip (naming LSMAP_TEST_DATA), they do not fail.
add_test(NAME support.no_corpus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/no_corpus_test.sh $<TARGET_FILE:test_io>
      $<TARGET_FILE:test_solve> ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_test.sh $<TARGET_FILE:lsmap>
      ${LSMAP_CGAL_DATA_DIR})
set_tests_properties(support.no_corpus PROPERTIES LABELS "support" TIMEOUT 120)

# The floors of docs/architecture.md: scripts/check_layers.py must refuse planted violations.
add_test(NAME layers.check_script
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layers.check_script PROPERTIES LABELS layers)
