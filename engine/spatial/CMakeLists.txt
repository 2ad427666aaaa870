lsmap_add_module(spatial
  SOURCES src/closest_point_triangle.cpp src/surface_index.cpp src/point_index.cpp
  PUBLIC_DEPS lsmap::mesh
  PRIVATE_DEPS embree TBB::tbb)
