lsmap_add_module(metrics
  SOURCES
    src/approximation.cpp
    src/quality.cpp
    src/ground_truth.cpp
    src/transfer_error.cpp
  PUBLIC_DEPS lsmap::mesh
  PRIVATE_DEPS lsmap::spatial TBB::tbb)
