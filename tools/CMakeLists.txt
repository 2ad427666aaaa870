# The lsmap command line: the only code that touches files (through lsmap::io).
# Each subcommand lives in its own cmd_<name>.cpp and registers itself.
# Landmark-file reading shared by the subcommands and the picker.
add_library(lsmap_landmark_files STATIC landmark_files.cpp)
target_include_directories(lsmap_landmark_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lsmap_landmark_files PUBLIC lsmap::engine PRIVATE lsmap_build_flags)
add_subdirectory(pick)  # lsmap_pick: the server behind `lsmap pick` (docs/picker.md)
file(GLOB _cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(lsmap main.cpp cli_common.cpp cli_inputs.cpp output_stage.cpp openmp_env.cpp mapping_args.cpp ${_cmd_sources})
# The figure plumbing shared by the picture-making subcommands (font, options, alignment).
target_sources(lsmap PRIVATE figure_support.cpp)
target_link_libraries(lsmap PRIVATE lsmap::engine lsmap_landmark_files lsmap_pick CLI11::CLI11 nlohmann_json::nlohmann_json lsmap_build_flags)
install(TARGETS lsmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(experiments)
