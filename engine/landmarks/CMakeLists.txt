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
  PRIVATE_DEPS lsmap::spatial lsmap::io $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# Landmark files from paths (landmark_files.h): the one place of the landmark
# library that opens files, kept out of lsmap::landmarks, whose parsers read
# std::istream (docs/formats.md, "Where the reading lives").
lsmap_add_module(landmark_files
  SOURCES src/landmark_files.cpp
  PUBLIC_DEPS lsmap::landmarks
  PRIVATE_DEPS lsmap::io)
