# Tests of `lsmap pick` (docs/picker.md): the HTTP API without a browser
# (test_pick, GoogleTest + httplib's client), the command line (exit codes,
# signals; curl) and the page in Debian's headless Chromium (cli.pick_browser,
# playwright-core from tools/pick/web/node_modules). The browser test exits 77
# (SKIP) when Chromium, node or node_modules are missing, or three.js was not
# bundled: scripts/setup.sh installs all of them.
if(NOT TARGET lsmap_pick)
  return()
endif()

add_executable(test_pick pick_api_test.cpp)
target_link_libraries(test_pick PRIVATE lsmap_pick lsmap::io lsmap::landmarks lsmap_test_support
                      GTest::gtest_main lsmap_build_flags)
gtest_discover_tests(test_pick DISCOVERY_TIMEOUT 60 PROPERTIES LABELS pick)

add_test(NAME cli.pick
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pick_cli_test.sh $<TARGET_FILE:lsmap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.pick PROPERTIES LABELS "cli;pick" TIMEOUT 120 SKIP_RETURN_CODE 77)

find_program(LSMAP_NODE node)
if(LSMAP_NODE)
  add_test(NAME cli.pick_browser
    COMMAND ${LSMAP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/pick_browser_test.mjs
            $<TARGET_FILE:lsmap> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
else()
  add_test(NAME cli.pick_browser
    COMMAND sh -c "echo 'cli.pick_browser: SKIPPED: node not found (run scripts/setup.sh)'; exit 77")
endif()
# RUN_SERIAL: Chromium with SwiftShader needs both cores to stay inside the timeout.
set_tests_properties(cli.pick_browser PROPERTIES LABELS "cli;pick" TIMEOUT 120
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
