lsmap_add_module(register
  SOURCES src/similarity.cpp src/arap.cpp src/correspondences.cpp src/normal_search.cpp src/folds.cpp src/on_sheet.cpp src/untangle.cpp src/relax.cpp src/reembed.cpp src/polish.cpp src/flipped_parts.cpp src/consistency.cpp src/registration.cpp
  PUBLIC_DEPS lsmap::spatial lsmap::mesh lsmap::core
  PRIVATE_DEPS lsmap::laplacian lsmap::solve TBB::tbb)
