# Run at build time (cmake -P): writes OUT from IN with LSMAP_VERSION_STRING =
# `git describe --always --dirty --tags` of SOURCE_DIR, or FALLBACK (the project
# version) outside a git checkout. configure_file rewrites OUT only when the text
# changes, so an unchanged version does not relink lsmap.
execute_process(
  COMMAND git -C "${SOURCE_DIR}" describe --always --dirty --tags
  OUTPUT_VARIABLE LSMAP_VERSION_STRING
  RESULT_VARIABLE _rc
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT _rc EQUAL 0 OR LSMAP_VERSION_STRING STREQUAL "")
  set(LSMAP_VERSION_STRING "${FALLBACK}")
endif()
configure_file("${IN}" "${OUT}" @ONLY)
