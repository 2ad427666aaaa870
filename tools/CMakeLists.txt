# The lsmap command line: the only code that touches files (through lsmap::io).
# Each subcommand lives in its own cmd_<name>.cpp and registers itself.
add_subdirectory(pick)  # lsmap_pick: the server behind `lsmap pick` (docs/picker.md)
# The files the subcommands read and write: the map output folder, text tables,
# staged outputs, and the figure plumbing the picture-making subcommands share
# (font, options, alignment); tested on their own in tests/tools.
add_library(lsmap_cli_files STATIC cli_inputs.cpp map_folder.cpp output_stage.cpp text_table.cpp
  figure_support.cpp)
target_include_directories(lsmap_cli_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lsmap_cli_files PUBLIC lsmap::engine CLI11::CLI11
                      nlohmann_json::nlohmann_json PRIVATE lsmap_build_flags)
file(GLOB _cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# lsmap --version and report.json's lsmap_version: git describe at build time.
set(_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(lsmap_version_cpp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DFALLBACK=${PROJECT_VERSION}
    -DIN=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in -DOUT=${_version_cpp}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${_version_cpp}
  COMMENT "lsmap version from git")
add_executable(lsmap main.cpp cli_common.cpp openmp_env.cpp
  mapping_args.cpp progress_bar.cpp help_examples.cpp verbosity.cpp
  ${_version_cpp} ${_cmd_sources})
add_dependencies(lsmap lsmap_version_cpp)
target_include_directories(lsmap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lsmap PRIVATE lsmap::engine lsmap_cli_files lsmap_pick CLI11::CLI11 nlohmann_json::nlohmann_json lsmap_build_flags)
install(TARGETS lsmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(experiments)
