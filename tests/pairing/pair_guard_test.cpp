// The enrichment guard: pairs whose landmark distances disagree are rejected.
#include "lsmap/pairing/pair_guard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/lsmesh/sampling.h"
#include "test_data.h"

namespace lsmap {
namespace {

// Vertex landmarks i <-> i (identity correspondence).
Landmarks identity_landmarks(const std::vector<Index>& vertices) {
  Landmarks out;
  for (Index v : vertices) out.push_back({"", MeshPoint::at_vertex(v), MeshPoint::at_vertex(v)});
  return out;
}

// A (nx+1) x (ny+1) unit grid in z = 0, vertex (i, j) = j * (nx + 1) + i.
Mesh grid(int nx, int ny) {
  Points v((nx + 1) * (ny + 1), 3);
  Triangles f(2 * nx * ny, 3);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) v.row(j * (nx + 1) + i) << i, j, 0;
  }
  Index k = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Index a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      f.row(k++) << a, b, d;
      f.row(k++) << a, d, c;
    }
  }
  return Mesh(v, f);
}

// The lowest vertex (smallest z) of each quadrant x <> 0, y <> 0: the paws of
// a TOSCA cat (x: left/right, y: head/tail, z: up).
std::array<Index, 4> paws(const Mesh& m) {
  std::array<Index, 4> best{-1, -1, -1, -1};
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Vec3 p = m.vertex(v);
    const int q = (p.x() > 0 ? 1 : 0) + (p.y() > 0 ? 2 : 0);
    if (best[q] < 0 || p.z() < m.vertex(best[q]).z()) best[q] = v;
  }
  return best;
}

}  // namespace

TEST(PairGuard, DiscrepancyIsTheWorstDisagreementOnTheNearestLandmarks) {
  // A 10 x 10 grid (sqrt(area) = 10), landmarks at (0,0), (10,0), (0,10).
  // Vertex (3,0) on M1 against (4,0) on M2, nearest = 1: the landmark nearest
  // to both is (0,0), at 0.3 and 0.4, so the discrepancy is 0.1 (relative 0)
  // or 0.1 - 0.5 * 0.3 = -0.05 (relative 0.5).
  const Mesh m = grid(10, 10);
  const Landmarks lm = identity_landmarks({0, 10, 110});
  PairGuardOptions o;
  o.nearest = 1;
  o.relative = 0;
  o.tolerance = 0.099;
  const PairGuard strict(m, m, lm, o);
  EXPECT_NEAR(strict.distance(0, 3, 0), 0.3, 1e-7);
  EXPECT_NEAR(strict.distance(1, 4, 1), 0.6, 1e-7);
  EXPECT_NEAR(strict.discrepancy(3, 4), 0.1, 1e-7);
  EXPECT_FALSE(strict.accepts(3, 4));
  EXPECT_NEAR(strict.discrepancy(3, 3), 0.0, 0.0);
  EXPECT_TRUE(strict.accepts(3, 3));
  o.tolerance = 0.101;
  EXPECT_TRUE(PairGuard(m, m, lm, o).accepts(3, 4));
  o.relative = 0.5;
  o.tolerance = 0.01;
  EXPECT_NEAR(PairGuard(m, m, lm, o).discrepancy(3, 4), -0.05, 1e-7);
  // With the 3 nearest, (0,10) enters: (3,0) is 1.3 from it, (4,0) is 1.4.
  o.relative = 0;
  o.nearest = 3;
  EXPECT_NEAR(PairGuard(m, m, lm, o).discrepancy(3, 4), 0.1, 1e-6);
  // (3,0) against (3,7): nearest to (3,7) on M2 is (0,10), 0.6 away against 1.3 on M1.
  EXPECT_NEAR(PairGuard(m, m, lm, o).discrepancy(3, 80), 0.7, 1e-6);
}

TEST(PairGuard, DistancesAreInUnitsOfEachMeshsSqrtArea) {
  // M2 = M1 scaled by 3: every pair (v, v) agrees exactly, whatever the units.
  const Mesh m1 = test::torus(40, 16);
  const Mesh m2 = m1.with_vertices(m1.vertices() * 3.0);
  const PairGuard guard(m1, m2, identity_landmarks(farthest_point_sampling(m1, 12)));
  for (Index v = 0; v < m1.num_vertices(); ++v) {
    ASSERT_LE(guard.discrepancy(v, v), 1e-6) << v;
  }
}

