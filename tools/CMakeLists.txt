# The lsmap command line: the only code that touches files (through lsmap::io).
# Each subcommand lives in its own cmd_<name>.cpp and registers itself.
file(GLOB _cmd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(lsmap main.cpp cli_common.cpp cli_inputs.cpp openmp_env.cpp ${_cmd_sources})
target_link_libraries(lsmap PRIVATE lsmap::engine CLI11::CLI11 nlohmann_json::nlohmann_json lsmap_build_flags)
install(TARGETS lsmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(experiments)
