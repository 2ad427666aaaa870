// The region untangle: a region of M' turned over against the target is restarted from its rest
// shape and re-registered; regions it cannot improve, small ones and locked vertices stay.
#include "lsmap/register/untangle.h"

#include <gtest/gtest.h>

#include "lsmap/core/error.h"
#include "lsmap/register/registration.h"
#include "procedural.h"

namespace lsmap {
namespace {

using test::count;
using test::FoldedStrip;

TEST(Untangle, FlippedFacesAreThoseFacingAgainstTheTargetAtTheirClosestPoint) {
  const FoldedStrip s;
  const SurfaceIndex index(s.strip);
  const TargetSurface target(s.strip, index, false);
  EXPECT_EQ(count(flipped_faces(s.strip.faces(), s.strip.vertices(), target)), 0);
  EXPECT_EQ(count(flipped_faces(s.strip.faces(), s.folded, target)), 120);
  Points up = s.strip.vertices();
  up.col(2).array() += 1e-3;
  EXPECT_EQ(count(flipped_faces(s.strip.faces(), up, target)), 0);
  // From the faces nearest the centroids (flipped_share()'s queries, centroid_closest_faces()):
  // the same flags; retested on some faces after a move, those faces' full-test flags.
  const std::vector<Index> centroid_faces = test::centroid_faces(s.strip, s.folded, index);
  EXPECT_EQ(flipped_faces(s.strip.faces(), s.folded, target, centroid_faces),
            flipped_faces(s.strip.faces(), s.folded, target));
  std::vector<std::uint8_t> flags = flipped_faces(s.strip.faces(), s.folded, target);
  std::vector<Index> all(static_cast<std::size_t>(s.strip.num_faces()));
  for (Index f = 0; f < s.strip.num_faces(); ++f) all[static_cast<std::size_t>(f)] = f;
  retest_flipped_faces(s.strip.faces(), up, target, all, flags);
  EXPECT_EQ(count(flags), 0);
  // Retested around the vertices that moved (every other folded vertex put back): the full
  // test's flags of the new positions.
  const Adjacency faces_of = vertex_faces(s.strip);
  Points half = s.folded;
  std::vector<Index> moved;
  Index folded_vertices = 0;
  for (Index i = 0; i < s.strip.num_vertices(); ++i)
    if (s.folded.row(i) != s.strip.vertices().row(i) && folded_vertices++ % 2 == 0) {
      half.row(i) = s.strip.vertices().row(i);
      moved.push_back(i);
    }
  ASSERT_GT(moved.size(), 10u);
  flags = flipped_faces(s.strip.faces(), s.folded, target);
  retest_flipped_faces_around(s.strip.faces(), half, target, faces_of, moved, flags);
  EXPECT_EQ(flags, flipped_faces(s.strip.faces(), half, target));
  EXPECT_NE(flags, flipped_faces(s.strip.faces(), s.folded, target));
  EXPECT_THROW(flipped_faces(s.strip.faces(), up, target, std::vector<Index>(3, 0)), InputError);
}

TEST(Untangle, ATurnedOverRegionIsRestartedFromItsRestShapeAndPutBack) {
  const FoldedStrip s;
  const auto& [index, target, topo, model] = test::PassSetup(s.strip, s.strip);
  const Index n = s.strip.num_vertices();
  std::vector<std::uint8_t> locked(static_cast<std::size_t>(n), 0);
  locked[0] = 1;
  Points P = s.folded;
  UntangleOptions o;
  o.max_region_share = 0.6;  // the region (the end, 3 rings) is 98 of the strip's 217 vertices
  const UntangleResult r = untangle_flipped_regions(s.strip, topo, target, model, P, locked, {}, o);
  EXPECT_EQ(r.flipped_before, 120);
  EXPECT_EQ(r.flipped_after, 0);
  EXPECT_EQ(count(flipped_faces(s.strip.faces(), P, target)), 0);
  EXPECT_GE(r.regions_kept, 1);
  EXPECT_GE(r.rounds, 1);
  // The folded end is back where it belongs (the identity), the rest of the strip (beyond the
  // region's rings) and the locked vertex did not move at all.
  Scalar worst = 0;
  for (Index i = 0; i < n; ++i) {
    worst = std::max(worst, (P.row(i) - s.strip.vertices().row(i)).norm());
    if (s.strip.vertices()(i, 0) < 1.5) {
      EXPECT_EQ(P.row(i), s.folded.row(i)) << i;
    }
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_EQ(P.row(0), s.folded.row(0));
  EXPECT_GT(r.vertices_moved, 0);
  EXPECT_LT(r.vertices_moved, n / 2);
  // Given the faces nearest the centroids (the pipeline's measure has them), the same untangle
  // with fewer queries: the same result, bit for bit.
  const std::vector<Index> centroid_faces = test::centroid_faces(s.strip, s.folded, index);
  Points Q = s.folded;
  const UntangleResult rq =
      untangle_flipped_regions(s.strip, topo, target, model, Q, locked, {}, o, &centroid_faces);
  EXPECT_TRUE((Q.array() == P.array()).all());
  EXPECT_EQ(rq.flipped_before, r.flipped_before);
  EXPECT_EQ(rq.flipped_after, r.flipped_after);
  EXPECT_EQ(rq.regions_kept, r.regions_kept);
  // Over the budget (the default: a quarter of the vertices), nothing is tried.
  P = s.folded;
  EXPECT_EQ(untangle_flipped_regions(s.strip, topo, target, model, P, locked, {}).rounds, 0);
  EXPECT_EQ(P, s.folded);
}

TEST(Untangle, LeavesAFlipFreeCopyAndRegionsBelowTheSizeAlone) {
  const FoldedStrip s;
  const auto& [index, target, topo, model] = test::PassSetup(s.strip, s.strip);
  Points P = s.strip.vertices();
  P.col(2).array() += 1e-3;
  const Points start = P;
  UntangleResult r = untangle_flipped_regions(s.strip, topo, target, model, P, {}, {});
  EXPECT_EQ(r.flipped_before, 0);
  EXPECT_EQ(r.rounds, 0);
  EXPECT_EQ(P, start);
  // The folded end's 120 faces are one region: with a larger minimum it is left alone.
  P = s.folded;
  UntangleOptions o;
  o.min_faces = 121;
  r = untangle_flipped_regions(s.strip, topo, target, model, P, {}, {}, o);
  EXPECT_EQ(r.flipped_after, 120);
  EXPECT_EQ(r.regions, 0);
  EXPECT_EQ(P, s.folded);
  // ... and all of it locked: nothing to move.
  P = s.folded;
  const std::vector<std::uint8_t> all(static_cast<std::size_t>(s.strip.num_vertices()), 1);
  r = untangle_flipped_regions(s.strip, topo, target, model, P, all, {});
  EXPECT_EQ(P, s.folded);
  EXPECT_EQ(r.regions_kept, 0);
  EXPECT_THROW(untangle_flipped_regions(s.strip, topo, target, model, P,
                                        std::vector<std::uint8_t>(3, 0), {}),
               InputError);
}

TEST(Untangle, RegisterSurfaceUntanglesWhenAskedAndKeepsTheLandmarksExact) {
  // The folded strip as a registration's start, one iteration, no fold repair nor on-sheet pass:
  // the folded end stays turned over unless the untangle runs after the registration.
  const FoldedStrip s;
  const SurfaceIndex index(s.strip);
  const TargetSurface target(s.strip, index, false);
  const std::vector<MeshPoint> fixed{MeshPoint::at_vertex(0), MeshPoint::at_vertex(6 * 31),
                                     MeshPoint::at_vertex(15)};
  Points fixed_targets(3, 3);
  for (int k = 0; k < 3; ++k)
    fixed_targets.row(k) = s.strip.vertices().row(fixed[static_cast<std::size_t>(k)].vertices[0]);
  RegistrationOptions o;
  o.iterations = 1;
  o.repair_folds = false;
  o.on_sheet_pass = false;
  o.untangle.max_region_share = 0.6;
  o.untangle_regions = false;
  Points off = s.folded;
  const RegistrationStats a =
      register_surface(s.strip, s.strip, index, fixed, fixed_targets, off, o);
  EXPECT_GT(count(flipped_faces(s.strip.faces(), off, target)), 60);
  EXPECT_EQ(a.untangle.regions, 0);
  o.untangle_regions = true;
  Points on = s.folded;
  const RegistrationStats b =
      register_surface(s.strip, s.strip, index, fixed, fixed_targets, on, o);
  EXPECT_EQ(count(flipped_faces(s.strip.faces(), on, target)), 0);
  EXPECT_GT(b.untangle.flipped_before, 60);
  EXPECT_EQ(b.untangle.flipped_after, 0);
  EXPECT_GE(b.untangle.regions_kept, 1);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(on.row(fixed[static_cast<std::size_t>(k)].vertices[0]), fixed_targets.row(k));
  EXPECT_LT((on - s.strip.vertices()).rowwise().norm().maxCoeff(), 1e-3);
}

// The folded strip over a target whose end (x > 2) curves up, z = 0.2 (x - 2)^2: the restart
// puts the end back flat (its rest shape), 0.2 below the target at x = 3, so the ICP's pairs are
// what bring it onto the curve.
struct CurvedTarget {
  FoldedStrip s;
  Mesh target;
  CurvedTarget() : target(curved(s.strip), s.strip.faces(), {}, {}, "curved strip") {}
  static Points curved(const Mesh& strip) {
    Points V = strip.vertices();
    for (Index i = 0; i < V.rows(); ++i)
      if (V(i, 0) > 2) V(i, 2) = 0.2 * (V(i, 0) - 2) * (V(i, 0) - 2);
    return V;
  }
};

// Worst distance of a vertex from its partner on the target (the same vertex index).
Scalar worst_error(const Points& P, const Mesh& target) {
  return (P - target.vertices()).rowwise().norm().maxCoeff();
}

// Worst distance of a vertex from the target surface.
Scalar worst_distance(const Points& P, const SurfaceIndex& index) {
  Scalar worst = 0;
  for (const SurfacePoint& h : index.closest_points(P)) worst = std::max(worst, h.distance);
  return worst;
}

TEST(Untangle, PairsAlongTheNormalBringTheRestartedRegionOntoTheTarget) {
  const CurvedTarget c;
  const auto& [index, target, topo, model] = test::PassSetup(c.s.strip, c.target);
  UntangleOptions o;
  o.max_region_share = 0.6;
  o.repair_folds = false;  // the ICP alone brings the end onto the curve
  o.on_sheet_pass = false;
  for (const bool along : {false, true}) {
    o.pairs_along_normal = along;
    o.iterations = 0;  // restart and bend only: the end stays flat, far below the curve
    Points P = c.s.folded;
    UntangleResult r = untangle_flipped_regions(c.s.strip, topo, target, model, P, {}, {}, o);
    EXPECT_EQ(r.flipped_before, 120) << along;
    const Scalar error_bent = worst_error(P, c.target), distance_bent = worst_distance(P, index);
    EXPECT_GT(error_bent, 0.1) << along;
    EXPECT_GT(distance_bent, 0.04) << along;
    o.iterations = 12;
    P = c.s.folded;
    r = untangle_flipped_regions(c.s.strip, topo, target, model, P, {}, {}, o);
    EXPECT_EQ(r.flipped_after, 0) << along;
    EXPECT_GE(r.regions_kept, 1) << along;
    // Measured: closest points 0.045 from the partner, 1e-4 from the surface; along the normal
    // (vertical pairs, slower to converge) 0.036 and 0.029.
    EXPECT_LT(worst_error(P, c.target), 0.06) << along;
    EXPECT_LT(worst_distance(P, index), 0.6 * distance_bent) << along;
  }
}

TEST(Untangle, ARejectedRegionIsRetriedOnceWithThePairsAlongTheNormalAndGoesBackIfStillRejected) {
  const CurvedTarget c;
  const auto& [index, target, topo, model] = test::PassSetup(c.s.strip, c.target);
  UntangleOptions o;
  o.max_region_share = 0.6;
  o.rounds = 1;
  o.retry_rejected = true;
  // Kept at the first try: no retry.
  Points P = c.s.folded;
  UntangleResult r = untangle_flipped_regions(c.s.strip, topo, target, model, P, {}, {}, o);
  EXPECT_EQ(r.regions, 1);
  EXPECT_EQ(r.regions_kept, 1);
  EXPECT_EQ(r.retries, 0);
  EXPECT_EQ(r.flipped_after, 0);
  // A guard that rejects everything (no distance is small enough): one retry, rejected too, and
  // the region is back exactly where it was.
  o.distance_floor_edges = -1e9;
  P = c.s.folded;
  r = untangle_flipped_regions(c.s.strip, topo, target, model, P, {}, {}, o);
  EXPECT_EQ(r.regions, 1);
  EXPECT_EQ(r.retries, 1);
  EXPECT_EQ(r.retries_kept, 0);
  EXPECT_EQ(r.regions_kept, 0);
  EXPECT_EQ(r.flipped_after, 120);
  EXPECT_EQ(P, c.s.folded);
  // Without the retry the same guard rejects the region once.
  o.retry_rejected = false;
  P = c.s.folded;
  r = untangle_flipped_regions(c.s.strip, topo, target, model, P, {}, {}, o);
  EXPECT_EQ(r.regions, 1);
  EXPECT_EQ(r.retries, 0);
  EXPECT_EQ(P, c.s.folded);
}

// The measure of P (UntangleMeasure) as new queries give it.
UntangleMeasure measure_of(const Mesh& mesh, const Points& P, const SurfaceIndex& index) {
  return {index.closest_points(P), test::centroid_faces(mesh, P, index)};
}

// a == b entry for entry, bit for bit.
void expect_same_measure(const UntangleMeasure& a, const UntangleMeasure& b, const char* what) {
  ASSERT_EQ(a.hits.size(), b.hits.size()) << what;
  for (std::size_t v = 0; v < a.hits.size(); ++v) {
    EXPECT_EQ(a.hits[v].face, b.hits[v].face) << what << " " << v;
    EXPECT_EQ(a.hits[v].distance, b.hits[v].distance) << what << " " << v;
    EXPECT_TRUE(a.hits[v].point == b.hits[v].point) << what << " " << v;
    EXPECT_TRUE(a.hits[v].weights == b.hits[v].weights) << what << " " << v;
  }
  EXPECT_EQ(a.centroid_faces, b.centroid_faces) << what;
}

TEST(Untangle, GivenTheMeasureItQueriesLessAndLeavesTheMeasureOfItsResult) {
  const CurvedTarget c;
  const auto& [index, target, topo, model] = test::PassSetup(c.s.strip, c.target);
  UntangleOptions kept;  // the region kept (one round)
  kept.max_region_share = 0.6;
  UntangleOptions rejected = kept;  // a guard that rejects everything, over three rounds
  rejected.distance_floor_edges = -1e9;
  UntangleOptions both = kept;  // each part solved with both pairings, the better one kept
  both.retry_rejected = both.best_of_both = true;
  const std::pair<const char*, UntangleOptions> cases[] = {
      {"kept", kept}, {"rejected", rejected}, {"both", both}};
  for (const auto& [what, o] : cases) {
    Points P = c.s.folded;
    const UntangleResult r = untangle_flipped_regions(c.s.strip, topo, target, model, P, {}, {}, o);
    // With the measure of the start: the same result bit for bit, and the measure of the result.
    Points Q = c.s.folded;
    UntangleMeasure measure = measure_of(c.s.strip, Q, index);
    const UntangleResult rm =
        untangle_flipped_regions(c.s.strip, topo, target, model, Q, {}, {}, o, nullptr, &measure);
    EXPECT_TRUE((Q.array() == P.array()).all()) << what;
    EXPECT_EQ(rm.flipped_after, r.flipped_after) << what;
    EXPECT_EQ(rm.regions_kept, r.regions_kept) << what;
    EXPECT_EQ(rm.retries_kept, r.retries_kept) << what;
    EXPECT_EQ(rm.rounds, r.rounds) << what;
    expect_same_measure(measure, measure_of(c.s.strip, Q, index), what);
  }
  Points P = c.s.folded;
  UntangleMeasure wrong = measure_of(c.s.strip, P, index);
  wrong.centroid_faces.pop_back();
  EXPECT_THROW(
      untangle_flipped_regions(c.s.strip, topo, target, model, P, {}, {}, kept, nullptr, &wrong),
      InputError);
}

}  // namespace
}  // namespace lsmap
