// The data term's pairs: closest points on a plane, the normal, distance and boundary tests,
// the local re-projection agreeing with the BVH query, and the search along the normal for a
// vertex whose closest point lies on the opposite sheet of a thin part.
#include "lsmap/register/correspondences.h"

#include <gtest/gtest.h>

#include "procedural.h"

namespace lsmap {
namespace {

TEST(Correspondences, ClosestPointsOnAPlaneAndTheRejections) {
  const Mesh plane = test::grid(11, 11, 1, 1);  // z = 0, normals +z, spacing 0.1
  const SurfaceIndex index(plane);
  const TargetSurface target(plane, index, false);
  // 110 + 110 axis edges of 0.1 and 100 diagonals.
  EXPECT_NEAR(target.mean_edge_length, (220 * 0.1 + 100 * 0.1 * std::sqrt(2.0)) / 320, 1e-12);
  Points P(5, 3), N(5, 3);
  P << 0.55, 0.45, 0.02,  // above the plane: pair (0.55, 0.45, 0)
      0.35, 0.25, -0.01,  // below: pair (0.35, 0.25, 0)
      0.5, 0.5, 0.03,     // facing the wrong way: rejected by the normal test
      0.2, 0.8, 0.5,      // far away: rejected by the distance test
      0.5, 1.0, 0.01;     // over the rim: rejected as a boundary hit
  N << 0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 1, 0, 0, 1;
  const CorrespondenceOptions opt;
  const Correspondences c = find_correspondences(target, P, N, opt);
  EXPECT_EQ(c.accepted, (std::vector<std::uint8_t>{1, 1, 0, 0, 0}));
  EXPECT_LT((c.targets.row(0) - Vec3(0.55, 0.45, 0).transpose()).norm(), 1e-15);
  EXPECT_LT((c.targets.row(1) - Vec3(0.35, 0.25, 0).transpose()).norm(), 1e-15);
  EXPECT_EQ(c.targets.row(2), P.row(2));  // rejected: its own position
  EXPECT_EQ(c.rejected_normal, 1);
  EXPECT_EQ(c.rejected_distance, 1);
  EXPECT_EQ(c.rejected_boundary, 1);
  // A source boundary vertex may land on the rim; a skipped vertex is left out.
  const Correspondences d =
      find_correspondences(target, P, N, opt, {kSkipVertex, 0, 0, 0, kMayHitBoundary});
  EXPECT_EQ(d.accepted, (std::vector<std::uint8_t>{0, 1, 0, 0, 1}));
}

TEST(Correspondences, LocalReProjectionAgreesWithTheBvhQuery) {
  const Mesh flat = test::grid(21, 21, 2, 2);
  const Mesh target = flat.with_vertices(test::bend(flat.vertices(), 1.0));
  const SurfaceIndex index(target);
  const TargetSurface surface(target, index, false);
  Points P = target.vertices();
  for (Index i = 0; i < P.rows(); ++i) P(i, 1) += 0.013 * std::sin(7.0 * i), P(i, 2) += 0.02;
  const Points N = vertex_normals(P, target.faces());
  CorrespondenceOptions opt;
  const Correspondences first = find_correspondences(surface, P, N, opt);
  EXPECT_EQ(first.exact_queries, P.rows());
  // Move every vertex by a third of an edge: all re-projected locally, same answers as exact.
  Points Q = P;
  Q.col(0).array() += 0.03;
  const Correspondences local = find_correspondences(surface, Q, N, opt, {}, true, &first);
  EXPECT_EQ(local.exact_queries, 0);
  opt.local_search_edges = 0;
  const Correspondences exact = find_correspondences(surface, Q, N, opt, {}, true, &first);
  EXPECT_EQ(exact.exact_queries, Q.rows());
  for (Index i = 0; i < Q.rows(); ++i)
    EXPECT_NEAR(local.hits[static_cast<std::size_t>(i)].distance,
                exact.hits[static_cast<std::size_t>(i)].distance, 1e-14)
        << i;
}

TEST(Correspondences, AVertexAgainstTheOppositeSheetIsPairedWithItsOwn) {
  const Mesh slab = test::thin_slab();
  const SurfaceIndex index(slab);
  const TargetSurface target(slab, index, false);
  Points P(4, 3), N(4, 3);
  P << 0.55, 0.45, -0.007,  // inside, nearer the lower sheet, facing up: its sheet is the upper
      0.35, 0.25, -0.013,   // outside below the lower sheet, facing up: through it, to the upper
      0.25, 0.65, -0.012,   // facing down, below the lower sheet: its closest point is right
      0.45, 0.55, 0.004;    // facing down, inside nearer the upper sheet: down to the lower
  N << 0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, -1;
  CorrespondenceOptions opt;
  const Correspondences c = find_correspondences(target, P, N, opt);
  EXPECT_EQ(c.accepted, (std::vector<std::uint8_t>{1, 1, 1, 1}));
  EXPECT_EQ(c.rejected_normal, 0);
  const Vec3 expected[4] = {
      {0.55, 0.45, 0.01}, {0.35, 0.25, 0.01}, {0.25, 0.65, -0.01}, {0.45, 0.55, -0.01}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT((c.targets.row(i) - expected[i].transpose()).norm(), 1e-6) << i;
    EXPECT_NEAR(c.hits[static_cast<std::size_t>(i)].distance,
                (expected[i] - P.row(i).transpose()).norm(), 1e-6)
        << i;
    EXPECT_EQ(c.hits[static_cast<std::size_t>(i)].face >= slab.num_faces() / 2, i >= 2) << i;
  }
  // Without the search (the previous rule) the first, second and fourth are only rejected ...
  opt.normal_ray_search_edges = 0;
  const Correspondences r = find_correspondences(target, P, N, opt);
  EXPECT_EQ(r.accepted, (std::vector<std::uint8_t>{0, 0, 1, 0}));
  EXPECT_EQ(r.rejected_normal, 3);
  // Their distance test is 3 times looser: the only closest-point pair (0.002) sets the limit
  // to max(3 * 0.002, 0.05 edges = 0.0059) = 0.006, so 0.017 and 0.014 pass (< 0.018) and
  // 0.023 does not.
  opt.normal_ray_search_edges = 20;
  opt.min_outlier_distance_edges = 0.05;
  const Correspondences t = find_correspondences(target, P, N, opt);
  EXPECT_EQ(t.accepted, (std::vector<std::uint8_t>{1, 0, 1, 1}));
  EXPECT_EQ(t.rejected_distance, 1);
  opt.min_outlier_distance_edges = 1;
  // ... and so they are when their sheet is beyond the reach (0.1 edges = 0.01 < 0.017).
  opt.normal_ray_search_edges = 0.1;
  const Correspondences s = find_correspondences(target, P, N, opt);
  EXPECT_EQ(s.accepted[0], 0);
  EXPECT_EQ(s.accepted[1], 0);
}

}  // namespace
}  // namespace lsmap
