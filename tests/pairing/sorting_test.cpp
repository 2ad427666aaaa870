// Symmetric constraint sorting (§5.3.2).
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <set>

#include "generated_meshes.h"
#include "lsmap/lsmesh/sampling.h"
#include "lsmap/pairing/symmetric_sorting.h"

namespace lsmap {
namespace {

// Both sides of a mapping with vertex landmarks at the same indices on both meshes.
struct Fixture {
  Mesh m1, m2;
  MappingSides sides;

  Fixture(Mesh a, Mesh b, const std::vector<Index>& landmarks)
      : m1(std::move(a)), m2(std::move(b)) {
    sides[Side::m1] = make_mapping_side(m1, {});
    sides[Side::m2] = make_mapping_side(m2, {});
    std::vector<MeshPoint> p;
    for (const Index v : landmarks) p.push_back(MeshPoint::at_vertex(v));
    for (Side s : kSides) {
      MappingSide& x = sides[s];
      const Mesh& there = s == Side::m1 ? m2 : m1;
      x.targets.resize(static_cast<Index>(landmarks.size()), 3);
      for (size_t j = 0; j < landmarks.size(); ++j) {
        x.targets.row(static_cast<Index>(j)) = there.vertices().row(landmarks[j]);
        x.constrained[static_cast<size_t>(landmarks[j])] = 1;
      }
      x.system->set_constraints(p);
      x.mapped = x.system->solve(x.targets);
    }
  }
  const Points& x1() const { return sides[Side::m1].mapped; }
  const Points& x2() const { return sides[Side::m2].mapped; }
  const LeastSquaresMesh& s1() const { return *sides[Side::m1].system; }
  const Points& t1() const { return sides[Side::m1].targets; }
};

}  // namespace

TEST(SymmetricSorting, PairsEveryCandidateOnceAndKeepsSystemsInStep) {
  Fixture fx(test::torus(30, 12), test::torus(30, 12, 1.0, 0.25),
             farthest_point_sampling(test::torus(30, 12), 12));
  const std::vector<Index> c1 = {5, 50, 95, 140, 185, 230, 275}, c2 = {10, 60, 110, 160, 210, 260};
  std::vector<VertexPair> pairs;
  SortingOptions opt;
  opt.batch = 1;
  const SortingStats st = symmetric_sorting(fx.sides, {{c1, c2}}, pairs, opt);
  EXPECT_EQ(st.added, static_cast<Index>(pairs.size()));
  EXPECT_EQ(st.added + st.dropped, static_cast<Index>(c1.size() + c2.size()));
  EXPECT_EQ(st.rounds, st.added);  // batch 1: one re-solve per pair
  EXPECT_EQ(fx.s1().num_constraints(), 12 + st.added);
  EXPECT_EQ(fx.t1().rows(), fx.s1().num_constraints());
  // No vertex is constrained twice on either mesh.
  std::set<Index> seen1, seen2;
  for (const auto& p : pairs) {
    EXPECT_TRUE(seen1.insert(p.v1).second);
    EXPECT_TRUE(seen2.insert(p.v2).second);
  }
  // After the final re-solve each new constraint holds: M1' at v1 is M2's vertex v2.
  const double diag = fx.m2.bbox_diagonal();
  for (const auto& p : pairs) {
    EXPECT_LT((fx.x1().row(p.v1) - fx.m2.vertices().row(p.v2)).norm(), 1e-6 * diag);
    EXPECT_LT((fx.x2().row(p.v2) - fx.m1.vertices().row(p.v1)).norm(), 1e-6 * diag);
  }
}

TEST(SymmetricSorting, IdenticalMeshesPairIdentically) {
  // M1 = M2 with identity landmarks: M1' = M1, so each candidate's nearest vertex is itself.
  const Mesh m = test::torus(36, 14, 1.0, 0.3, 0.1);
  Fixture fx(m, m, farthest_point_sampling(m, 80));
  const std::vector<Index> c1 = {3, 77, 150, 300}, c2 = {3, 200, 401};
  std::vector<VertexPair> pairs;
  SortingOptions opt;
  opt.batch = 4;
  symmetric_sorting(fx.sides, {{c1, c2}}, pairs, opt);
  ASSERT_FALSE(pairs.empty());
  for (const auto& p : pairs) EXPECT_EQ(p.v1, p.v2);
}

TEST(SymmetricSorting, BatchedAndSingleAgreeOnSmallSets) {
  const Mesh a = test::torus(30, 12), b = test::torus(30, 12, 1.1, 0.3);
  const auto lm = farthest_point_sampling(a, 16);
  const std::vector<Index> c1 = {7, 67, 127, 187, 247, 307}, c2 = {17, 97, 177, 257};
  Fixture f1(a, b, lm), f2(a, b, lm);
  std::vector<VertexPair> p1, p2;
  SortingOptions one, many;
  one.batch = 1;
  many.batch = 8;
  symmetric_sorting(f1.sides, {{c1, c2}}, p1, one);
  symmetric_sorting(f2.sides, {{c1, c2}}, p2, many);
  // Candidates far apart barely influence each other: nearly the same pairs
  // come out (the order of additions may drop or move a pair or two).
  std::set<std::pair<Index, Index>> s1, s2, common;
  for (auto p : p1) s1.insert({p.v1, p.v2});
  for (auto p : p2) s2.insert({p.v1, p.v2});
  std::set_intersection(s1.begin(), s1.end(), s2.begin(), s2.end(),
                        std::inserter(common, common.begin()));
  EXPECT_GE(common.size() + 2, std::max(s1.size(), s2.size()));
  EXPECT_GE(s2.size(), 6u);
}

TEST(SymmetricSorting, FastModeRulesBatchAndStillPairEveryCandidate) {
  // Fast mode's rules (gap of one spacing on each mesh, distance ratio 2):
  // fewer rounds than pairs, every candidate paired or dropped, constraints held.
  const Mesh a = test::torus(40, 16), b = test::torus(40, 16, 1.1, 0.3);
  Fixture fx(a, b, farthest_point_sampling(a, 16));
  std::vector<Index> c1, c2;
  for (Index v = 3; v < a.num_vertices(); v += 23) c1.push_back(v);
  for (Index v = 11; v < b.num_vertices(); v += 29) c2.push_back(v);
  std::vector<VertexPair> pairs;
  SortingOptions opt;
  opt.batch = 256;
  opt.distance_ratio = 2;
  const SortingStats st = symmetric_sorting(fx.sides, {{c1, c2}}, pairs, opt);
  EXPECT_EQ(st.added + st.dropped, static_cast<Index>(c1.size() + c2.size()));
  EXPECT_GE(st.added, 20);
  EXPECT_LT(st.rounds, st.added / 2);
  const double diag = fx.m2.bbox_diagonal();
  for (const auto& p : pairs) {
    EXPECT_LT((fx.x1().row(p.v1) - fx.m2.vertices().row(p.v2)).norm(), 1e-6 * diag);
  }
}

}  // namespace lsmap

