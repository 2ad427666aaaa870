lsmap_add_module(enrich
  SOURCES src/voronoi.cpp src/dijkstra.cpp
  PUBLIC_DEPS lsmap::lsmesh lsmap::mesh
  PRIVATE_DEPS TBB::tbb)
