// Map-level metrics (dense map, coverage, area distortion, round trip) on maps
// whose answers are known in closed form.
#include "lsmap/metrics/map_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/metrics/approximation.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {
namespace {

using test::flat_grid;
using test::icosphere;

Points scaled(const Points& p, double s) { return p * s; }

// A rotation about a skew axis, a translation and a uniform scale: a similarity.
Points similarity_of(const Points& p, double scale) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Points q = (p * R.transpose()) * scale;
  q.rowwise() += Vec3(0.3, -2, 5).transpose();
  return q;
}

}  // namespace

TEST(DenseMap, IdentityMapsEveryVertexOntoItself) {
  const Mesh s = icosphere(3);
  const SurfaceIndex index(s);
  const std::vector<MeshPoint> map = dense_map(s.vertices(), index);
  ASSERT_EQ(static_cast<Index>(map.size()), s.num_vertices());
  for (Index v = 0; v < s.num_vertices(); ++v) {
    const MeshPoint& p = map[static_cast<std::size_t>(v)];
    ASSERT_GE(p.face, 0);
    EXPECT_LE((p.position(s.vertices()) - s.vertex(v)).norm(), 1e-12) << v;
    EXPECT_EQ(p.nearest_vertex(), v);
  }
}

TEST(DenseMap, PointsOffTheSurfaceLandOnTheirClosestPoint) {
  const Mesh grid = flat_grid(4, 4);
  const SurfaceIndex index(grid);
  Points q(2, 3);
  q << 1.25, 2.5, 0.7,  // above the grid: the point below it
      -1.0, 2.0, 0.0;   // beside it: the boundary point (0, 2)
  const std::vector<MeshPoint> map = dense_map(q, index);
  EXPECT_LE((map[0].position(grid.vertices()) - Vec3(1.25, 2.5, 0)).norm(), 1e-12);
  EXPECT_LE((map[1].position(grid.vertices()) - Vec3(0, 2, 0)).norm(), 1e-12);
}

TEST(DenseMap, TargetWithoutFacesThrows) {
  const Mesh empty(Points(Points::Zero(3, 3)), Triangles(0, 3));
  const SurfaceIndex index(empty);
  EXPECT_THROW(dense_map(Points(Points::Zero(1, 3)), index), InputError);
}

TEST(Coverage, IdentityCoversEverything) {
  for (const Mesh& m : {icosphere(3), flat_grid(12, 7)}) {
    const SurfaceIndex index(m);
    EXPECT_DOUBLE_EQ(coverage(m, m, index), 1.0);
  }
}

TEST(Coverage, FoldingHalfOfAGridOntoTheOtherHalfCoversHalf) {
  // x -> 10 + |x - 10| on a 20 x 10 grid: the image is the half x >= 10, exactly.
  const Mesh grid = flat_grid(20, 10);
  Points folded = grid.vertices();
  for (Index v = 0; v < folded.rows(); ++v) folded(v, 0) = 10 + std::abs(folded(v, 0) - 10);
  const SurfaceIndex index(grid);
  EXPECT_DOUBLE_EQ(coverage(grid.with_vertices(folded), grid, index), 0.5);
}

TEST(Coverage, CollapsingTheLowerHemisphereOntoTheUpperCoversAboutHalf) {
  const Mesh sphere = icosphere(4);
  Points folded = sphere.vertices();
  for (Index v = 0; v < folded.rows(); ++v) folded(v, 2) = std::abs(folded(v, 2));
  const SurfaceIndex index(sphere);
  // Faces crossing the equator fold onto a band just above it; the rest is exact.
  EXPECT_NEAR(coverage(sphere.with_vertices(folded), sphere, index), 0.5, 0.02);
}

TEST(Coverage, CoarseMeshOntoAFineTriangulationOfTheSameSphereCoversIt) {
  // 320 faces of M1 onto 20480 of M2: the sampling follows M2's resolution.
  const Mesh coarse = icosphere(2), fine = icosphere(5);
  const SurfaceIndex index(fine);
  EXPECT_GT(coverage(coarse, fine, index), 0.99);
  EXPECT_LE(coverage(coarse, fine, index), 1.0);
}

TEST(Coverage, MapOntoOneCapCoversTheCapOnly) {
  // Every vertex pushed into the cap z >= 0.5 (radially rescaled height): the
  // cap's area share on the unit sphere is (1 - 0.5) / 2 = 0.25 (Archimedes).
  const Mesh sphere = icosphere(4);
  Points squeezed = sphere.vertices();
  for (Index v = 0; v < squeezed.rows(); ++v) {
    const Vec3 p = squeezed.row(v).transpose();
    const double z = 0.5 + 0.5 * (p.z() + 1) / 2;  // [-1, 1] -> [0.5, 1]
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const double rho = std::hypot(p.x(), p.y());
    const Vec3 q = rho > 0 ? Vec3(p.x() / rho * r, p.y() / rho * r, z) : Vec3(0, 0, z);
    squeezed.row(v) = q.transpose();
  }
  const SurfaceIndex index(sphere);
  EXPECT_NEAR(coverage(sphere.with_vertices(squeezed), sphere, index), 0.25, 0.02);
}

