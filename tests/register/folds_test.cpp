// Fold detection (folds.h's definition) and the local fold repair.
#include "lsmap/register/folds.h"

#include <gtest/gtest.h>

#include "lsmap/core/error.h"
#include "procedural.h"

namespace lsmap {
namespace {

TEST(Folds, AnUndeformedOrRigidlyMovedMeshHasNoFolds) {
  const Mesh m = test::grid(9, 9, 2, 2);
  const Mesh curved = m.with_vertices(test::bend(m.vertices(), 0.5));  // more than a half turn
  const EdgeTopology topo = edges(curved);
  EXPECT_TRUE(find_folds(curved, topo, curved.vertices()).folded_faces.empty());
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(2.0, Vec3(0, 1, 1).normalized()).toRotationMatrix();
  EXPECT_TRUE(find_folds(curved, topo, curved.vertices() * Q.transpose()).folded_faces.empty());
  EXPECT_THROW(find_folds(curved, topo, Points::Zero(3, 3)), InputError);
}

TEST(Folds, ASharpCreaseOfTheSourceIsNotAFold) {
  // Fold the grid by 135 degrees about x = 1 (normals 135 degrees apart across the crease) in the
  // source itself: the deformed copy equal to the source has no fold; flattened, it has none
  // either (a crease opening up is no fold).
  const Mesh flat = test::grid(9, 5, 2, 1);
  Points V = flat.vertices();
  const Scalar a = 3 * M_PI / 4;
  for (Index i = 0; i < V.rows(); ++i)
    if (V(i, 0) > 1) {
      const Scalar r = V(i, 0) - 1;
      V(i, 0) = 1 + r * std::cos(a);
      V(i, 2) = r * std::sin(a);
    }
  const Mesh creased = flat.with_vertices(V);
  const EdgeTopology topo = edges(creased);
  EXPECT_TRUE(find_folds(creased, topo, creased.vertices()).folded_faces.empty());
  EXPECT_TRUE(find_folds(creased, topo, flat.vertices()).folded_faces.empty());
  // ... while the same crease made in a flat source is a fold: 4 edges along x = 1, 8 faces.
  const FoldReport r = find_folds(flat, topo, creased.vertices());
  EXPECT_EQ(r.fold_edges.size(), 4u);
  EXPECT_EQ(r.folded_faces.size(), 8u);
}

TEST(Folds, RepairRemovesTheFoldsOfASyntheticallyFoldedCopy) {
  const Mesh flat = test::grid(21, 21, 2, 2);  // spacing 0.1
  const Mesh m = flat.with_vertices(test::bend(flat.vertices(), 1.0));
  const EdgeTopology topo = edges(m);
  const ArapModel model = make_arap_model(m);
  // Two folds: one vertex dragged 2.5 cells along the surface, another pushed through a
  // neighbouring vertex's far side.
  const Index v1 = 10 * 21 + 10, v2 = 4 * 21 + 15;
  Points P = m.vertices();
  P.row(v1) =
      m.vertices().row(v1 + 2) + 0.5 * (m.vertices().row(v1 + 3) - m.vertices().row(v1 + 2));
  P.row(v2) = m.vertices().row(v2 + 42) + Vec3(0, 0.02, 0).transpose();
  const FoldReport before = find_folds(m, topo, P);
  ASSERT_GT(before.folded_faces.size(), 0u);
  std::vector<std::uint8_t> locked(static_cast<std::size_t>(m.num_vertices()), 0);
  locked[0] = 1;
  const Points start = P;
  const FoldRepairResult r = repair_folds(m, topo, model, P, locked);
  EXPECT_EQ(r.folds_before, static_cast<Index>(before.folded_faces.size()));
  EXPECT_EQ(r.folds_after, 0);
  EXPECT_TRUE(find_folds(m, topo, P).folded_faces.empty());
  EXPECT_GE(r.rounds, 1);
  // Only a neighbourhood moved; far vertices and the locked one kept their positions exactly.
  EXPECT_EQ(P.row(0), start.row(0));
  EXPECT_EQ(P.row(20 * 21 + 0), start.row(20 * 21 + 0));
  EXPECT_LT(r.vertices_moved, m.num_vertices() / 2);
  // The repaired vertices are back near where the undeformed surface has them.
  EXPECT_LT((P.row(v1) - m.vertices().row(v1)).norm(), 0.05);
  EXPECT_LT((P.row(v2) - m.vertices().row(v2)).norm(), 0.05);
}

TEST(Folds, RepairOfAFoldFreeCopyChangesNothing) {
  const Mesh m = test::grid(6, 6, 1, 1);
  const EdgeTopology topo = edges(m);
  Points P = m.vertices() * 2;
  const FoldRepairResult r = repair_folds(m, topo, make_arap_model(m), P, {});
  EXPECT_EQ(r.folds_before, 0);
  EXPECT_EQ(r.rounds, 0);
  EXPECT_EQ(P, Points(m.vertices() * 2));
}

}  // namespace
}  // namespace lsmap
