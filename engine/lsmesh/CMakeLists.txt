lsmap_add_module(lsmesh
  SOURCES src/least_squares_mesh.cpp src/sampling.cpp
  PUBLIC_DEPS lsmap::laplacian lsmap::solve)
