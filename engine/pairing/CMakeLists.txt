lsmap_add_module(pairing
  SOURCES src/batch_selection.cpp src/mapping_side.cpp src/pair_guard.cpp src/symmetric_sorting.cpp
  PUBLIC_DEPS lsmap::lsmesh lsmap::spatial
  PRIVATE_DEPS TBB::tbb)
