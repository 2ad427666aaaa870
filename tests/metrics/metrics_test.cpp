// Approximation error, triangle quality, flipped share and transfer error on
// meshes whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/metrics/approximation.h"
#include "lsmap/metrics/map_metrics.h"
#include "lsmap/metrics/quality.h"
#include "lsmap/metrics/transfer_error.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {
namespace {

using test::flat_grid;
using test::flipped;
using test::icosphere;

// Signed volume: positive for an outward-oriented closed mesh.
double signed_volume(const Mesh& m) {
  double v = 0;
  for (Index f = 0; f < m.num_faces(); ++f) {
    v += m.vertex(m.faces()(f, 0)).dot(m.vertex(m.faces()(f, 1)).cross(m.vertex(m.faces()(f, 2))));
  }
  return v / 6;
}

Mesh translated(const Mesh& m, const Vec3& t) {
  Points p = m.vertices();
  p.rowwise() += t.transpose();
  return m.with_vertices(p);
}

}  // namespace

TEST(Shapes, IcosphereIsOutwardAndRound) {
  const Mesh s = icosphere(3);
  EXPECT_EQ(s.num_vertices(), 642);
  EXPECT_EQ(s.num_faces(), 1280);
  EXPECT_GT(signed_volume(s), 4.0);  // 4π/3 ≈ 4.19 for the sphere itself
  EXPECT_GT(signed_volume(flipped(s)), -4.2);
  EXPECT_LT(signed_volume(flipped(s)), 0);
}

TEST(ApproximationError, MeshAgainstItselfIsZero) {
  const Mesh s = icosphere(3);
  const ApproximationError e = approximation_error(s, s, true);
  EXPECT_EQ(e.evaluated, s.num_vertices());
  EXPECT_NEAR(e.normalizer, s.bbox_diagonal(), 0);
  EXPECT_LE(e.mean, 1e-15);
  EXPECT_LE(e.rms, 1e-15);
  EXPECT_LE(e.max, 1e-15);
  ASSERT_EQ(e.per_vertex.size(), s.num_vertices());
  EXPECT_LE(e.per_vertex.maxCoeff(), 1e-15);
}

TEST(ApproximationError, PlaneLiftedAlongItsNormalIsExact) {
  const Mesh grid = flat_grid(20, 10);
  const double h = 0.3;
  const ApproximationError e = approximation_error(translated(grid, Vec3(0, 0, h)), grid);
  const double expected = h / grid.bbox_diagonal();
  EXPECT_NEAR(e.mean, expected, 1e-14);
  EXPECT_NEAR(e.rms, expected, 1e-14);
  EXPECT_NEAR(e.max, expected, 1e-14);
  EXPECT_TRUE(e.per_vertex.size() == 0);  // not requested
}

TEST(ApproximationError, SphereShiftedByOnePercentOfItsDiagonal) {
  // For a unit sphere shifted by s along x, a vertex in direction u lies at
  // distance |u + s e_x| − 1 ≈ s·|u_x| from the sphere. Averaged over the sphere
  // (icosphere vertices are close to uniform), mean |u_x| = 1/2, mean u_x² = 1/3
  // and max |u_x| ≈ 1. Relative to the diagonal with s = 0.01 · diagonal:
  // mean ≈ 0.005, rms ≈ 0.01/√3, max ≈ 0.01 (the tessellation perturbs these
  // by well under 0.5 % at this resolution (10242 vertices)).
  const Mesh s = icosphere(5);
  const double shift = 0.01 * s.bbox_diagonal();
  const ApproximationError e = approximation_error(translated(s, Vec3(shift, 0, 0)), s);
  EXPECT_NEAR(e.mean, 0.005, 0.005 * 0.005);
  EXPECT_NEAR(e.rms, 0.01 / std::sqrt(3.0), 0.01 / std::sqrt(3.0) * 0.005);
  EXPECT_NEAR(e.max, 0.01, 0.01 * 0.005);
}

