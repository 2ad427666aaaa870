// Approximate Voronoi diagrams (§5.3.1) on generated meshes.
#include "lsmap/enrich/voronoi.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/lsmesh/sampling.h"
#include "lsmap/mesh/topology.h"
#include "test_data.h"

namespace lsmap {
namespace {

std::vector<MeshPoint> sites_at(const std::vector<Index>& ids) {
  std::vector<MeshPoint> s;
  for (Index i : ids) s.push_back(MeshPoint::at_vertex(i));
  return s;
}

}  // namespace

TEST(Voronoi, DijkstraCellsAreTheNearestSiteByFaceAverage) {
  const Mesh m = test::torus(30, 12);
  const auto sites = sites_at(farthest_point_sampling(m, 9));
  const VoronoiDiagram d = dijkstra_voronoi(m, sites);
  ASSERT_EQ(d.face_cell.size(), static_cast<size_t>(m.num_faces()));
  // Every site's own faces belong to its cell (its barycentric distance is the smallest).
  const Adjacency vf = vertex_faces(m);
  for (size_t s = 0; s < sites.size(); ++s) {
    int own = 0;
    for (Index f : vf.row(sites[s].vertices[0]))
      own += d.face_cell[static_cast<size_t>(f)] == static_cast<Index>(s);
    EXPECT_GT(own, 0) << "site " << s;
  }
  // All sites get a cell, and there are nodes (a torus with 9 cells has vertices where 3 meet).
  std::set<Index> cells(d.face_cell.begin(), d.face_cell.end());
  EXPECT_EQ(cells.size(), sites.size());
  EXPECT_FALSE(d.nodes.empty());
  // Sequential and parallel runs agree exactly.
  VoronoiOptions seq;
  seq.parallel = false;
  EXPECT_EQ(dijkstra_voronoi(m, sites, seq).face_cell, d.face_cell);
}

TEST(Voronoi, LaplaceBlocksAgreeWithSingleColumnSolves) {
  const Mesh m = test::torus(40, 16, 1.0, 0.3, 0.2);
  LeastSquaresMesh sys(m);
  sys.set_constraints(sites_at(farthest_point_sampling(m, 37)));
  VoronoiOptions paper;
  paper.block_columns = 1;
  paper.parallel = false;
  VoronoiOptions fast;
  fast.block_columns = 16;
  const VoronoiDiagram a = laplace_voronoi(sys, paper), b = laplace_voronoi(sys, fast);
  // Blocked multi-RHS solves give the same fields up to round-off: identical cells.
  size_t differ = 0;
  for (size_t f = 0; f < a.face_cell.size(); ++f) differ += a.face_cell[f] != b.face_cell[f];
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(a.nodes, b.nodes);
  std::set<Index> cells(a.face_cell.begin(), a.face_cell.end());
  EXPECT_EQ(cells.size(), 37u);
}

// Grouped solves (fast mode) against one solve per site on a real mesh: the
// cells agree up to faces on cell borders, and so do the nodes.
TEST(Voronoi, GroupedLaplaceAgreesWithOneSolvePerSite) {
  const Mesh m = read_mesh(test::cgal_mesh("cow.off"));
  const Index k = 300;
  LeastSquaresMesh sys(m);
  sys.set_constraints(sites_at(farthest_point_sampling(m, k)));
  VoronoiOptions exact;
  VoronoiOptions grouped;
  grouped.group_separation = 4;
  const VoronoiDiagram a = laplace_voronoi(sys, exact), b = laplace_voronoi(sys, grouped);
  size_t same = 0;
  for (size_t f = 0; f < a.face_cell.size(); ++f) same += a.face_cell[f] == b.face_cell[f];
  const double share = static_cast<double>(same) / static_cast<double>(a.face_cell.size());
  std::vector<Index> common;
  std::set_intersection(a.nodes.begin(), a.nodes.end(), b.nodes.begin(), b.nodes.end(),
                        std::back_inserter(common));
  const double node_share =
      static_cast<double>(common.size()) / static_cast<double>(a.nodes.size());
  RecordProperty("face_agreement", std::to_string(share));
  RecordProperty("node_agreement", std::to_string(node_share));
  RecordProperty("field_columns", std::to_string(b.field_columns));
  EXPECT_EQ(a.field_columns, k);
  EXPECT_LT(b.field_columns, k / 3);  // the point of grouping
  EXPECT_GT(share, 0.99);
  EXPECT_GT(node_share, 0.95);
  EXPECT_NEAR(static_cast<double>(b.nodes.size()), static_cast<double>(a.nodes.size()),
              0.05 * static_cast<double>(a.nodes.size()));
  const std::set<Index> cells_a(a.face_cell.begin(), a.face_cell.end()),
      cells_b(b.face_cell.begin(), b.face_cell.end());
  EXPECT_EQ(cells_a, cells_b) << share << " " << node_share;
  // Too small a separation groups neighbours: the diagram degrades visibly, so
  // the test above can fail.
  VoronoiOptions crowded;
  crowded.group_separation = 0.5;
  const VoronoiDiagram c = laplace_voronoi(sys, crowded);
  size_t same_c = 0;
  for (size_t f = 0; f < a.face_cell.size(); ++f) same_c += a.face_cell[f] == c.face_cell[f];
  EXPECT_LT(same_c, same);
}

TEST(Voronoi, LaplaceAndDijkstraMostlyAgree) {
  // §6.2: "for more than a few dozen constraints both methods generate very similar results".
  const Mesh m = test::torus(60, 20);
  const auto sites = sites_at(farthest_point_sampling(m, 40));
  LeastSquaresMesh sys(m);
  sys.set_constraints(sites);
  const VoronoiDiagram a = laplace_voronoi(sys), b = dijkstra_voronoi(m, sites);
  size_t same = 0;
  for (size_t f = 0; f < a.face_cell.size(); ++f) same += a.face_cell[f] == b.face_cell[f];
  EXPECT_GT(static_cast<double>(same) / static_cast<double>(a.face_cell.size()), 0.75);
}

TEST(Voronoi, NodesTouchThreeCellsAndCandidatesSkipConstrainedVertices) {
  const Mesh m = test::torus(24, 12);
  const auto sites = sites_at({0, 100, 200});
  const VoronoiDiagram d = dijkstra_voronoi(m, sites);
  const Adjacency vf = vertex_faces(m);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    std::set<Index> around;
    for (Index f : vf.row(v)) around.insert(d.face_cell[static_cast<size_t>(f)]);
    const bool is_node = std::binary_search(d.nodes.begin(), d.nodes.end(), v);
    EXPECT_EQ(is_node, around.size() >= 3) << v;
  }
  std::vector<MeshPoint> constrained = sites;
  if (!d.nodes.empty()) constrained.push_back(MeshPoint::at_vertex(d.nodes[0]));
  const auto cand = enrichment_candidates(d, constrained, m.num_vertices());
  EXPECT_EQ(cand.size(), d.nodes.size() - (d.nodes.empty() ? 0 : 1));
  EXPECT_THROW(parse_distance_kind("euclid"), UsageError);
}

}  // namespace lsmap
