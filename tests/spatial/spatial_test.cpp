// Spatial queries checked against exhaustive double-precision search on
// generated meshes (the exhaustive loop is the independent reference here).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "generated_meshes.h"
#include "lsmap/spatial/closest_point_triangle.h"
#include "lsmap/spatial/point_index.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {
namespace {

using test::bumpy_torus;

}  // namespace

TEST(ClosestPointTriangle, InsideEdgeAndVertexRegions) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  auto r = closest_point_on_triangle(Vec3(0.25, 0.25, 2), a, b, c);
  EXPECT_NEAR((r.point - Vec3(0.25, 0.25, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(r.squared_distance, 4, 1e-14);
  EXPECT_NEAR((r.weights - Vec3(0.5, 0.25, 0.25)).norm(), 0, 1e-15);
  r = closest_point_on_triangle(Vec3(2, 2, 0), a, b, c);  // beyond edge bc
  EXPECT_NEAR((r.point - Vec3(0.5, 0.5, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(r.weights.sum(), 1, 1e-15);
  r = closest_point_on_triangle(Vec3(-1, -1, 1), a, b, c);  // vertex a region
  EXPECT_NEAR((r.point - a).norm(), 0, 1e-15);
  EXPECT_NEAR(r.weights[0], 1, 1e-15);
}

// Outside a triangle only the edges whose opposite corner's weight is negative
// are measured: the result equals the closest of all three edges (an
// independent brute force here) on random, obtuse and sliver triangles, for
// points in every region around them.
TEST(ClosestPointTriangle, OutsidePointsMatchTheClosestOfAllThreeEdges) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2, 2);
  auto on_segment = [](const Vec3& p, const Vec3& a, const Vec3& b) {
    const Scalar t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    return Vec3((1 - t) * a + t * b);
  };
  int outside = 0;
  for (int k = 0; k < 20000; ++k) {
    Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    if (k % 3 == 1) c = a + 0.5 * (b - a) + 0.01 * Vec3(u(rng), u(rng), u(rng));  // obtuse sliver
    const Vec3 p(u(rng), u(rng), u(rng));
    const TrianglePoint r = closest_point_on_triangle(p, a, b, c);
    const Vec3 n = (b - a).cross(c - a);
    const Vec3 pp = p - (p - a).dot(n) / n.squaredNorm() * n;  // projection on the plane
    const Scalar wb = (pp - a).cross(c - a).dot(n) / n.squaredNorm();
    const Scalar wc = (b - a).cross(pp - a).dot(n) / n.squaredNorm();
    if (wb >= 0 && wc >= 0 && wb + wc <= 1) continue;  // inside: not the edges' case
    ++outside;
    Scalar best = INFINITY;
    for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      best = std::min(best, (p - on_segment(p, x, y)).squaredNorm());
    }
    ASSERT_NEAR(r.squared_distance, best, 1e-12 * (1 + best)) << k;
    EXPECT_NEAR((r.point - (r.weights[0] * a + r.weights[1] * b + r.weights[2] * c)).norm(), 0,
                1e-12);
    EXPECT_NEAR(r.weights.sum(), 1, 1e-15);
    EXPECT_GE(r.weights.minCoeff(), 0);
  }
  EXPECT_GT(outside, 10000);
}

TEST(ClosestPointTriangle, DegenerateTriangleUsesEdges) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);  // collinear
  const auto r = closest_point_on_triangle(Vec3(1.5, 1, 0), a, b, c);
  EXPECT_NEAR((r.point - Vec3(1.5, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(r.squared_distance, 1, 1e-14);
  EXPECT_TRUE(r.weights.allFinite());
}

TEST(SurfaceIndex, MatchesExhaustiveSearch) {
  const Mesh m = bumpy_torus(40, 25);
  const SurfaceIndex index(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  for (int k = 0; k < 300; ++k) {
    const Vec3 q(u(rng), u(rng), 0.4 * u(rng));
    double best = INFINITY;
    for (Index f = 0; f < m.num_faces(); ++f) {
      const auto& F = m.faces();
      best =
          std::min(best, std::sqrt(closest_point_on_triangle(q, m.vertex(F(f, 0)),
                                                             m.vertex(F(f, 1)), m.vertex(F(f, 2)))
                                       .squared_distance));
    }
    const SurfacePoint p = index.closest_point(q);
    ASSERT_TRUE(p.found());
    EXPECT_NEAR(p.distance, best, 1e-12);
    // The reported point is the weighted corner combination and lies at that distance.
    const auto& F = m.faces();
    const Vec3 rebuilt = p.weights[0] * m.vertex(F(p.face, 0)) +
                         p.weights[1] * m.vertex(F(p.face, 1)) +
                         p.weights[2] * m.vertex(F(p.face, 2));
    EXPECT_NEAR((rebuilt - p.point).norm(), 0, 1e-12);
    EXPECT_NEAR((q - p.point).norm(), p.distance, 1e-12);
  }
}

// The index skips a face whose bounding sphere lies beyond the best distance so far; the answer
// must still be the exhaustive search's, bit for bit, ties to the lowest face: near the surface
// (where neighbouring faces' spheres reach the query), at the corners (every face around one at
// distance 0), and far away.
TEST(SurfaceIndex, SkippingFacesBeyondTheBestKeepsTheExhaustiveAnswerBitForBit) {
  const Mesh m = bumpy_torus(40, 25);
  const SurfaceIndex index(m);
  const auto& F = m.faces();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.6, 1.6), w(0, 1), off(-0.02, 0.02);
  std::vector<Vec3> queries;
  for (int k = 0; k < 200; ++k) {
    const Index f = static_cast<Index>(rng() % static_cast<unsigned>(m.num_faces()));
    double a = w(rng), b = w(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 on = (1 - a - b) * m.vertex(F(f, 0)) + a * m.vertex(F(f, 1)) + b * m.vertex(F(f, 2));
    queries.push_back(on + Vec3(off(rng), off(rng), off(rng)));
  }
  for (Index v = 0; v < m.num_vertices(); v += 37) queries.push_back(m.vertex(v));
  for (int k = 0; k < 100; ++k) queries.push_back(Vec3(3 * u(rng), 3 * u(rng), 3 * u(rng)));
  for (const Vec3& q : queries) {
    SurfacePoint best;
    for (Index f = 0; f < m.num_faces(); ++f) {
      const TrianglePoint tp =
          closest_point_on_triangle(q, m.vertex(F(f, 0)), m.vertex(F(f, 1)), m.vertex(F(f, 2)));
      const double d = std::sqrt(tp.squared_distance);
      if (d < best.distance || (d == best.distance && f < best.face))
        best = {f, tp.weights, tp.point, d};
    }
    const SurfacePoint p = index.closest_point(q);
    ASSERT_EQ(p.face, best.face);
    EXPECT_EQ(p.distance, best.distance);
    EXPECT_EQ(p.point, best.point);
    EXPECT_EQ(p.weights, best.weights);
  }
}

TEST(SurfaceIndex, RadiusLimitsTheSearch) {
  const Mesh m = bumpy_torus(20, 12);
  const SurfaceIndex index(m);
  const Vec3 far(0, 0, 5);
  EXPECT_FALSE(index.closest_point(far, 1.0).found());
  EXPECT_TRUE(index.closest_point(far, 10.0).found());
  // Batched queries agree with single ones.
  Points q(3, 3);
  q << 0, 0, 5, 1, 0, 0.5, -1.2, 0.1, 0;
  const auto all = index.closest_points(q);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(all[i].face, index.closest_point(q.row(i).transpose()).face);
  }
}

TEST(SurfaceIndex, RayHitsTheTorusTube) {
  const Mesh m = bumpy_torus(60, 30);
  const SurfaceIndex index(m);
  const RayHit h = index.intersect(Vec3(1, 0, 5), Vec3(0, 0, -1));
  ASSERT_TRUE(h.hit());
  EXPECT_GT(h.t, 4.5);
  EXPECT_LT(h.t, 4.8);
  EXPECT_NEAR(h.weights.sum(), 1, 1e-6);
  EXPECT_FALSE(index.intersect(Vec3(0, 0, 5), Vec3(0, 0, -1)).hit());  // through the hole
}

TEST(PointIndex, MatchesExhaustiveSearch) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  Points pts(2000, 3);
  for (Index i = 0; i < pts.rows(); ++i) pts.row(i) << g(rng), g(rng), g(rng);
  const PointIndex index(pts);
  EXPECT_EQ(index.size(), 2000);
  Points queries(500, 3);
  for (Index i = 0; i < queries.rows(); ++i) queries.row(i) << g(rng), g(rng), g(rng);
  const auto answers = index.nearest_all(queries);
  for (Index k = 0; k < queries.rows(); ++k) {
    Index best = -1;
    double bd = INFINITY;
    for (Index i = 0; i < pts.rows(); ++i) {
      const double d = (pts.row(i) - queries.row(k)).norm();
      if (d < bd) bd = d, best = i;
    }
    EXPECT_EQ(answers[k].index, best);
    EXPECT_NEAR(answers[k].distance, bd, 1e-14);
  }
}

TEST(PointIndex, WithinMatchesExhaustiveSearch) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  Points pts(3000, 3);
  for (Index i = 0; i < pts.rows(); ++i) pts.row(i) << g(rng), g(rng), g(rng);
  const PointIndex index(pts);
  for (int k = 0; k < 50; ++k) {
    const Vec3 q(g(rng), g(rng), g(rng));
    const double radius = 0.1 + 0.02 * k;
    std::vector<Index> expected;
    for (Index i = 0; i < pts.rows(); ++i) {
      if ((pts.row(i).transpose() - q).norm() <= radius) expected.push_back(i);
    }
    EXPECT_EQ(index.within(q, radius), expected) << "query " << k;
  }
  EXPECT_TRUE(index.within(Vec3(100, 0, 0), 1.0).empty());
  EXPECT_EQ(index.within(Vec3(pts.row(7).transpose()), 0.0), std::vector<Index>{7});
}

TEST(PointIndex, ExactHitAndEmptySet) {
  Points pts(3, 3);
  pts << 0, 0, 0, 1e-9, 0, 0, 5, 5, 5;
  const PointIndex index(pts);
  EXPECT_EQ(index.nearest(Vec3(1e-9, 0, 0)).index, 1);  // beyond float resolution of the cull
  EXPECT_EQ(index.nearest(Vec3(0, 0, 0)).index, 0);
  const PointIndex empty{Points(0, 3)};
  EXPECT_FALSE(empty.nearest(Vec3(0, 0, 0)).found());
}

}  // namespace lsmap
