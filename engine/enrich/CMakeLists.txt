lsmap_add_module(enrich
  SOURCES src/voronoi.cpp src/dijkstra.cpp src/grouped_voronoi.cpp
  PUBLIC_DEPS lsmap::lsmesh lsmap::mesh
  PRIVATE_DEPS lsmap::spatial TBB::tbb)
