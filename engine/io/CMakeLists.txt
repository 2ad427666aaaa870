lsmap_add_module(io
  SOURCES
    src/atomic_file.cpp
    src/cleanup_registry.cpp
    src/detail.cpp
    src/input_file.cpp
    src/obj.cpp
    src/off.cpp
    src/ply.cpp
    src/read_mesh.cpp
    src/stl.cpp
    src/write.cpp
  PUBLIC_DEPS lsmap::mesh)
