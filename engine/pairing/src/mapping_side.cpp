#include "lsmap/pairing/mapping_side.h"

namespace lsmap {

void MappingSide::mark_constrained(const MeshPoint& p) {
  for (int c = 0; c < (p.is_vertex() ? 1 : 3); ++c) {
    if (p.weights[c] != 0) constrained[static_cast<size_t>(p.vertices[c])] = 1;
  }
}

MappingSide make_mapping_side(const Mesh& mesh, const LsMeshOptions& options) {
  MappingSide s;
  s.mesh = &mesh;
  s.system = std::make_unique<LeastSquaresMesh>(mesh, options);
  s.vertices = std::make_unique<PointIndex>(mesh.vertices());
  s.surface = std::make_unique<SurfaceIndex>(mesh);
  s.constrained.assign(static_cast<size_t>(mesh.num_vertices()), 0);
  return s;
}

}  // namespace lsmap