TEST(Coverage, RejectsAnIndexOfAnotherMeshAndABadDensity) {
  const Mesh a = icosphere(1), b = icosphere(2);
  const SurfaceIndex index_a(a);
  EXPECT_THROW(coverage(a, b, index_a), InputError);
  EXPECT_THROW(coverage(a, a, index_a, 0.0), UsageError);
}

TEST(Coverage, DenserSamplingOnlyFindsMore) {
  // The estimate is monotone in practice and converges: a coarse sphere onto
  // a fine one, each density at least the previous one's figure minus noise.
  const Mesh coarse = icosphere(3), fine = icosphere(4);
  Points wobbly = coarse.vertices();
  for (Index v = 0; v < wobbly.rows(); ++v) wobbly.row(v) *= 1 + 0.05 * std::sin(7 * wobbly(v, 0));
  const Mesh mapped = coarse.with_vertices(wobbly);
  const SurfaceIndex index(fine);
  const double c1 = coverage(mapped, fine, index, 1), c2 = coverage(mapped, fine, index, 2),
               c8 = coverage(mapped, fine, index, 8);
  EXPECT_LE(c1, c2 + 1e-3);
  EXPECT_LE(c2, c8 + 1e-3);
  EXPECT_GT(c2, 0.98);
  EXPECT_NEAR(c2, c8, 0.01);
}

TEST(AreaDistortion, IdentityAndSimilaritiesAreOne) {
  const Mesh s = icosphere(3);
  for (const Points& p : {s.vertices(), similarity_of(s.vertices(), 1.0),
                          similarity_of(s.vertices(), 3.5), scaled(s.vertices(), 0.01)}) {
    const AreaDistortion d = area_distortion(s, p);
    EXPECT_NEAR(d.p1, 1.0, 1e-12);
    EXPECT_NEAR(d.p50, 1.0, 1e-12);
    EXPECT_NEAR(d.p99, 1.0, 1e-12);
  }
}

TEST(AreaDistortion, KnownStretchGivesTheAnalyticQuantiles) {
  // The unit square, x -> x + a x²: the area ratio at x is 1 + 2 a x, the total
  // 1 + a, so with area weights (uniform in x) the p-quantile of the normalised
  // ratio is (1 + 2 a p) / (1 + a). On the grid each triangle's ratio is that
  // of its column's midpoint, so the discrete quantile is within one column.
  const int n = 100;
  const double a = 0.8;
  const Mesh grid = flat_grid(n, 20);
  Points unit = grid.vertices() / n;
  const Mesh square = grid.with_vertices(unit);
  Points stretched = unit;
  for (Index v = 0; v < stretched.rows(); ++v) {
    const double x = unit(v, 0);
    stretched(v, 0) = x + a * x * x;
  }
  const AreaDistortion d = area_distortion(square, stretched);
  const auto analytic = [&](double p) { return (1 + 2 * a * p) / (1 + a); };
  const double column = 2 * a / (1 + a) / n;
  EXPECT_NEAR(d.p1, analytic(0.01), column);
  EXPECT_NEAR(d.p50, analytic(0.50), column);
  EXPECT_NEAR(d.p99, analytic(0.99), column);
  EXPECT_LT(d.p1, d.p50);
  EXPECT_LT(d.p50, d.p99);
}

TEST(AreaDistortion, WeightsFacesBySourceArea) {
  // Two triangles, one 3x the area of the other; the small one is stretched
  // 2x in x relative to the large one. Total ratio: (3 + 2) / 4 = 1.25, so the
  // normalised ratios are 0.8 (weight 3/4) and 1.6 (weight 1/4): p50 = 0.8.
  Points v(6, 3);
  v << 0, 0, 0, 3, 0, 0, 0, 1, 0,    // area 1.5
      10, 0, 0, 11, 0, 0, 10, 1, 0;  // area 0.5
  Triangles f(2, 3);
  f << 0, 1, 2, 3, 4, 5;
  const Mesh m(v, f);
  Points w = v;
  w(4, 0) = 12;  // the small triangle doubles
  const AreaDistortion d = area_distortion(m, w);
  EXPECT_NEAR(d.p1, 0.8, 1e-12);
  EXPECT_NEAR(d.p50, 0.8, 1e-12);
  EXPECT_NEAR(d.p99, 1.6, 1e-12);
}

