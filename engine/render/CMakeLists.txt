# Headless pictures: ray-cast renders of meshes (Embree through lsmap::spatial),
# panels with titles and legends, the thesis' figures, PNG encoding (libpng).
# Returns images and PNG bytes only; files are written by tools/.
lsmap_add_module(render
  SOURCES
    src/image.cpp
    src/camera.cpp
    src/colormap.cpp
    src/font.cpp
    src/render.cpp
    src/compose.cpp
    src/png.cpp
    src/figures.cpp
  PUBLIC_DEPS lsmap::mesh
  PRIVATE_DEPS lsmap::spatial PNG::PNG TBB::tbb)
