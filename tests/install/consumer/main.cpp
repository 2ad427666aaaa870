// A downstream program linking lsmap::engine from an installed tree: builds a
// small mesh, solves a least-squares mesh (Laplacian + CHOLMOD underneath) and
// checks that the constraints are met; then maps two mesh files with a landmark
// file, as the README shows (argv: M1 M2 LANDMARKS, the repository's data/e2).
#include <lsmap/io/mesh_io.h>
#include <lsmap/landmarks/landmark_files.h>
#include <lsmap/lsmesh/least_squares_mesh.h>
#include <lsmap/mesh/mesh.h>
#include <lsmap/pipeline/surface_mapper.h>
#include <lsmap/spatial/surface_index.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

// map_surfaces() on files: every landmark of M1 lands on its partner on M2.
int map_files(const char* m1_path, const char* m2_path, const char* landmarks_path) {
  const lsmap::Mesh m1 = lsmap::read_mesh(m1_path);
  const lsmap::Mesh m2 = lsmap::read_mesh(m2_path);
  const lsmap::Landmarks landmarks = lsmap::read_landmarks({landmarks_path}, m1, m2);
  lsmap::MapOptions options;
  options.iterations = 1;
  const lsmap::MapResult r = lsmap::map_surfaces(m1, m2, landmarks, options);
  double worst = 0;
  for (const lsmap::LandmarkPair& p : landmarks) {
    const lsmap::Vec3 mapped = r.m1_as_m2.row(p.src.vertices[0]).transpose();
    worst = std::max(worst, (mapped - p.dst.position(m2.vertices())).norm());
  }
  const double relative = worst / m2.bbox_diagonal();
  if (!(relative < 1e-4) || r.m1_as_m2.rows() != m1.num_vertices() ||
      r.correspondences.size() <= landmarks.size()) {
    std::printf("consumer: map_surfaces on files: landmark error %g, %zu correspondences\n",
                relative, r.correspondences.size());
    return 1;
  }
  std::printf("consumer ok: mapped %s onto %s with %zu landmarks -> %zu correspondences\n", m1_path,
              m2_path, landmarks.size(), r.correspondences.size());
  return 0;
}

int main(int argc, char** argv) {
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
  if (argc != 4) {
    std::printf("consumer: usage: consumer M1 M2 LANDMARKS\n");
    return 1;
  }
  try {
    return map_files(argv[1], argv[2], argv[3]);
  } catch (const std::exception& e) {
    std::printf("consumer: %s\n", e.what());
    return 1;
  }
}
