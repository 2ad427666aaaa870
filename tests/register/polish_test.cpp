// The vertex polish: single vertices pushed across a neighbour on the target's surface are moved
// back one at a time; no move adds a flipped face; flip-free maps and held vertices stay.
#include "lsmap/register/polish.h"

#include <gtest/gtest.h>

#include "lsmap/core/error.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/untangle.h"
#include "procedural.h"

namespace lsmap {
namespace {

using test::count;
using test::PoppedVertices;

TEST(Polish, PoppedVerticesAreMovedBackOntoTheSurfaceAndNothingElseMoves) {
  const PoppedVertices s;
  const SurfaceIndex index(s.grid);
  const TargetSurface target(s.grid, index, false);
  const EdgeTopology topo = edges(s.grid);
  const Index n = s.grid.num_vertices();
  Points P = s.popped;
  const Index flipped = count(flipped_faces(s.grid.faces(), P, target));
  const Index folded = count(folded_face_flags(s.grid, topo, P));
  ASSERT_GE(flipped, static_cast<Index>(s.moved.size()));  // the planted faults
  ASSERT_GT(folded, 0);
  // One of them held: it and its faces stay as they are.
  std::vector<std::uint8_t> locked(static_cast<std::size_t>(n), 0);
  const Index held = s.moved.front();
  locked[static_cast<std::size_t>(held)] = 1;
  const Index held_flipped = [&] {
    Points Q = s.grid.vertices();
    Q.row(held) = s.popped.row(held);
    return count(flipped_faces(s.grid.faces(), Q, target));
  }();
  ASSERT_GT(held_flipped, 0);
  const PolishResult r = polish_flips_and_folds(s.grid, topo, target, P, locked);
  EXPECT_EQ(r.flipped_before, flipped);
  EXPECT_EQ(r.folded_before, folded);
  EXPECT_GT(r.moves_kept, 0);
  // Its counts are those of a full test, and only the held vertex's faults are left.
  EXPECT_EQ(r.flipped_after, count(flipped_faces(s.grid.faces(), P, target)));
  EXPECT_EQ(r.folded_after, count(folded_face_flags(s.grid, topo, P)));
  EXPECT_LE(r.flipped_after, held_flipped);
  EXPECT_LT(r.flipped_after + r.folded_after, flipped + folded);
  EXPECT_EQ(P.row(held), s.popped.row(held));
  for (Index i = 0; i < n; ++i) {
    EXPECT_LT(std::abs(P(i, 2)), 1e-12) << i;  // still on the plane
    // Only the pushed vertices and their neighbours (within three rings of a pushed one) may move.
    bool close = false;
    for (Index v : s.moved)
      close = close || (s.grid.vertices().row(i) - s.grid.vertices().row(v)).norm() < 0.3;
    if (!close) {
      EXPECT_EQ(P.row(i), s.popped.row(i)) << i;
    }
  }
  // Given the faces nearest the centroids: the same result, bit for bit.
  const std::vector<Index> centroid_faces = test::centroid_faces(s.grid, s.popped, index);
  Points Q = s.popped;
  const PolishResult rq =
      polish_flips_and_folds(s.grid, topo, target, Q, locked, {}, &centroid_faces);
  EXPECT_TRUE((Q.array() == P.array()).all());
  EXPECT_EQ(rq.moves_kept, r.moves_kept);
  EXPECT_EQ(rq.flipped_after, r.flipped_after);
}

TEST(Polish, NoMoveAddsAFlippedFace) {
  // Every sweep count: after each, no more flipped faces than before it, and fewer flipped +
  // folded faces whenever a vertex moved.
  const PoppedVertices s;
  const SurfaceIndex index(s.grid);
  const TargetSurface target(s.grid, index, false);
  const EdgeTopology topo = edges(s.grid);
  Points P = s.popped;
  for (int sweep = 0; sweep < 4; ++sweep) {
    PolishOptions o;
    o.sweeps = 1;
    const PolishResult r = polish_flips_and_folds(s.grid, topo, target, P, {}, o);
    EXPECT_LE(r.flipped_after, r.flipped_before) << sweep;
    if (r.moves_kept > 0) {
      EXPECT_LT(r.flipped_after + r.folded_after, r.flipped_before + r.folded_before) << sweep;
    }
  }
  EXPECT_EQ(count(flipped_faces(s.grid.faces(), P, target)), 0);
  EXPECT_EQ(count(folded_face_flags(s.grid, topo, P)), 0);
}

TEST(Polish, LeavesFlipFreeMapsAndLockedVerticesAlone) {
  const PoppedVertices s;
  const SurfaceIndex index(s.grid);
  const TargetSurface target(s.grid, index, false);
  const EdgeTopology topo = edges(s.grid);
  Points P = s.grid.vertices();
  PolishResult r = polish_flips_and_folds(s.grid, topo, target, P, {});
  EXPECT_EQ(r.flipped_before + r.folded_before, 0);
  EXPECT_EQ(r.sweeps, 0);
  EXPECT_EQ(P, s.grid.vertices());
  const std::vector<std::uint8_t> all(static_cast<std::size_t>(s.grid.num_vertices()), 1);
  P = s.popped;
  r = polish_flips_and_folds(s.grid, topo, target, P, all);
  EXPECT_GT(r.flipped_before, 0);
  EXPECT_EQ(r.moves_kept, 0);
  EXPECT_EQ(r.flipped_after, r.flipped_before);
  EXPECT_EQ(P, s.popped);
}

TEST(Polish, BadRowCountsThrow) {
  const PoppedVertices s;
  const SurfaceIndex index(s.grid);
  const TargetSurface target(s.grid, index, false);
  const EdgeTopology topo = edges(s.grid);
  Points P = s.popped.topRows(10);
  EXPECT_THROW(polish_flips_and_folds(s.grid, topo, target, P, {}), InputError);
  P = s.popped;
  const std::vector<std::uint8_t> few(3, 0);
  EXPECT_THROW(polish_flips_and_folds(s.grid, topo, target, P, few), InputError);
}

}  // namespace
}  // namespace lsmap
