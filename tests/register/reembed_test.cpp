// The local re-embedding: a region inverted on a curved target is flattened, embedded by a Tutte
// solve with its rim fixed and lifted back onto the target; flip-free maps, held vertices and
// parts whose rim is too curved stay as they are.
#include "lsmap/register/reembed.h"

#include <gtest/gtest.h>

#include "lsmap/core/error.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/untangle.h"
#include "procedural.h"

namespace lsmap {
namespace {

using test::count;
using test::MirroredPatch;

// MirroredPatch's grid and its inverted patch bent about the y axis (radius 2: the target's
// normals turn by up to 57 degrees across it): the source is the flat grid, the target the bent
// one, M' the bent mirrored copy.
struct BentPatch {
  MirroredPatch flat;
  Mesh target;
  Points mapped;
  explicit BentPatch(Scalar radius = 0.35)
      : flat(radius),
        target(test::bend(flat.grid.vertices(), 2), flat.grid.faces(), {}, {}, "bent grid"),
        mapped(test::bend(flat.mirrored, 2)) {}
  // The vertices farther from the patch than its rings could reach (7 rings of 0.1).
  bool beyond(Index i) const {
    const Scalar dx = flat.grid.vertices()(i, 0) - 1, dy = flat.grid.vertices()(i, 1) - 1;
    return std::sqrt(dx * dx + dy * dy) > flat.radius + 0.1 * 7 * std::sqrt(2.0);
  }
};

TEST(Reembed, AnInvertedPatchOnACurvedTargetIsUntangledOntoIt) {
  const BentPatch s;
  const auto& [index, target, topo, model] = test::PassSetup(s.flat.grid, s.target);
  const Index n = s.flat.grid.num_vertices();
  std::vector<std::uint8_t> locked(static_cast<std::size_t>(n), 0);
  locked[0] = 1;
  Points P = s.mapped;
  const Index before = count(flipped_faces(s.flat.grid.faces(), P, target));
  ASSERT_GT(before, 20);  // the planted inversion
  ReembedOptions o;
  o.max_region_share = 0.6;  // the patch and its rings are about a third of the grid
  const ReembedResult r = reembed_flipped_regions(s.flat.grid, topo, target, model, P, locked, o);
  EXPECT_EQ(r.flipped_before, before);
  EXPECT_EQ(r.flipped_after, 0);
  EXPECT_EQ(count(flipped_faces(s.flat.grid.faces(), P, target)), 0);
  EXPECT_EQ(count(folded_face_flags(s.flat.grid, topo, P)), 0);
  EXPECT_GE(r.parts_kept, 1);
  EXPECT_GE(r.parts_injective, 1);
  EXPECT_EQ(r.parts_curved, 0);
  EXPECT_GT(r.vertices_moved, 0);
  // Given the faces nearest the centroids (the pipeline's measure has them): the same result,
  // bit for bit.
  const std::vector<Index> centroid_faces = test::centroid_faces(s.flat.grid, s.mapped, index);
  Points Q = s.mapped;
  const ReembedResult rq =
      reembed_flipped_regions(s.flat.grid, topo, target, model, Q, locked, o, &centroid_faces);
  EXPECT_TRUE((Q.array() == P.array()).all());
  EXPECT_EQ(rq.flipped_before, r.flipped_before);
  EXPECT_EQ(rq.flipped_after, r.flipped_after);
  EXPECT_EQ(rq.parts_kept, r.parts_kept);
  EXPECT_EQ(rq.rounds, r.rounds);
  // Every vertex on the target (the bent cylinder of radius 2 about the line x = 0, z = 2);
  // the vertices beyond the rings and the locked one bit-identical.
  for (Index i = 0; i < n; ++i) {
    EXPECT_NEAR(std::hypot(P(i, 0), P(i, 2) - 2), 2, 1e-3) << i;
    if (s.beyond(i) || i == 0) {
      EXPECT_EQ(P.row(i), s.mapped.row(i)) << i;
    }
  }
}

// The guard (flipped_parts.h, shared with the relaxation): a part that does not meet its
// distance rule goes back where it was, bit for bit, and its flags are not taken.
TEST(Reembed, TheGuardPutsBackEveryPartThatMissesItsDistanceRule) {
  const BentPatch s;
  const auto& [index, target, topo, model] = test::PassSetup(s.flat.grid, s.target);
  Points P = s.mapped;
  ReembedOptions o;
  o.max_region_share = 0.6;
  o.distance_floor_edges = -1;  // a mean distance below minus an edge: no move can meet it
  const ReembedResult r = reembed_flipped_regions(s.flat.grid, topo, target, model, P, {}, o);
  EXPECT_GE(r.parts, 1);
  EXPECT_EQ(r.parts_kept, 0);
  EXPECT_EQ(r.vertices_moved, 0);
  EXPECT_EQ(r.rounds, 1);  // nothing kept: no second round
  EXPECT_EQ(r.flipped_after, r.flipped_before);
  EXPECT_TRUE((P.array() == s.mapped.array()).all());
}

TEST(Reembed, AWidePatchIsUntangledByOneSolve) {
  // A patch 13 vertices across, one round: one Tutte solve per part, no sweeps.
  const BentPatch s(0.65);
  const auto& [index, target, topo, model] = test::PassSetup(s.flat.grid, s.target);
  Points P = s.mapped;
  ReembedOptions o;
  o.max_region_share = 0.9;
  o.rounds = 1;
  const ReembedResult r = reembed_flipped_regions(s.flat.grid, topo, target, model, P, {}, o);
  EXPECT_GT(r.flipped_before, 100);
  EXPECT_EQ(r.flipped_after, 0);
  EXPECT_EQ(r.folded_after, 0);
  EXPECT_EQ(r.rounds, 1);
}

TEST(Reembed, APatchTooCurvedForAPlaneIsUntangledByTheMembrane) {
  // Every rim counts as curved (normals within half a degree): each part is solved in space with
  // its rim fixed and lifted onto the cylinder along the membrane's normals.
  const BentPatch s;
  const auto& [index, target, topo, model] = test::PassSetup(s.flat.grid, s.target);
  Points P = s.mapped;
  ReembedOptions o;
  o.max_region_share = 0.6;
  o.max_rim_angle_degrees = 0.5;
  const ReembedResult r = reembed_flipped_regions(s.flat.grid, topo, target, model, P, {}, o);
  EXPECT_GT(r.flipped_before, 20);
  EXPECT_EQ(r.parts_curved, r.parts);
  EXPECT_EQ(r.parts_injective, 0);
  EXPECT_GE(r.parts_kept, 1);
  EXPECT_EQ(r.flipped_after, 0);
  EXPECT_EQ(r.folded_after, 0);
  for (Index i = 0; i < P.rows(); ++i) {
    EXPECT_NEAR(std::hypot(P(i, 0), P(i, 2) - 2), 2, 1e-3) << i;
    if (s.beyond(i)) {
      EXPECT_EQ(P.row(i), s.mapped.row(i)) << i;
    }
  }
}

TEST(Reembed, LeavesFlipFreeMapsHeldVerticesAndCurvedRimsAlone) {
  const BentPatch s;
  const auto& [index, target, topo, model] = test::PassSetup(s.flat.grid, s.target);
  const Index n = s.flat.grid.num_vertices();
  Points P = s.target.vertices();
  ReembedResult r = reembed_flipped_regions(s.flat.grid, topo, target, model, P, {});
  EXPECT_EQ(r.flipped_before, 0);
  EXPECT_EQ(r.rounds, 0);
  EXPECT_EQ(P, s.target.vertices());
  ReembedOptions o;
  o.max_region_share = 0.6;
  // Everything locked: nothing to move.
  const std::vector<std::uint8_t> all(static_cast<std::size_t>(n), 1);
  P = s.mapped;
  r = reembed_flipped_regions(s.flat.grid, topo, target, model, P, all, o);
  EXPECT_GT(r.flipped_before, 0);
  EXPECT_EQ(r.parts, 0);
  EXPECT_EQ(P, s.mapped);
  // A rim whose normals must agree within half a degree, and no membrane: every part is too
  // curved for a plane and is left as it is.
  o.max_rim_angle_degrees = 0.5;
  o.curved_membrane = false;
  P = s.mapped;
  r = reembed_flipped_regions(s.flat.grid, topo, target, model, P, {}, o);
  EXPECT_GT(r.parts, 0);
  EXPECT_EQ(r.parts_curved, r.parts);
  EXPECT_EQ(r.parts_kept, 0);
  EXPECT_EQ(P, s.mapped);
}

TEST(Reembed, BadRowCountsThrow) {
  const BentPatch s;
  const auto& [index, target, topo, model] = test::PassSetup(s.flat.grid, s.target);
  Points P = s.mapped.topRows(10);
  EXPECT_THROW(reembed_flipped_regions(s.flat.grid, topo, target, model, P, {}), InputError);
  P = s.mapped;
  const std::vector<std::uint8_t> few(3, 0);
  EXPECT_THROW(reembed_flipped_regions(s.flat.grid, topo, target, model, P, few), InputError);
}

}  // namespace
}  // namespace lsmap
