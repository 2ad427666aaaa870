lsmap_add_module(pipeline
  SOURCES src/mapped_metrics.cpp src/normalization.cpp src/quality_warnings.cpp src/surface_mapper.cpp
  PUBLIC_DEPS lsmap::enrich lsmap::pairing lsmap::register lsmap::metrics lsmap::lsmesh
  PRIVATE_DEPS TBB::tbb)
