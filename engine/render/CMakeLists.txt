# Headless pictures: ray-cast renders of meshes (Embree through lsmap::spatial),
# text through FreeType (font bytes come from tools/), glTF morph scenes (GLB bytes),
# panels with titles and legends, the thesis' figures, PNG encoding (libpng).
# Returns images, PNG and GLB bytes only; files are written by tools/.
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
    src/gltf.cpp
    src/plot.cpp
  PUBLIC_DEPS lsmap::mesh
  PRIVATE_DEPS lsmap::spatial PNG::PNG Freetype::Freetype TBB::tbb
    # header-only, used only in src/gltf.cpp (as in engine/landmarks)
    $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
