// The surface relaxation: faces inverted on the target's surface are untangled by moving their
// vertices toward their neighbours on the surface; flip-free maps and held vertices stay.
#include "lsmap/register/relax.h"

#include <gtest/gtest.h>

#include "lsmap/core/error.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/untangle.h"
#include "procedural.h"

namespace lsmap {
namespace {

using test::count;
using test::MirroredPatch;

TEST(Relax, AnInvertedPatchOnTheSurfaceIsUntangledAndStaysOnIt) {
  for (const bool mean_value : {true, false}) {
    const MirroredPatch s;
    const auto& [index, target, topo, model] = test::PassSetup(s.grid, s.grid);
    const Index n = s.grid.num_vertices();
    std::vector<std::uint8_t> locked(static_cast<std::size_t>(n), 0);
    locked[0] = 1;
    Points P = s.mirrored;
    const Index before = count(flipped_faces(s.grid.faces(), P, target));
    ASSERT_GT(before, 20);  // the planted inversion
    RelaxOptions o;
    o.mean_value_weights = mean_value;
    o.max_region_share = 0.6;  // the patch and its rings are about a third of the grid
    const RelaxResult r = relax_flipped_faces(s.grid, topo, target, model, P, locked, o);
    EXPECT_EQ(r.flipped_before, before);
    EXPECT_EQ(r.flipped_after, 0) << mean_value;
    EXPECT_EQ(count(flipped_faces(s.grid.faces(), P, target)), 0);
    EXPECT_EQ(count(folded_face_flags(s.grid, topo, P)), 0);
    EXPECT_GE(r.parts_kept, 1);
    EXPECT_GT(r.vertices_moved, 0);
    // Given the faces nearest the centroids (the pipeline's measure has them): the same result,
    // bit for bit, and its count of what is left agrees with a full test.
    const std::vector<Index> centroid_faces = test::centroid_faces(s.grid, s.mirrored, index);
    Points Q = s.mirrored;
    const RelaxResult rq =
        relax_flipped_faces(s.grid, topo, target, model, Q, locked, o, &centroid_faces);
    EXPECT_TRUE((Q.array() == P.array()).all());
    EXPECT_EQ(rq.flipped_before, r.flipped_before);
    EXPECT_EQ(rq.flipped_after, r.flipped_after);
    EXPECT_EQ(rq.parts_kept, r.parts_kept);
    EXPECT_EQ(rq.rounds, r.rounds);
    // Every vertex still on the plane; the vertices beyond the patch's rings (at most 4 rings of
    // 0.1 in the two rounds) and the locked one bit-identical.
    for (Index i = 0; i < n; ++i) {
      EXPECT_LT(std::abs(P(i, 2)), 1e-12) << i;
      const Scalar dx = s.grid.vertices()(i, 0) - 1, dy = s.grid.vertices()(i, 1) - 1;
      if (std::sqrt(dx * dx + dy * dy) > s.radius + 0.1 * 5 * std::sqrt(2.0)) {
        EXPECT_EQ(P.row(i), s.mirrored.row(i)) << i;
      }
    }
  }
}

// The guard (flipped_parts.h, shared with the re-embedding): a part that does not meet its
// distance rule goes back where it was, bit for bit, and its flags are not taken.
TEST(Relax, TheGuardPutsBackEveryPartThatMissesItsDistanceRule) {
  const MirroredPatch s;
  const auto& [index, target, topo, model] = test::PassSetup(s.grid, s.grid);
  Points P = s.mirrored;
  RelaxOptions o;
  o.max_region_share = 0.6;
  o.distance_floor_edges = -1;  // a mean distance below minus an edge: no move can meet it
  const RelaxResult r = relax_flipped_faces(s.grid, topo, target, model, P, {}, o);
  EXPECT_GE(r.parts, 1);
  EXPECT_EQ(r.parts_kept, 0);
  EXPECT_EQ(r.vertices_moved, 0);
  EXPECT_EQ(r.rounds, 1);  // nothing kept: no second round
  EXPECT_EQ(r.flipped_after, r.flipped_before);
  EXPECT_TRUE((P.array() == s.mirrored.array()).all());
}

TEST(Relax, LeavesAFlipFreeMapAndHeldVerticesAlone) {
  const MirroredPatch s;
  const auto& [index, target, topo, model] = test::PassSetup(s.grid, s.grid);
  const Index n = s.grid.num_vertices();
  Points P = s.grid.vertices();
  RelaxResult r = relax_flipped_faces(s.grid, topo, target, model, P, {});
  EXPECT_EQ(r.flipped_before, 0);
  EXPECT_EQ(r.rounds, 0);
  EXPECT_EQ(P, s.grid.vertices());
  RelaxOptions o;
  o.max_region_share = 0.6;
  // Everything locked: nothing to move, the inverted patch stays bit for bit.
  const std::vector<std::uint8_t> all(static_cast<std::size_t>(n), 1);
  P = s.mirrored;
  r = relax_flipped_faces(s.grid, topo, target, model, P, all, o);
  EXPECT_GT(r.flipped_before, 0);
  EXPECT_EQ(r.parts, 0);
  EXPECT_EQ(P, s.mirrored);
  // A guard that no part can pass (no sweep: nothing changes, so nothing drops) leaves it too.
  o.sweeps = 0;
  P = s.mirrored;
  r = relax_flipped_faces(s.grid, topo, target, model, P, {}, o);
  EXPECT_GT(r.parts, 0);
  EXPECT_EQ(r.parts_kept, 0);
  EXPECT_EQ(P, s.mirrored);
}

TEST(Relax, BadRowCountsThrow) {
  const MirroredPatch s;
  const auto& [index, target, topo, model] = test::PassSetup(s.grid, s.grid);
  Points P = s.mirrored.topRows(10);
  EXPECT_THROW(relax_flipped_faces(s.grid, topo, target, model, P, {}), InputError);
  P = s.mirrored;
  const std::vector<std::uint8_t> few(3, 0);
  EXPECT_THROW(relax_flipped_faces(s.grid, topo, target, model, P, few), InputError);
}

}  // namespace
}  // namespace lsmap
