# Sparse Cholesky (CHOLMOD): the only module that includes cholmod.h. CHOLMOD
# stays a private dependency; the public header uses a pimpl.
lsmap_add_module(solve
  SOURCES src/cholesky.cpp
  PUBLIC_DEPS lsmap::core
  PRIVATE_DEPS CHOLMOD::CHOLMOD)