TEST(ApproximationError, FromTheIndexsHitsIsTheIndexedOneAndFeedsTheDenseMap) {
  // The registration measures an M' once: the hits of SurfaceIndex::closest_points() give the
  // same summary as the indexed overload (the same numbers, not just close) and the same dense
  // map as dense_map() through the index.
  const Mesh s = icosphere(3);
  const Mesh moved = translated(s, Vec3(0.013, -0.007, 0.002));
  const SurfaceIndex index(s);
  const std::vector<SurfacePoint> hits = index.closest_points(moved.vertices());
  const ApproximationError a = approximation_error(moved, s, index, true);
  const ApproximationError b = approximation_error(moved, s, hits, true);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.max, b.max);
  EXPECT_EQ(a.rms, b.rms);
  EXPECT_EQ(a.per_vertex, b.per_vertex);
  EXPECT_GT(b.mean, 0);
  const std::vector<MeshPoint> d1 = dense_map(moved.vertices(), index), d2 = dense_map(hits, s);
  ASSERT_EQ(d1.size(), d2.size());
  for (std::size_t v = 0; v < d1.size(); ++v) {
    EXPECT_EQ(d1[v].face, d2[v].face);
    EXPECT_EQ(d1[v].weights, d2[v].weights);
  }
  EXPECT_THROW(
      approximation_error(moved, s, std::vector<SurfacePoint>(hits.begin(), hits.end() - 1)),
      InputError);
}

TEST(ApproximationError, UnreferencedVerticesAreLeftOutOfTheSummary) {
  const Mesh grid = flat_grid(2, 2);
  Points p(grid.num_vertices() + 1, 3);
  p.topRows(grid.num_vertices()) = grid.vertices();
  p.row(grid.num_vertices()) << 0, 0, 100;  // far away, referenced by no face
  const Mesh with_stray(p, grid.faces());
  const ApproximationError e = approximation_error(with_stray, grid, true);
  EXPECT_EQ(e.evaluated, grid.num_vertices());
  EXPECT_LE(e.max, 1e-15);
  EXPECT_NEAR(e.per_vertex[grid.num_vertices()], 100 / grid.bbox_diagonal(), 1e-12);
}

TEST(ApproximationError, EmptyTargetIsAnInputError) {
  const Mesh grid = flat_grid(2, 2);
  EXPECT_THROW(approximation_error(grid, Mesh()), InputError);
}

TEST(TriangleQuality, KnownTriangles) {
  const double h = std::sqrt(3.0) / 2;
  EXPECT_NEAR(triangle_quality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, h, 0)), 1.0, 1e-15);
  // Right isosceles with legs 1: r_in = (2 − √2)/2, r_circ = √2/2, q = 2(√2 − 1).
  EXPECT_NEAR(triangle_quality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)),
              2 * (std::sqrt(2.0) - 1), 1e-15);
  // Scale and orientation do not matter.
  EXPECT_NEAR(triangle_quality(Vec3(5, 5, 5), Vec3(5, 5, 5 + 1e-3), Vec3(5, 5 + 1e-3, 5)),
              2 * (std::sqrt(2.0) - 1), 1e-12);
  // Degenerate: collinear, two coincident corners, all coincident.
  EXPECT_EQ(triangle_quality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)), 0.0);
  EXPECT_EQ(triangle_quality(Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 1, 0)), 0.0);
  EXPECT_EQ(triangle_quality(Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(1, 2, 3)), 0.0);
  // A thin sliver is small but positive and finite.
  const double q = triangle_quality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1e-8, 0));
  EXPECT_GT(q, 0);
  EXPECT_LT(q, 1e-7);
}

