lsmap_add_module(metrics
  SOURCES
    src/approximation.cpp
    src/quality.cpp
    src/ground_truth.cpp
    src/transfer_error.cpp
    src/map_metrics.cpp
  PUBLIC_DEPS lsmap::mesh lsmap::spatial
  PRIVATE_DEPS TBB::tbb)