namespace lsmap {
namespace {
// Landmarks (v, v + shift) on a torus grid: shift = nu / 2 rings turns it half
// way round its axis, an isometry of the torus.
Landmarks shifted_landmarks(const std::vector<Index>& vertices, Index shift, Index n) {
  Landmarks out;
  for (Index v : vertices) {
    out.push_back({"", MeshPoint::at_vertex(v), MeshPoint::at_vertex((v + shift) % n)});
  }
  return out;
}
}  // namespace

TEST(SymmetricSorting, GuardDropsThePairsItRejects) {
  // M1 = M2 with identity landmarks in the systems: every candidate proposes
  // itself. A guard built from landmarks that say "half a turn round the ring"
  // contradicts every such pair; one built from the identity accepts them all.
  const int nu = 36, nv = 14;
  const Mesh m = test::torus(nu, nv, 1.0, 0.3);
  const std::vector<Index> lm = farthest_point_sampling(m, 40);
  const std::vector<Index> c1 = {3, 77, 150, 300}, c2 = {5, 200, 401};
  for (const Index shift : {Index(0), Index(nu / 2 * nv)}) {
    Fixture fx(m, m, lm);
    const PairGuard guard(
        m, m, shifted_landmarks(farthest_point_sampling(m, 20), shift, m.num_vertices()));
    std::vector<VertexPair> pairs;
    SortingOptions opt;
    opt.batch = 4;
    opt.guard = &guard;
    const SortingStats st =
        symmetric_sorting(fx.sides, {{c1, c2}}, pairs, opt);
    EXPECT_EQ(st.added + st.dropped + st.rejected, static_cast<Index>(c1.size() + c2.size()));
    if (shift == 0) {
      EXPECT_EQ(st.rejected, 0);
      EXPECT_EQ(st.added, 7);
    } else {
      EXPECT_EQ(st.rejected, 7);
      EXPECT_TRUE(pairs.empty());
      EXPECT_EQ(fx.s1().num_constraints(), 40);
    }
    for (const auto& p : pairs) EXPECT_TRUE(guard.accepts(p.v1, p.v2));
  }
}

}  // namespace lsmap
