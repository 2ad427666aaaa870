lsmap_add_module(register
  SOURCES src/similarity.cpp
  PUBLIC_DEPS lsmap::core)
