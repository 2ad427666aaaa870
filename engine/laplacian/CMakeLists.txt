file(GLOB _laplacian_sources CONFIGURE_DEPENDS src/*.cpp)
lsmap_add_module(laplacian SOURCES ${_laplacian_sources} PUBLIC_DEPS lsmap::mesh)
