lsmap_add_module(landmarks
  SOURCES
    src/csv.cpp
    src/detail.cpp
    src/json.cpp
    src/picked_points.cpp
    src/raw.cpp
    src/resolve.cpp
    src/validate.cpp
  PUBLIC_DEPS lsmap::mesh
  # nlohmann_json is header-only and used only in src/: BUILD_INTERFACE keeps it
  # out of the exported link interface, so find_package(lsmap) consumers do not
  # need it (lsmapConfig.cmake has no find_dependency for it).
  PRIVATE_DEPS lsmap::spatial $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
