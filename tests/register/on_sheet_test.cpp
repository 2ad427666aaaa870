// The on-sheet pass: vertices of a thin part that lie nearer the opposite sheet are put on their
// own, a projection that would collapse a face is undone, locked vertices stay.
#include "lsmap/register/on_sheet.h"

#include <gtest/gtest.h>

#include "lsmap/core/error.h"
#include "lsmap/solve/cholesky.h"
#include "procedural.h"

namespace lsmap {
namespace {

Vec3 normal_of(const Points& V, const Triangles& F, Index f) {
  const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

// Faces of `P` whose centroid's closest point on the slab lies on the other sheet than the
// face's own (faces below m are the upper sheet's).
Index faces_nearer_the_other_sheet(const Mesh& slab, const SurfaceIndex& index, const Points& P) {
  const Index m = slab.num_faces() / 2;
  Index count = 0;
  for (Index f = 0; f < slab.num_faces(); ++f) {
    const Vec3 c =
        (P.row(slab.faces()(f, 0)) + P.row(slab.faces()(f, 1)) + P.row(slab.faces()(f, 2))) / 3;
    const SurfacePoint h = index.closest_point(c);
    if ((h.face < m) != (f < m)) ++count;
  }
  return count;
}

TEST(OnSheet, VerticesOfAThinPartNearerTheOppositeSheetGoOntoTheirOwn) {
  // The slab's two sheets (z = +-0.01) as target. M' has the upper sheet's interior sunk to
  // z = -0.004, 0.006 from the lower sheet and 0.014 from its own (facing up, so its closest
  // points fail the normal test and the search along the normal finds its sheet), the lower
  // one's at -0.011, both off the grid. The rims are on their sheets and locked (as if the slab
  // went on), and so is the upper sheet's middle vertex.
  const Mesh slab = test::thin_slab();
  const SurfaceIndex index(slab);
  const TargetSurface target(slab, index, false);
  const Index n = slab.num_vertices(), half = n / 2;
  Points P = slab.vertices();
  std::vector<std::uint8_t> locked(static_cast<std::size_t>(n), 0);
  for (Index i = 0; i < n; ++i) {
    const Index a = i % half % 11, b = i % half / 11;
    if (a == 0 || a == 10 || b == 0 || b == 10) {
      locked[static_cast<std::size_t>(i)] = 1;
      continue;
    }
    P(i, 2) = i < half ? -0.004 : -0.011;
    P(i, 0) += 0.01 * std::sin(3.0 * i);  // off the grid, so the pairs are not vertex hits
    P(i, 1) += 0.01 * std::cos(5.0 * i);
  }
  const Index pinned = 60;  // the upper sheet's middle vertex
  locked[static_cast<std::size_t>(pinned)] = 1;
  const Index free = 2 * 81 - 1;
  EXPECT_GT(faces_nearer_the_other_sheet(slab, index, P), 100);  // of the upper sheet's 200

  // The projection alone, and after the stiff ARAP stage (the default options with a model).
  const ArapModel model = make_arap_model(slab);
  for (const ArapModel* m : {static_cast<const ArapModel*>(nullptr), &model}) {
    SCOPED_TRACE(m ? "with the stiff stage" : "projection only");
    Points Q = P;
    const OnSheetResult r =
        move_onto_own_sheet(slab, edges(slab), target, Q, m, locked, CorrespondenceOptions{});
    EXPECT_EQ(r.candidates, free);
    EXPECT_EQ(r.moved, free);
    EXPECT_EQ(r.undone, 0);
    if (!m) {
      EXPECT_NEAR(r.max_move, 0.014, 1e-3);  // 0.014 up, along normals tilted by the locks
    }
    for (Index i = 0; i < n; ++i) {
      if (locked[static_cast<std::size_t>(i)]) {
        EXPECT_EQ(Q.row(i), P.row(i)) << i;
      } else {
        EXPECT_NEAR(Q(i, 2), i < half ? 0.01 : -0.01, 1e-6) << i;  // single-precision rays
      }
    }
    EXPECT_EQ(faces_nearer_the_other_sheet(slab, index, Q), 0);
    for (Index f = 0; f < slab.num_faces(); ++f)
      EXPECT_GT(normal_of(Q, slab.faces(), f).dot(normal_of(P, slab.faces(), f)), 0) << f;
  }

  // The stiff stage's factorization through a cache (RegistrationSystem's starts share one):
  // made once, reused by a pass from another start, and the results are those without it, bit
  // for bit.
  OnSheetCache cache;
  Points Q0 = P, Q1 = P, R1 = P;
  Q1.col(2).array() *= 0.5;
  R1.col(2).array() *= 0.5;
  move_onto_own_sheet(slab, edges(slab), target, Q0, &model, locked, CorrespondenceOptions{}, {},
                      true, &cache);
  EXPECT_EQ(cache.factorizations, 1);
  move_onto_own_sheet(slab, edges(slab), target, Q1, &model, locked, CorrespondenceOptions{}, {},
                      true, &cache);
  EXPECT_EQ(cache.factorizations, 1);
  Points Q = P;
  move_onto_own_sheet(slab, edges(slab), target, Q, &model, locked, CorrespondenceOptions{});
  move_onto_own_sheet(slab, edges(slab), target, R1, &model, locked, CorrespondenceOptions{});
  EXPECT_TRUE((Q0.array() == Q.array()).all());
  EXPECT_TRUE((Q1.array() == R1.array()).all());
  EXPECT_FALSE((Q1.array() == Q0.array()).all());
  // The stiff stage's matrix analyzed through a SharedAnalysis (the region untangle's solves of
  // the same free vertices share one ordering): the analysis is reused by a second pass, and the
  // results are those without it, bit for bit.
  SharedAnalysis analysis;
  Points S0 = P, S1 = P;
  S1.col(2).array() *= 0.5;
  move_onto_own_sheet(slab, edges(slab), target, S0, &model, locked, CorrespondenceOptions{}, {},
                      true, nullptr, &analysis);
  move_onto_own_sheet(slab, edges(slab), target, S1, &model, locked, CorrespondenceOptions{}, {},
                      true, nullptr, &analysis);
  EXPECT_EQ(analysis.analyses(), 1);
  EXPECT_EQ(analysis.reuses(), 1);
  EXPECT_TRUE((S0.array() == Q.array()).all());
  EXPECT_TRUE((S1.array() == R1.array()).all());
  std::vector<std::uint8_t> fewer = locked;
  fewer[static_cast<std::size_t>(pinned)] = 0;  // another set of free vertices
  EXPECT_THROW(move_onto_own_sheet(slab, edges(slab), target, Q, &model, fewer,
                                   CorrespondenceOptions{}, {}, true, &cache),
               UsageError);
}

TEST(OnSheet, AProjectionThatWouldCollapseAFaceIsTakenBack) {
  // Target: the plane z = 0. M': the grid 0.01 above it, with column 5 (x = 0.5) lifted to
  // z = 0.06 and pushed to x = 0.5998, 0.0002 short of column 6: the faces between the two
  // columns stand nearly upright. Projected straight down they would be slivers of about 0.4 %
  // of their area. Without backtracking the pass leaves both columns (every moved vertex of such
  // a face) where they were; with it (the default) they go part of the way down; every other
  // vertex goes onto the plane, and no face collapses or turns over.
  const Mesh plane = test::grid(11, 11, 1, 1);
  const SurfaceIndex index(plane);
  const TargetSurface target(plane, index, false);
  const Index n = plane.num_vertices();
  Points P = plane.vertices();
  P.col(2).array() = 0.01;
  auto column = [](Index i) { return i % 11; };
  for (Index i = 0; i < n; ++i)
    if (column(i) == 5) P(i, 0) = 0.5998, P(i, 2) = 0.06;
  const Triangles& F = plane.faces();
  // The premise: the plain projection (straight down) collapses faces.
  Points down = P;
  down.col(2).setZero();
  Index slivers = 0;
  for (Index f = 0; f < F.rows(); ++f)
    if (normal_of(down, F, f).norm() < 0.01 * normal_of(P, F, f).norm()) ++slivers;
  EXPECT_GT(slivers, 0);

  for (const int steps : {0, OnSheetOptions{}.backtrack_steps}) {
    SCOPED_TRACE(steps);
    OnSheetOptions o;
    o.backtrack_steps = steps;
    Points Q = P;
    const OnSheetResult r = move_onto_own_sheet(plane, edges(plane), target, Q, nullptr, {},
                                                CorrespondenceOptions{}, o, false);
    for (Index f = 0; f < F.rows(); ++f) {
      const Vec3 now = normal_of(Q, F, f), was = normal_of(P, F, f);
      EXPECT_GT(now.dot(was), 0) << f;
      EXPECT_GE(now.norm(), 0.01 * was.norm()) << f;
    }
    Index on_plane = 0, kept = 0, part = 0;
    for (Index i = 0; i < n; ++i) {
      if (column(i) == 5 || column(i) == 6) {
        if (Q.row(i) == P.row(i)) ++kept;
        if (Q(i, 2) > 0 && Q(i, 2) < P(i, 2)) ++part;
      } else {
        EXPECT_NEAR(Q(i, 2), 0, 1e-12) << i;
        ++on_plane;
      }
    }
    EXPECT_EQ(on_plane, n - 22);
    if (steps == 0) {
      EXPECT_GT(r.undone, 0);
      EXPECT_GE(kept, 18);  // the interior ones at least (the rim's may go too)
      EXPECT_EQ(r.moved, n - kept);
    } else {
      EXPECT_GE(part, 18);  // part of the way down
      EXPECT_EQ(r.moved, n);
    }
  }
}

TEST(OnSheet, RejectsMismatchedRows) {
  const Mesh plane = test::grid(5, 5, 1, 1);
  const SurfaceIndex index(plane);
  const TargetSurface target(plane, index, false);
  Points P = plane.vertices().topRows(3);
  EXPECT_THROW(
      move_onto_own_sheet(plane, edges(plane), target, P, nullptr, {}, CorrespondenceOptions{}),
      InputError);
  Points Q = plane.vertices();
  EXPECT_THROW(move_onto_own_sheet(plane, edges(plane), target, Q, nullptr,
                                   std::vector<std::uint8_t>(3, 0), CorrespondenceOptions{}),
               InputError);
}

}  // namespace
}  // namespace lsmap
