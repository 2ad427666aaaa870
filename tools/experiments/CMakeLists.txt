# lsmap-experiments: generator of the E2/E3/E4 experiment pairs (thesis Tables 6.1-6.3).
add_executable(lsmap-experiments main.cpp generators.cpp mesh_ops.cpp gt_landmarks.cpp register_eval.cpp consistency_eval.cpp)
target_link_libraries(lsmap-experiments PRIVATE lsmap::io lsmap::mesh lsmap::lsmesh lsmap::metrics lsmap::spatial lsmap::pipeline lsmap::register lsmap::landmarks
                      CLI11::CLI11 nlohmann_json::nlohmann_json lsmap_build_flags)
target_compile_definitions(lsmap-experiments PRIVATE
  LSMAP_DEFAULT_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
