# The lsmap command line: the only code that touches files (through lsmap::io).
# Each subcommand lives in its own cmd_<name>.cpp and registers itself.
# Landmark-file reading shared by the subcommands and the picker.
add_library(lsmap_landmark_files STATIC landmark_files.cpp)
target_include_directories(lsmap_landmark_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lsmap_landmark_files PUBLIC lsmap::engine PRIVATE lsmap_build_flags)
add_subdirectory(pick)  # lsmap_pick: the server behind `lsmap pick` (docs/picker.md)
# The files the subcommands read and write: the map output folder, text tables,
# staged outputs (tested on their own in tests/tools).
add_library(lsmap_cli_files STATIC cli_inputs.cpp map_folder.cpp output_stage.cpp text_table.cpp)
target_include_directories(lsmap_cli_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lsmap_cli_files PUBLIC lsmap::engine lsmap_landmark_files CLI11::CLI11
                      nlohmann_json::nlohmann_json PRIVATE lsmap_build_flags)
file(GLOB _cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(lsmap main.cpp cli_common.cpp openmp_env.cpp mapping_args.cpp ${_cmd_sources})
target_link_libraries(lsmap PRIVATE lsmap::engine lsmap_cli_files lsmap_landmark_files lsmap_pick CLI11::CLI11 nlohmann_json::nlohmann_json lsmap_build_flags)
install(TARGETS lsmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(experiments)