TEST(PairGuard, RejectsTheOtherSideOfABumpyTorus) {
  // A bumpy torus against its round version (same connectivity, not isometric):
  // the right partners are accepted, a vertex paired with the vertex half way
  // round the ring is rejected.
  const int nu = 60, nv = 20;
  const Mesh m1 = test::torus(nu, nv, 1.0, 0.3, 0.0);
  const Mesh m2 = test::torus(nu, nv, 1.0, 0.3, 0.05);
  const PairGuard guard(m1, m2, identity_landmarks(farthest_point_sampling(m1, 20)));
  Index accepted = 0, rejected = 0;
  for (Index v = 0; v < m1.num_vertices(); ++v) {
    accepted += guard.accepts(v, v);
    rejected += !guard.accepts(v, (v + m1.num_vertices() / 2) % m1.num_vertices());
  }
  EXPECT_EQ(accepted, m1.num_vertices());
  EXPECT_EQ(rejected, m1.num_vertices());
}

TEST(PairGuard, ToscaCatAcceptsGroundTruthAndRejectsSwappedLegs) {
  LSMAP_REQUIRE_CORPUS();
  const Mesh cat0 = read_mesh(test::shared_data("gt-correspondence/tosca/cat0.off"));
  const Mesh cat1 = read_mesh(test::shared_data("gt-correspondence/tosca/cat1.off"));
  const PairGuard guard(cat0, cat1, identity_landmarks(farthest_point_sampling(cat0, 30)));
  // Ground truth (identity), every 7th vertex.
  Index sampled = 0, accepted = 0;
  std::vector<Scalar> d;
  for (Index v = 0; v < cat0.num_vertices(); v += 7) {
    ++sampled;
    accepted += guard.accepts(v, v);
    d.push_back(guard.discrepancy(v, v));
  }
  std::sort(d.begin(), d.end());
  std::printf("GT discrepancy p50 %.4f p99 %.4f max %.4f; accepted %.2f %%\n", d[d.size() / 2],
              d[d.size() * 99 / 100], d.back(), 100.0 * accepted / sampled);
  EXPECT_GE(static_cast<double>(accepted), 0.99 * static_cast<double>(sampled));
  // A paw paired with each of the three other paws (a swapped or mirrored leg).
  // The same vertex numbers on cat1 (identity ground truth).
  const std::array<Index, 4> p = paws(cat0);
  for (int a = 0; a < 4; ++a) {
    EXPECT_TRUE(guard.accepts(p[a], p[a]));
    for (int b = 0; b < 4; ++b) {
      if (a == b) continue;
      EXPECT_FALSE(guard.accepts(p[a], p[b]))
          << "paw " << a << " with paw " << b << ": " << guard.discrepancy(p[a], p[b]);
    }
  }
}

TEST(PairGuard, ComponentReachableOnOneMeshOnlyContradicts) {
  // M2 = M1 = two separate grids; landmark 0 on the first, 1 on the second.
  // (v on the first grid, w on the second) is reachable from different landmarks.
  const Mesh g = grid(4, 4);
  Points v(2 * g.num_vertices(), 3);
  v << g.vertices(), (g.vertices().rowwise() + Vec3(10, 0, 0).transpose());
  Triangles f(2 * g.num_faces(), 3);
  f << g.faces(), (g.faces().array() + g.num_vertices()).matrix();
  const Mesh two(v, f);
  PairGuardOptions o;
  o.nearest = 2;
  const PairGuard guard(two, two, identity_landmarks({0, g.num_vertices()}), o);
  EXPECT_TRUE(guard.accepts(3, 3));
  EXPECT_TRUE(std::isinf(guard.discrepancy(3, g.num_vertices() + 3)));
  EXPECT_FALSE(guard.accepts(3, g.num_vertices() + 3));
}

TEST(PairGuard, BadInputThrows) {
  const Mesh m = grid(3, 3);
  EXPECT_THROW(PairGuard(m, m, {}), InputError);
  EXPECT_THROW(PairGuard(m, m, identity_landmarks({99})), InputError);
  PairGuardOptions o;
  o.tolerance = 0;
  EXPECT_THROW(PairGuard(m, m, identity_landmarks({0}), o), UsageError);
  o.tolerance = 0.1;
  o.nearest = 0;
  EXPECT_THROW(PairGuard(m, m, identity_landmarks({0}), o), UsageError);
  const PairGuard guard(m, m, identity_landmarks({0}));
  EXPECT_THROW(guard.accepts(16, 0), InputError);
  EXPECT_THROW(guard.discrepancy(0, -1), InputError);
}

}  // namespace lsmap
