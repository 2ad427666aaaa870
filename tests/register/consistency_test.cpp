// The two-sided consistency step: the inverse estimate from the reverse map, the disagreement,
// and make_consistent() on a planted turned-over region (put back), a consistent map (left
// bit-identical) and regions where the inverse estimate is not the better side (left alone).
#include "lsmap/register/consistency.h"

#include <gtest/gtest.h>

#include "lsmap/core/error.h"
#include "lsmap/register/on_sheet.h"
#include "lsmap/register/untangle.h"
#include "lsmap/solve/cholesky.h"
#include "procedural.h"

namespace lsmap {
namespace {

using test::count;
using test::FoldedStrip;

// The inverse estimate of an exact reverse map: every vertex at its own image.
std::vector<SurfacePoint> exact_inverse(const Mesh& source, const Mesh& target) {
  const Mesh reverse = target.with_vertices(source.vertices());
  const SurfaceIndex index(reverse);
  return inverse_estimate(source, target, reverse, index);
}

TEST(Consistency, TheInverseEstimateEvaluatesTheReverseMapsLocationOnTheTarget) {
  const Mesh flat = test::grid(21, 6, 2, 0.5);
  const Mesh bent = flat.with_vertices(test::bend(flat.vertices(), 1.0));
  // M2' = the bent mesh's connectivity at the flat positions: each flat vertex lies on its own
  // vertex of M2', so its estimate is that vertex of the bent mesh.
  const std::vector<SurfacePoint> inv = exact_inverse(flat, bent);
  ASSERT_EQ(inv.size(), static_cast<std::size_t>(flat.num_vertices()));
  for (Index i = 0; i < flat.num_vertices(); ++i) {
    ASSERT_TRUE(inv[static_cast<std::size_t>(i)].found());
    EXPECT_LT((inv[static_cast<std::size_t>(i)].point - bent.vertex(i)).norm(), 1e-9) << i;
  }
  const Vector d = disagreement(bent.vertices(), inv, bent);
  EXPECT_LT(d.maxCoeff(), 1e-9);
  // A forward map shifted by 0.1 disagrees by 0.1 / sqrt(area) everywhere.
  Points shifted = bent.vertices();
  shifted.col(1).array() += 0.1;
  const Vector ds = disagreement(shifted, inv, bent);
  EXPECT_NEAR(ds.minCoeff(), 0.1 / std::sqrt(bent.area()), 1e-9);
  EXPECT_NEAR(ds.maxCoeff(), 0.1 / std::sqrt(bent.area()), 1e-9);
  // The reverse map must have the target's connectivity; one estimate per forward row.
  const Mesh other = test::grid(5, 5, 1, 1);
  const SurfaceIndex other_index(other);
  EXPECT_THROW(inverse_estimate(flat, bent, other, other_index), InputError);
  EXPECT_THROW(disagreement(shifted.topRows(3), inv, bent), InputError);
}

TEST(Consistency, ATurnedOverRegionIsPulledToTheInverseEstimateAndPutBack) {
  const FoldedStrip s;
  const auto& [index, target, topo, model] = test::PassSetup(s.strip, s.strip);
  const Index n = s.strip.num_vertices();
  std::vector<std::uint8_t> locked(static_cast<std::size_t>(n), 0);
  locked[0] = 1;
  const std::vector<SurfacePoint> inv = exact_inverse(s.strip, s.strip);
  Points P = s.folded;
  ConsistencyOptions o;
  o.max_region_share = 0.6;
  const ConsistencyResult r = make_consistent(s.strip, topo, target, model, P, locked, inv, {}, o);
  EXPECT_EQ(r.flipped_before, 120);
  EXPECT_EQ(r.flipped_after, 0);
  EXPECT_EQ(count(flipped_faces(s.strip.faces(), P, target)), 0);
  EXPECT_EQ(r.regions, 1);
  EXPECT_EQ(r.regions_trusted, 1);
  EXPECT_EQ(r.parts_kept, 1);
  EXPECT_LT(r.disagreement_after, 0.1 * r.disagreement_before);
  Scalar worst = 0;
  for (Index i = 0; i < n; ++i) {
    worst = std::max(worst, (P.row(i) - s.strip.vertices().row(i)).norm());
    // Beyond the region and its two rings nothing moved.
    if (s.strip.vertices()(i, 0) < 1.0) {
      EXPECT_EQ(P.row(i), s.folded.row(i)) << i;
    }
  }
  EXPECT_LT(worst, 1e-2);
  EXPECT_EQ(P.row(0), s.folded.row(0));
  // Given the faces nearest the centroids (the pipeline's measure has them), the same step with
  // fewer queries: the same result, bit for bit.
  const std::vector<Index> centroid_faces = test::centroid_faces(s.strip, s.folded, index);
  Points Q = s.folded;
  const ConsistencyResult rq =
      make_consistent(s.strip, topo, target, model, Q, locked, inv, {}, o, &centroid_faces);
  EXPECT_TRUE((Q.array() == P.array()).all());
  EXPECT_EQ(rq.flipped_after, r.flipped_after);
  EXPECT_EQ(rq.parts_kept, r.parts_kept);
  EXPECT_EQ(rq.disagreement_after, r.disagreement_after);
  // Over the budget (a quarter of the vertices by default) it is left as it is.
  P = s.folded;
  EXPECT_EQ(make_consistent(s.strip, topo, target, model, P, locked, inv, {}).parts, 0);
  EXPECT_EQ(P, s.folded);
}

TEST(Consistency, AConsistentMapAndRegionsTheInverseDoesNotImproveAreLeftBitIdentical) {
  const FoldedStrip s;
  const auto& [index, target, topo, model] = test::PassSetup(s.strip, s.strip);
  const Index n = s.strip.num_vertices();
  ConsistencyOptions o;
  o.max_region_share = 0.6;
  // Both maps agree: nothing disagrees, nothing moves.
  const std::vector<SurfacePoint> inv = exact_inverse(s.strip, s.strip);
  Points P = s.strip.vertices();
  ConsistencyResult r = make_consistent(s.strip, topo, target, model, P, {}, inv, {}, o);
  EXPECT_EQ(r.disagreeing, 0);
  EXPECT_EQ(r.parts, 0);
  EXPECT_EQ(P, s.strip.vertices());
  // The inverse estimate is the folded one: it flips more, so the region is not trusted to it.
  const std::vector<SurfacePoint> folded_inv = index.closest_points(s.folded);
  r = make_consistent(s.strip, topo, target, model, P, {}, folded_inv, {}, o);
  EXPECT_GE(r.regions, 1);
  EXPECT_EQ(r.regions_trusted, 0);
  EXPECT_EQ(P, s.strip.vertices());
  // A region slid along the strip (not turned over) is invisible to the flip rule: left alone.
  Points slid = s.strip.vertices();
  for (Index i = 0; i < n; ++i)
    if (slid(i, 0) > 2 + 1e-9)
      slid(i, 0) = std::min<Scalar>(3, slid(i, 0) + 0.3 * (slid(i, 0) - 2));
  P = slid;
  r = make_consistent(s.strip, topo, target, model, P, {}, inv, {}, o);
  EXPECT_GE(r.regions, 1);
  EXPECT_EQ(r.regions_trusted, 0);
  EXPECT_EQ(P, slid);
  // Sizes are checked.
  EXPECT_THROW(make_consistent(s.strip, topo, target, model, P, {}, {}, {}, o), InputError);
}

TEST(Consistency, AveragingPullsASlidRegionHalfwayToTheInverseEstimate) {
  // The slid region that the flip rule leaves alone (previous test): with `average` the map is
  // pulled towards the midpoint of itself and the inverse estimate (here the exact identity),
  // so its disagreement and its error against the identity drop, and nothing folds.
  const FoldedStrip s;
  const auto& [index, target, topo, model] = test::PassSetup(s.strip, s.strip);
  const Index n = s.strip.num_vertices();
  const std::vector<SurfacePoint> inv = exact_inverse(s.strip, s.strip);
  Points slid = s.strip.vertices();
  for (Index i = 0; i < n; ++i)
    if (slid(i, 0) > 2 + 1e-9)
      slid(i, 0) = std::min<Scalar>(3, slid(i, 0) + 0.3 * (slid(i, 0) - 2));
  auto error = [&](const Points& P) { return (P - s.strip.vertices()).rowwise().norm().mean(); };
  std::vector<std::uint8_t> locked(static_cast<std::size_t>(n), 0);
  locked[0] = 1;
  {
    ConsistencyOptions o;
    o.average = 0.5;
    Points P = slid;
    const ConsistencyResult r =
        make_consistent(s.strip, topo, target, model, P, locked, inv, {}, o);
    EXPECT_EQ(r.regions_trusted, 1);
    EXPECT_EQ(r.parts_kept, 1);
    EXPECT_LT(r.disagreement_after, 0.7 * r.disagreement_before);
    EXPECT_LT(error(P), 0.7 * error(slid));
    EXPECT_EQ(count(flipped_faces(s.strip.faces(), P, target)), 0);
    EXPECT_EQ(P.row(0), slid.row(0));  // locked
  }
  {
    // With what the registration's on-sheet pass left (its ordering of the unlocked vertices
    // and its stiff-stage factor, ConsistencyReuse): the same result bit for bit, the ordering
    // reused by every solve and the factor by the pass's own on-sheet pass.
    ConsistencyOptions o;
    o.average = 0.5;
    Points P = slid;
    const ConsistencyResult r =
        make_consistent(s.strip, topo, target, model, P, locked, inv, {}, o);
    SharedAnalysis analysis;
    OnSheetCache cache;
    Points before_pass = slid;
    move_onto_own_sheet(s.strip, topo, target, before_pass, &model, locked, {}, o.on_sheet, true,
                        &cache, &analysis);
    ASSERT_EQ(cache.factorizations, 1);
    ASSERT_EQ(analysis.analyses(), 1);
    const ConsistencyReuse reuse{&analysis, &cache};
    Points Q = slid;
    const ConsistencyResult rq =
        make_consistent(s.strip, topo, target, model, Q, locked, inv, {}, o, nullptr, &reuse);
    EXPECT_TRUE((Q.array() == P.array()).all());
    EXPECT_EQ(rq.parts_kept, r.parts_kept);
    EXPECT_EQ(rq.flipped_after, r.flipped_after);
    EXPECT_EQ(rq.disagreement_after, r.disagreement_after);
    EXPECT_EQ(analysis.analyses(), 1);           // no new ordering ...
    EXPECT_EQ(analysis.reuses(), 1 + o.stages);  // ... for the soft targets and each ICP stage
    EXPECT_EQ(cache.factorizations, 1);          // the on-sheet pass took the cached factor
    // A cache of another free set is refused.
    std::vector<std::uint8_t> more = locked;
    more[1] = 1;
    OnSheetCache other;
    Points R = slid;
    move_onto_own_sheet(s.strip, topo, target, R, &model, more, {}, o.on_sheet, true, &other);
    const ConsistencyReuse wrong{nullptr, &other};
    R = slid;
    EXPECT_THROW(
        make_consistent(s.strip, topo, target, model, R, locked, inv, {}, o, nullptr, &wrong),
        UsageError);
  }
  // Maps that agree are left bit-identical by the averaging too.
  ConsistencyOptions o;
  o.average = 0.5;
  Points P = s.strip.vertices();
  EXPECT_EQ(make_consistent(s.strip, topo, target, model, P, {}, inv, {}, o).parts, 0);
  EXPECT_EQ(P, s.strip.vertices());
}

}  // namespace
}  // namespace lsmap
