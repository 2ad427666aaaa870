// A downstream program linking lsmap::engine from an installed tree: builds a
// small mesh, solves a least-squares mesh (Laplacian + CHOLMOD underneath) and
// checks that the constraints are met.
#include <lsmap/lsmesh/least_squares_mesh.h>
#include <lsmap/mesh/mesh.h>
#include <lsmap/spatial/surface_index.h>

#include <cmath>
#include <cstdio>

int main() {
  // An octahedron.
  lsmap::Points v(6, 3);
  v << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  lsmap::Triangles f(8, 3);
  f << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  const lsmap::Mesh m(v, f, {}, {}, "octahedron");
  std::vector<lsmap::MeshPoint> pts = {lsmap::MeshPoint::at_vertex(0),
                                       lsmap::MeshPoint::at_vertex(1)};
  lsmap::Points targets(2, 3);
  targets << 2, 0, 0, -2, 0, 0;
  const lsmap::Points x = lsmap::least_squares_mesh(m, pts, targets);
  const double err = (x.row(0) - targets.row(0)).norm() + (x.row(1) - targets.row(1)).norm();
  const lsmap::SurfaceIndex index(m);
  const double d = index.closest_point(lsmap::Vec3(0, 0, 3)).distance;
  if (!(err < 1e-6) || std::abs(d - 2.0) > 1e-12) {
    std::printf("consumer: unexpected results (constraint error %g, distance %g)\n", err, d);
    return 1;
  }
  std::printf("consumer ok: %d vertices, constraint error %.2e\n", m.num_vertices(), err);
  return 0;
}
