lsmap_add_module(transfer
  SOURCES src/basis_transfer.cpp src/pointwise_transfer.cpp src/point_map_transfer.cpp
  PUBLIC_DEPS lsmap::lsmesh lsmap::spatial
  PRIVATE_DEPS TBB::tbb)