TEST(TriangleQuality, MeshSummary) {
  // One right isosceles triangle, one equilateral, one collinear, one with a repeated index.
  Points v(7, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.5, std::sqrt(3.0) / 2, 0, 2, 0, 0, 3, 0, 0, 4, 0, 0;
  Triangles f(4, 3);
  f << 0, 1, 2, 0, 1, 3, 4, 5, 6, 0, 0, 1;
  const TriangleQuality tq = triangle_quality(Mesh(v, f), true);
  const double right = 2 * (std::sqrt(2.0) - 1);
  EXPECT_EQ(tq.faces, 4);
  EXPECT_NEAR(tq.mean, (right + 1) / 4, 1e-15);
  EXPECT_EQ(tq.min, 0.0);
  EXPECT_DOUBLE_EQ(tq.share_below, 0.5);
  ASSERT_EQ(tq.per_face.size(), 4);
  EXPECT_NEAR(tq.per_face[0], right, 1e-15);
  EXPECT_NEAR(tq.per_face[1], 1, 1e-15);
  EXPECT_EQ(tq.per_face[2], 0.0);
  EXPECT_EQ(tq.per_face[3], 0.0);
  EXPECT_TRUE(tq.per_face.allFinite());

  const TriangleQuality empty = triangle_quality(Mesh());
  EXPECT_EQ(empty.faces, 0);
  EXPECT_EQ(empty.mean, 0.0);
}

TEST(TriangleQuality, GridIsAllRightIsosceles) {
  const TriangleQuality tq = triangle_quality(flat_grid(5, 4));
  EXPECT_NEAR(tq.mean, 2 * (std::sqrt(2.0) - 1), 1e-14);
  EXPECT_NEAR(tq.min, 2 * (std::sqrt(2.0) - 1), 1e-14);
  EXPECT_EQ(tq.share_below, 0.0);
}

TEST(FlippedShare, SameFlippedAndDegenerate) {
  const Mesh s = icosphere(3);
  EXPECT_EQ(flipped_share(s, s), 0.0);
  // A globally reversed winding (inward-facing copy) is not a fold ...
  EXPECT_EQ(flipped_share(flipped(s), s), 0.0);
  EXPECT_EQ(flipped_share(s, flipped(s)), 0.0);
  // ... but one folded face is, whichever way the meshes are wound.
  Triangles one = s.faces();
  std::swap(one(7, 1), one(7, 2));
  EXPECT_DOUBLE_EQ(flipped_share(Mesh(s.vertices(), one), s), 1.0 / s.num_faces());
  EXPECT_DOUBLE_EQ(flipped_share(Mesh(s.vertices(), one), flipped(s)), 1.0 / s.num_faces());
  // Slightly inflated copy: closest points still land on the matching faces.
  Points p = s.vertices() * 1.01;
  EXPECT_EQ(flipped_share(s.with_vertices(p), s), 0.0);

  // Flip one face of a grid: share 1/F.
  const Mesh grid = flat_grid(4, 4);
  Triangles f = grid.faces();
  std::swap(f(3, 1), f(3, 2));
  EXPECT_DOUBLE_EQ(flipped_share(Mesh(grid.vertices(), f), grid), 1.0 / grid.num_faces());
  // Add a reversed but degenerate face on the collinear vertices 0, 1, 2 of the
  // bottom row: it counts as not flipped, but in the denominator.
  Triangles g(f.rows() + 1, 3);
  g.topRows(f.rows()) = f;
  g.row(f.rows()) << 0, 2, 1;
  EXPECT_DOUBLE_EQ(flipped_share(Mesh(grid.vertices(), g), grid), 1.0 / (grid.num_faces() + 1));
  EXPECT_EQ(flipped_share(Mesh(), grid), 0.0);
  EXPECT_THROW(flipped_share(grid, Mesh()), InputError);
}

TEST(FlippedShare, FromTheCentroidsClosestFacesAndTheirUpdateAfterAMove) {
  // flipped_share() through its queries kept (centroid_closest_faces()): the same value; after
  // some vertices move, querying only the faces around them gives the full answer.
  const Mesh s = icosphere(3);
  const SurfaceIndex index(s);
  Points p = s.vertices() * 1.01;
  std::vector<Index> closest;
  centroid_closest_faces(s.with_vertices(p), index, closest);
  ASSERT_EQ(closest.size(), static_cast<std::size_t>(s.num_faces()));
  EXPECT_EQ(flipped_share(s.with_vertices(p), s, closest), 0.0);
  // Push vertex 5 through the sphere's centre: its faces turn over.
  p.row(5) *= -0.2;
  std::vector<Index> around;
  for (Index f = 0; f < s.num_faces(); ++f)
    if (s.faces()(f, 0) == 5 || s.faces()(f, 1) == 5 || s.faces()(f, 2) == 5) around.push_back(f);
  centroid_closest_faces(s.with_vertices(p), index, closest, &around);
  std::vector<Index> full;
  centroid_closest_faces(s.with_vertices(p), index, full);
  EXPECT_EQ(closest, full);
  EXPECT_EQ(flipped_share(s.with_vertices(p), s, closest), flipped_share(s.with_vertices(p), s));
  EXPECT_GT(flipped_share(s.with_vertices(p), s, closest), 0.0);
  std::vector<Index> wrong(3, 0);
  EXPECT_THROW(flipped_share(s, s, wrong), InputError);
  EXPECT_THROW(centroid_closest_faces(s, index, wrong, &around), InputError);
}

TEST(TransferError, KnownRatios) {
  Matrix truth(4, 2);
  truth << 1, 0, 2, 1, 3, 0, 4, 1;
  EXPECT_EQ(transfer_error(truth, truth).overall, 0.0);
  const TransferError scaled = transfer_error(1.1 * truth, truth);
  EXPECT_NEAR(scaled.overall, 0.1, 1e-14);
  ASSERT_EQ(scaled.per_column.size(), 2);
  EXPECT_NEAR(scaled.per_column[0], 0.1, 1e-14);
  EXPECT_NEAR(scaled.per_column[1], 0.1, 1e-14);

  // Error only in column 1: sqrt(1 / (30 + 2)) overall, sqrt(1 / 2) in column 1.
  Matrix g = truth;
  g(1, 1) += 1;
  const TransferError one = transfer_error(g, truth);
  EXPECT_NEAR(one.overall, std::sqrt(1.0 / 32), 1e-15);
  EXPECT_EQ(one.per_column[0], 0.0);
  EXPECT_NEAR(one.per_column[1], std::sqrt(0.5), 1e-15);

  // Weighted: only rows 0 and 1 count.
  Vector w(4);
  w << 1, 1, 0, 0;
  EXPECT_NEAR(transfer_error(g, truth, w).overall, std::sqrt(1.0 / 6), 1e-15);

  // Zero ground truth.
  const Matrix zero = Matrix::Zero(4, 1);
  EXPECT_EQ(transfer_error(zero, zero).overall, 0.0);
  EXPECT_TRUE(std::isinf(transfer_error(Matrix::Ones(4, 1), zero).overall));

  EXPECT_THROW(transfer_error(Matrix::Zero(3, 2), truth), InputError);
  EXPECT_THROW(transfer_error(truth, truth, Vector::Ones(3)), InputError);
  Vector negative = Vector::Ones(4);
  negative[2] = -1;
  EXPECT_THROW(transfer_error(truth, truth, negative), InputError);
}

TEST(TransferError, AreaWeighted) {
  const Mesh grid = flat_grid(3, 2);
  const Vector areas = barycentric_vertex_areas(grid);
  EXPECT_NEAR(areas.sum(), grid.area(), 1e-14);
  EXPECT_NEAR(areas[0], 1.0 / 3, 1e-15);  // corner (0,0): two triangles of area 1/2
  EXPECT_NEAR(areas[1], 0.5, 1e-15);      // bottom edge, not a diagonal end: three triangles
  Matrix truth = grid.vertices().leftCols(2);
  truth.array() += 1;
  Matrix g = truth;
  g.row(0).array() += 1;  // error only at vertex 0
  const double expected = std::sqrt(areas[0] * 2 / (areas.asDiagonal() * truth.cwiseAbs2()).sum());
  EXPECT_NEAR(transfer_error(g, truth, grid).overall, expected, 1e-15);
  EXPECT_THROW(transfer_error(g.topRows(3), truth.topRows(3), grid), InputError);
}

}  // namespace lsmap
