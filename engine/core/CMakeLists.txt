lsmap_add_module(core
  SOURCES src/error.cpp src/threads.cpp src/progress.cpp
  PUBLIC_DEPS Eigen3::Eigen TBB::tbb)
