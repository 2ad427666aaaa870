# End-to-end tests of the lsmap command line (exit codes, outputs, messages).
add_test(NAME cli.check
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_test.sh $<TARGET_FILE:lsmap> ${LSMAP_SHARED_DATA_DIR} ${LSMAP_CGAL_DATA_DIR})
set_tests_properties(cli.check PROPERTIES LABELS cli)
add_test(NAME cli.check_corpus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_test.sh $<TARGET_FILE:lsmap> ${LSMAP_SHARED_DATA_DIR} ${LSMAP_CGAL_DATA_DIR} corpus)
set_tests_properties(cli.check_corpus PROPERTIES LABELS "cli;corpus" SKIP_RETURN_CODE 77)
add_test(NAME cli.map COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/map_test.sh $<TARGET_FILE:lsmap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.map PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME cli.robustness
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robustness_test.sh $<TARGET_FILE:lsmap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.robustness PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME cli.ground_truth_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ground_truth_smoke.sh $<TARGET_FILE:lsmap> $<TARGET_FILE:lsmap-experiments> ${LSMAP_SHARED_DATA_DIR})
set_tests_properties(cli.ground_truth_smoke PROPERTIES LABELS "cli;corpus" TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME cli.morph_eval
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/morph_eval_test.sh $<TARGET_FILE:lsmap> ${PROJECT_SOURCE_DIR} ${LSMAP_CGAL_DATA_DIR})
set_tests_properties(cli.morph_eval PROPERTIES LABELS cli TIMEOUT 300 SKIP_RETURN_CODE 77)
