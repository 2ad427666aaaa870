file(GLOB _mesh_sources CONFIGURE_DEPENDS src/*.cpp)
lsmap_add_module(mesh SOURCES ${_mesh_sources} PUBLIC_DEPS lsmap::core)