TEST(AreaDistortion, BadInputThrows) {
  const Mesh s = icosphere(1);
  EXPECT_THROW(area_distortion(s, Points(Points::Zero(3, 3))), InputError);
  EXPECT_THROW(area_distortion(s, Points(Points::Zero(s.num_vertices(), 3))), InputError);
  Points nan = s.vertices();
  nan(0, 0) = std::nan("");
  EXPECT_THROW(area_distortion(s, nan), InputError);
}

TEST(RoundTripError, IdentityIsZero) {
  const Mesh s = icosphere(3);
  const SurfaceIndex index(s);
  const std::vector<MeshPoint> map12 = dense_map(s.vertices(), index);
  EXPECT_LE(round_trip_error(s, s, map12, s.vertices()), 1e-15);
}

TEST(RoundTripError, ShiftedReverseMapGivesTheShift) {
  // M2' = M2 moved by t: every round trip ends |t| away from where it started.
  const Mesh s = icosphere(3, 2.0);
  const SurfaceIndex index(s);
  const std::vector<MeshPoint> map12 = dense_map(s.vertices(), index);
  Points shifted = s.vertices();
  const Vec3 t(0.03, -0.04, 0);  // |t| = 0.05
  shifted.rowwise() += t.transpose();
  EXPECT_NEAR(round_trip_error(s, s, map12, shifted), 0.05 / std::sqrt(s.area()), 1e-12);
}

TEST(RoundTripError, ThroughAMeshOfOtherConnectivity) {
  // M1 = a fine grid, M2 = a coarse grid of the same square with M2' = M2:
  // the round trip M1 -> M2 -> M1 returns every vertex onto itself (the maps
  // are the identity of the plane, interpolated exactly on flat faces).
  const Mesh fine = flat_grid(8, 8);
  const Mesh coarse = flat_grid(2, 2).with_vertices(flat_grid(2, 2).vertices() * 4.0);
  const SurfaceIndex index(coarse);
  const std::vector<MeshPoint> map12 = dense_map(fine.vertices(), index);
  EXPECT_LE(round_trip_error(fine, coarse, map12, coarse.vertices()), 1e-14);
  // A reverse map that squashes y to 0 moves vertex (x, y) by y: mean 4 over 81 vertices.
  Points squashed = coarse.vertices();
  squashed.col(1).setZero();
  EXPECT_NEAR(round_trip_error(fine, coarse, map12, squashed), 4.0 / 8.0, 1e-12);
}

TEST(RoundTripError, BadInputThrows) {
  const Mesh s = icosphere(1);
  const SurfaceIndex index(s);
  std::vector<MeshPoint> map12 = dense_map(s.vertices(), index);
  EXPECT_THROW(round_trip_error(s, s, map12, Points(Points::Zero(2, 3))), InputError);
  EXPECT_THROW(round_trip_error(s, s, {}, s.vertices()), InputError);
  map12[3].face = s.num_faces();
  EXPECT_THROW(round_trip_error(s, s, map12, s.vertices()), InputError);
}

// The mapper's metrics take the approximation error from the dense map (its
// closest points) instead of querying the BVH again: both give the same numbers.
TEST(ApproximationError, FromTheDenseMapEqualsTheQueriedOne) {
  const Mesh s = icosphere(4);
  Points p = s.vertices();
  for (Index v = 0; v < p.rows(); ++v) {
    p.row(v) *= 1.0 + 0.05 * std::sin(3.0 * v);  // off the sphere by up to 5 %
  }
  const Mesh moved = s.with_vertices(p);
  const SurfaceIndex index(s);
  const ApproximationError queried = approximation_error(moved, s, index, true);
  const ApproximationError from_map = approximation_error(moved, s, dense_map(p, index), true);
  EXPECT_GT(queried.mean, 0.005);
  EXPECT_NEAR(from_map.mean, queried.mean, 1e-12);
  EXPECT_NEAR(from_map.rms, queried.rms, 1e-12);
  EXPECT_NEAR(from_map.max, queried.max, 1e-12);
  EXPECT_EQ(from_map.evaluated, queried.evaluated);
  EXPECT_EQ(from_map.normalizer, queried.normalizer);
  EXPECT_LT((from_map.per_vertex - queried.per_vertex).cwiseAbs().maxCoeff(), 1e-12);

  std::vector<MeshPoint> short_map = dense_map(p, index);
  short_map.pop_back();
  EXPECT_THROW(approximation_error(moved, s, short_map), InputError);
  std::vector<MeshPoint> bad = dense_map(p, index);
  bad[2] = MeshPoint::at_vertex(s.num_vertices());
  EXPECT_THROW(approximation_error(moved, s, bad), InputError);
}

}  // namespace lsmap
