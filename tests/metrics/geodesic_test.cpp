// Edge-graph geodesics, the ground-truth map error and the dense map parser.
#include "lsmap/mesh/geodesic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "generated_meshes.h"
#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/metrics/ground_truth.h"
#include "test_data.h"

namespace lsmap {
namespace {

using test::flat_grid;
using test::icosphere;

// Vertex (i, j) of flat_grid(nx, ·).
Index grid_vertex(int nx, int i, int j) { return j * (nx + 1) + i; }

// Message of the InputError that `f` throws ("" if it throws none).
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<Index> parse(const std::string& text, const DenseMapFormat& format) {
  std::istringstream in(text);
  return read_dense_map(in, "map.txt", format);
}

}  // namespace

TEST(EdgeGraphGeodesics, FlatGridMatchesShortestEdgePaths) {
  const int nx = 12, ny = 9;
  const Mesh grid = flat_grid(nx, ny);
  const EdgeGraphGeodesics g(grid);
  EXPECT_EQ(g.num_edges(), nx * (ny + 1) + ny * (nx + 1) + nx * ny);
  const Vector from_origin = g.distances_from(0);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      // Along the diagonal direction (1, 1): min(i, j) diagonals and |i − j| axis steps.
      const double expected = std::min(i, j) * std::sqrt(2.0) + std::abs(i - j);
      const Index v = grid_vertex(nx, i, j);
      EXPECT_NEAR(from_origin[v], expected, 1e-12) << i << "," << j;
      const double d = g.distance(MeshPoint::at_vertex(0), MeshPoint::at_vertex(v));
      EXPECT_NEAR(d, expected, 1e-12) << i << "," << j;
      EXPECT_GE(d, std::hypot(i, j) - 1e-12);
    }
  }
  // Against the diagonals no shortcut exists: the Manhattan length.
  const double d = g.distance(MeshPoint::at_vertex(grid_vertex(nx, 7, 0)),
                              MeshPoint::at_vertex(grid_vertex(nx, 0, 5)));
  EXPECT_NEAR(d, 12.0, 1e-12);
  EXPECT_EQ(g.distance(MeshPoint::at_vertex(5), MeshPoint::at_vertex(5)), 0.0);
}

TEST(EdgeGraphGeodesics, SurfacePointsJoinTheirCorners) {
  const int nx = 6, ny = 6;
  const Mesh grid = flat_grid(nx, ny);
  const EdgeGraphGeodesics g(grid);
  // Two points on one face: the straight segment.
  const MeshPoint p = MeshPoint::on_face(grid, 0, Vec3(0.6, 0.2, 0.2));
  const MeshPoint q = MeshPoint::on_face(grid, 0, Vec3(0.1, 0.1, 0.8));
  const Vec3 pp = p.position(grid.vertices()), qp = q.position(grid.vertices());
  EXPECT_NEAR(g.distance(p, q), (pp - qp).norm(), 1e-15);
  // Centroid of face 0 (corners (0,0), (1,0), (1,1)) to vertex (3, 0): through corner (1, 0).
  const MeshPoint c = MeshPoint::on_face(grid, 0, Vec3(1, 1, 1) / 3);
  const Vec3 cp = c.position(grid.vertices());
  const double expected = (cp - Vec3(1, 0, 0)).norm() + 2;
  EXPECT_NEAR(g.distance(c, MeshPoint::at_vertex(grid_vertex(nx, 3, 0))), expected, 1e-14);
  EXPECT_NEAR(g.distance(MeshPoint::at_vertex(grid_vertex(nx, 3, 0)), c), expected, 1e-14);
  // A cut-off below the answer gives +infinity.
  EXPECT_TRUE(std::isinf(g.distance(c, MeshPoint::at_vertex(grid_vertex(nx, 3, 0)),
                                    *std::make_unique<EdgeGraphGeodesics::Workspace>(), 1.0)));
  EXPECT_THROW(g.distance(MeshPoint::at_vertex(-1), c), InputError);
  EXPECT_THROW(g.distance(c, MeshPoint::at_vertex(grid.num_vertices())), InputError);
}

// The field of a Dijkstra Voronoi site: from a point inside a face, each
// corner is at its straight-line distance, and every vertex at the smallest
// corner offset plus that corner's edge-path distance.
TEST(EdgeGraphGeodesics, DistancesFromASurfacePoint) {
  const int nx = 6, ny = 4;
  const Mesh grid = flat_grid(nx, ny);
  const EdgeGraphGeodesics g(grid);
  const MeshPoint p = MeshPoint::on_face(grid, 5, Vec3(0.5, 0.3, 0.2));
  const Vec3 pp = p.position(grid.vertices());
  EdgeGraphGeodesics::Workspace workspace;
  const Vector d = g.distances_from(p, workspace);
  ASSERT_EQ(d.size(), grid.num_vertices());
  std::array<Vector, 3> from_corner;
  for (int c = 0; c < 3; ++c) {
    EXPECT_DOUBLE_EQ(d[p.vertices[c]], (grid.vertex(p.vertices[c]) - pp).norm());
    from_corner[c] = g.distances_from(p.vertices[c]);
  }
  for (Index v = 0; v < grid.num_vertices(); ++v) {
    double expected = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 3; ++c) {
      expected = std::min(expected, (grid.vertex(p.vertices[c]) - pp).norm() + from_corner[c][v]);
    }
    EXPECT_NEAR(d[v], expected, 1e-12) << "vertex " << v;
  }
  // The workspace is left clean: a second query gives the vertex field exactly.
  const Vector again = g.distances_from(MeshPoint::at_vertex(3), workspace);
  EXPECT_EQ(again, g.distances_from(3));
  EXPECT_THROW(g.distances_from(MeshPoint::at_vertex(-1), workspace), InputError);
}

TEST(EdgeGraphGeodesics, EarlyTerminationAgreesWithFullDijkstra) {
  const Mesh s = icosphere(3);
  const EdgeGraphGeodesics g(s);
  std::mt19937 rng(7);
  std::uniform_int_distribution<Index> face(0, s.num_faces() - 1);
  std::uniform_real_distribution<double> unit(0.01, 1.0);
  EdgeGraphGeodesics::Workspace ws;  // reused: checks that the reset is complete
  for (int trial = 0; trial < 40; ++trial) {
    Vec3 wp(unit(rng), unit(rng), unit(rng)), wq(unit(rng), unit(rng), unit(rng));
    const MeshPoint p = MeshPoint::on_face(s, face(rng), wp / wp.sum());
    const MeshPoint q = MeshPoint::on_face(s, face(rng), wq / wq.sum());
    const Vec3 pp = p.position(s.vertices()), qp = q.position(s.vertices());
    double expected = p.face == q.face ? (pp - qp).norm() : INFINITY;
    for (int a = 0; a < 3; ++a) {
      const Index va = s.faces()(p.face, a);
      const Vector d = g.distances_from(va);
      for (int b = 0; b < 3; ++b) {
        const Index vb = s.faces()(q.face, b);
        expected =
            std::min(expected, (pp - s.vertex(va)).norm() + d[vb] + (s.vertex(vb) - qp).norm());
      }
    }
    const double got = g.distance(p, q, ws);
    EXPECT_NEAR(got, expected, 1e-12) << trial;
    EXPECT_GE(got, (pp - qp).norm() - 1e-12);
  }
}

TEST(EdgeGraphGeodesics, DisconnectedPointsAreInfinitelyFar) {
  const Mesh a = flat_grid(2, 2);
  Points v(2 * a.num_vertices(), 3);
  v.topRows(a.num_vertices()) = a.vertices();
  v.bottomRows(a.num_vertices()) = a.vertices();
  v.bottomRows(a.num_vertices()).col(2).array() += 5;
  Triangles f(2 * a.num_faces(), 3);
  f.topRows(a.num_faces()) = a.faces();
  f.bottomRows(a.num_faces()) = a.faces().array() + a.num_vertices();
  const Mesh two(v, f);
  const EdgeGraphGeodesics g(two);
  EXPECT_TRUE(std::isinf(g.distance(MeshPoint::at_vertex(0), MeshPoint::at_vertex(10))));
  EXPECT_TRUE(std::isinf(g.distances_from(0)[10]));
}

TEST(CumulativeCurve, GridMonotoneAndEndsAtOne) {
  const std::vector<Scalar>& t = curve_thresholds();
  ASSERT_EQ(t.size(), 51u);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_EQ(t[1], 0.005);
  EXPECT_EQ(t[20], 0.1);
  EXPECT_EQ(t[50], 0.25);
  const std::vector<Scalar> c = cumulative_curve({0.0, 0.005, 0.1, 0.25});
  EXPECT_EQ(c[0], 0.25);
  EXPECT_EQ(c[1], 0.5);
  EXPECT_EQ(c[19], 0.5);
  EXPECT_EQ(c[20], 0.75);
  EXPECT_EQ(c[50], 1.0);
  EXPECT_EQ(cumulative_curve({0.3, 0.0})[50], 0.5);
  EXPECT_EQ(cumulative_curve({}), std::vector<Scalar>(51, 0.0));

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 0.25);
  std::vector<Scalar> errors(1000);
  for (auto& e : errors) e = u(rng);
  const std::vector<Scalar> curve = cumulative_curve(errors);
  for (std::size_t k = 1; k < curve.size(); ++k) EXPECT_GE(curve[k], curve[k - 1]);
  EXPECT_EQ(curve.back(), 1.0);
}

TEST(GroundTruth, PairsAndValidation) {
  EXPECT_EQ(GroundTruth::identity().pairs(3, 3),
            (std::vector<std::pair<Index, Index>>{{0, 0}, {1, 1}, {2, 2}}));
  EXPECT_THROW(GroundTruth::identity().pairs(3, 4), InputError);
  EXPECT_EQ(GroundTruth::dense({2, -1, 0}).pairs(3, 3),
            (std::vector<std::pair<Index, Index>>{{0, 2}, {2, 0}}));
  EXPECT_THROW(GroundTruth::dense({2, -1}).pairs(3, 3), InputError);
  EXPECT_THROW(GroundTruth::dense({2, 3, 0}).pairs(3, 3), InputError);
  EXPECT_THROW(GroundTruth::dense({2, -2, 0}).pairs(3, 3), InputError);
  EXPECT_EQ(GroundTruth::sparse({{2, 1}, {0, 0}}).pairs(3, 2),
            (std::vector<std::pair<Index, Index>>{{2, 1}, {0, 0}}));
  EXPECT_THROW(GroundTruth::sparse({{3, 1}}).pairs(3, 2), InputError);
  EXPECT_THROW(GroundTruth::sparse({{0, 2}}).pairs(3, 2), InputError);
  EXPECT_THROW(GroundTruth::sparse({{0, -1}}).pairs(3, 2), InputError);
}

TEST(GroundTruthMapError, SparsePairsOnAGrid) {
  const int nx = 8;
  const Mesh grid = flat_grid(nx, 4);
  const Index a = grid_vertex(nx, 1, 1), b = grid_vertex(nx, 5, 2), c = grid_vertex(nx, 2, 3);
  // M1' = M2: φ(v) is v itself; the "ground truth" puts a at b and c at c.
  const MapError e = ground_truth_map_error(grid, grid, GroundTruth::sparse({{a, b}, {c, c}}));
  const double norm = std::sqrt(32.0);
  EXPECT_EQ(e.evaluated, 2);
  EXPECT_EQ(e.unreachable, 0);
  EXPECT_NEAR(e.normalizer, norm, 1e-12);
  ASSERT_EQ(e.errors.size(), 2u);
  EXPECT_NEAR(e.errors[0], (std::sqrt(2.0) + 3) / norm, 1e-12);
  EXPECT_NEAR(e.errors[1], 0, 1e-12);
  EXPECT_NEAR(e.mean, (std::sqrt(2.0) + 3) / norm / 2, 1e-12);
  EXPECT_NEAR(e.median, e.mean, 1e-12);
  EXPECT_EQ(e.source_vertices, (std::vector<Index>{a, c}));
  EXPECT_EQ(e.target_vertices, (std::vector<Index>{b, c}));
  ASSERT_EQ(e.curve.size(), 51u);
  EXPECT_EQ(e.curve.front(), 0.5);
  EXPECT_EQ(e.curve.back(), 0.5);  // (√2 + 3) / √32 ≈ 0.78 > 0.25
}

// Through a known dense map: a face point's error is its edge-graph distance to
// the ground-truth vertex, and the closest points of M1' give the same result as
// the overload that queries them.
TEST(GroundTruthMapError, FromADenseMapEqualsTheProjectedOne) {
  const int nx = 8;
  const Mesh grid = flat_grid(nx, 4);
  const Index a = grid_vertex(nx, 1, 1), b = grid_vertex(nx, 5, 2);
  std::vector<MeshPoint> images;
  for (Index v = 0; v < grid.num_vertices(); ++v) images.push_back(MeshPoint::at_vertex(v));
  const GroundTruth truth = GroundTruth::sparse({{a, b}, {b, b}});
  const MapError projected = ground_truth_map_error(grid, grid, truth);
  const MapError dense = ground_truth_map_error(images, grid, truth);
  EXPECT_EQ(dense.errors, projected.errors);
  EXPECT_EQ(dense.mean, projected.mean);
  EXPECT_EQ(dense.source_vertices, projected.source_vertices);
  // b's image moved to the middle of an edge next to it: half an edge away.
  const Index f = 0;
  images[static_cast<size_t>(b)] = MeshPoint::on_face(grid, f, Vec3(0.5, 0.5, 0));
  const auto corners = grid.faces().row(f);
  const MapError moved =
      ground_truth_map_error(images, grid, GroundTruth::sparse({{b, corners[0]}}));
  EXPECT_NEAR(moved.errors[0],
              (0.5 * (grid.vertex(corners[1]) - grid.vertex(corners[0]))).norm() / moved.normalizer,
              1e-12);
  images[static_cast<size_t>(a)] = MeshPoint::at_vertex(grid.num_vertices());
  EXPECT_THROW(ground_truth_map_error(images, grid, truth), InputError);
}

TEST(GroundTruthMapError, IdentityOnToscaCat) {
  LSMAP_REQUIRE_CORPUS();
  const Mesh cat0 = read_mesh(test::shared_data("gt-correspondence/tosca/cat0.off"));
  const Mesh cat1 = read_mesh(test::shared_data("gt-correspondence/tosca/cat1.off"));
  ASSERT_EQ(cat0.num_vertices(), cat1.num_vertices());

  // M1' with exactly M2's positions: every vertex maps onto its ground-truth image.
  const Mesh exact = cat0.with_vertices(cat1.vertices());
  const MapError e = ground_truth_map_error(exact, cat1, GroundTruth::identity());
  EXPECT_EQ(e.evaluated, cat0.num_vertices());
  EXPECT_EQ(e.unreachable, 0);
  EXPECT_LE(e.mean, 1e-9);
  EXPECT_LE(e.median, 1e-9);
  EXPECT_LE(*std::max_element(e.errors.begin(), e.errors.end()), 1e-9);
  EXPECT_EQ(e.curve[1], 1.0);
  EXPECT_EQ(e.curve.back(), 1.0);

  // M1' = M2 with vertex i moved onto a neighbour n(i): the error of i is the
  // length of edge (i, n(i)) over sqrt(area(M2)).
  const Adjacency nb = vertex_vertices(cat1);
  Points moved = cat1.vertices();
  std::vector<double> expected(static_cast<std::size_t>(cat1.num_vertices()), 0.0);
  const double norm = std::sqrt(cat1.area());
  for (Index v = 0; v < cat1.num_vertices(); ++v) {
    ASSERT_GT(nb.degree(v), 0);
    const Index n = nb.row(v)[0];
    moved.row(v) = cat1.vertices().row(n);
    expected[static_cast<std::size_t>(v)] = (cat1.vertex(n) - cat1.vertex(v)).norm() / norm;
  }
  const MapError m =
      ground_truth_map_error(cat0.with_vertices(moved), cat1, GroundTruth::identity());
  ASSERT_EQ(m.errors.size(), expected.size());
  double mean = 0;
  Index off = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    mean += expected[k];
    if (std::abs(m.errors[k] - expected[k]) > 1e-9 * (1 + expected[k])) {
      ++off;
    }
  }
  mean /= static_cast<double>(expected.size());
  EXPECT_EQ(off, 0);
  EXPECT_NEAR(m.mean, mean, 1e-9);
  EXPECT_GT(m.mean, 0.001);
  for (std::size_t k = 1; k < m.curve.size(); ++k) EXPECT_GE(m.curve[k], m.curve[k - 1]);
  EXPECT_EQ(m.curve.back(), 1.0);

  // Capped: a deterministic, evenly spread subsample.
  MapErrorOptions options;
  options.max_evaluated = 1000;
  const MapError capped =
      ground_truth_map_error(cat0.with_vertices(moved), cat1, GroundTruth::identity(), options);
  EXPECT_EQ(capped.evaluated, 1000);
  ASSERT_EQ(capped.source_vertices.size(), 1000u);
  const std::size_t n = expected.size();
  for (std::size_t k = 0; k < 1000; ++k) {
    const std::size_t v = k * n / 1000;
    ASSERT_EQ(capped.source_vertices[k], static_cast<Index>(v));
    EXPECT_NEAR(capped.errors[k], expected[v], 1e-9 * (1 + expected[v]));
  }
}

TEST(GroundTruthMapError, UnreachablePairsAreCountedNotAveraged) {
  const Mesh a = flat_grid(2, 2);
  Points v(2 * a.num_vertices(), 3);
  v.topRows(a.num_vertices()) = a.vertices();
  v.bottomRows(a.num_vertices()) = a.vertices();
  v.bottomRows(a.num_vertices()).col(2).array() += 5;
  Triangles f(2 * a.num_faces(), 3);
  f.topRows(a.num_faces()) = a.faces();
  f.bottomRows(a.num_faces()) = a.faces().array() + a.num_vertices();
  const Mesh two(v, f);
  const MapError e = ground_truth_map_error(two, two, GroundTruth::sparse({{0, 0}, {1, 10}}));
  EXPECT_EQ(e.evaluated, 2);
  EXPECT_EQ(e.unreachable, 1);
  EXPECT_NEAR(e.mean, 0, 1e-12);
  EXPECT_TRUE(std::isinf(e.errors[1]));
  EXPECT_TRUE(std::isinf(e.median));  // (0 + inf) / 2
  EXPECT_EQ(e.curve.back(), 0.5);
}

TEST(DenseMap, Shrec19OneBasedGroundTruth) {
  LSMAP_REQUIRE_CORPUS();
  const Mesh a = read_mesh(test::shared_data("gt-correspondence/shrec19/shapes/37.off"));
  const Mesh b = read_mesh(test::shared_data("gt-correspondence/shrec19/shapes/39.off"));
  std::ifstream in(test::shared_data("gt-correspondence/shrec19/gt/37_39.txt"));
  ASSERT_TRUE(in);
  DenseMapFormat format;
  format.index_base = 1;
  format.expected_rows = a.num_vertices();
  format.target_vertices = b.num_vertices();
  const std::vector<Index> map = read_dense_map(in, "37_39.txt", format);
  ASSERT_EQ(map.size(), static_cast<std::size_t>(a.num_vertices()));
  EXPECT_EQ(map[0], 4 - 1);  // the file starts with "4"
  EXPECT_GE(*std::min_element(map.begin(), map.end()), 0);
  EXPECT_LT(*std::max_element(map.begin(), map.end()), b.num_vertices());

  // 37 and 39 share one triangulation, so the exact answer is the identity; the
  // FARM ground truth is approximate (MANIFEST: median 1-2 % of the diagonal off).
  const MapError e =
      ground_truth_map_error(a.with_vertices(b.vertices()), b, GroundTruth::dense(map));
  EXPECT_EQ(e.evaluated, a.num_vertices());
  EXPECT_EQ(e.unreachable, 0);
  EXPECT_GT(e.median, 0);
  EXPECT_LT(e.median, 0.05);
  EXPECT_GT(e.curve.back(), 0.95);

  // Wrong row count: 37's map checked against a mesh with one vertex more.
  std::ifstream again(test::shared_data("gt-correspondence/shrec19/gt/37_39.txt"));
  format.expected_rows = a.num_vertices() + 1;
  const std::string message = input_error_of([&] { read_dense_map(again, "37_39.txt", format); });
  EXPECT_NE(message.find("37_39.txt"), std::string::npos) << message;
  EXPECT_NE(message.find("line 12501"), std::string::npos) << message;
}

TEST(DenseMap, PyfmLionToCatIsZeroBased) {
  LSMAP_REQUIRE_CORPUS();
  std::ifstream in(test::shared_data("gt-correspondence/pyfm-cat-lion/lion2cat"));
  ASSERT_TRUE(in);
  DenseMapFormat format;
  format.expected_rows = 5000;
  format.target_vertices = 7207;
  const std::vector<Index> map = read_dense_map(in, "lion2cat", format);
  EXPECT_EQ(map.size(), 5000u);
  EXPECT_EQ(*std::min_element(map.begin(), map.end()), 0);
}

TEST(DenseMap, ParserErrorsNameSourceAndLine) {
  DenseMapFormat one;
  one.index_base = 1;
  EXPECT_EQ(parse("3\n1\n2\n", one), (std::vector<Index>{2, 0, 1}));
  EXPECT_EQ(parse("3\r\n 1 \r\n2", one), (std::vector<Index>{2, 0, 1}));
  EXPECT_EQ(parse("0\n1\n\n\n", {}), (std::vector<Index>{0, 1}));

  auto has = [](const std::string& message, const std::string& part) {
    return message.find("map.txt") != std::string::npos && message.find(part) != std::string::npos;
  };
  EXPECT_TRUE(has(input_error_of([&] { parse("1\n2\nx\n", one); }), "line 3"));
  EXPECT_TRUE(has(input_error_of([&] { parse("1\n2.5\n", one); }), "line 2"));
  EXPECT_TRUE(has(input_error_of([&] { parse("1\n2 3\n", one); }), "line 2"));
  EXPECT_TRUE(has(input_error_of([&] { parse("1\n0\n", one); }), "line 2"));  // below base 1
  EXPECT_TRUE(has(input_error_of([&] { parse("-1\n", {}); }), "line 1"));
  EXPECT_TRUE(has(input_error_of([&] { parse("1\n\n2\n", one); }), "line 2"));
  EXPECT_TRUE(has(input_error_of([&] { parse("99999999999999\n", one); }), "line 1"));

  DenseMapFormat sized = one;
  sized.expected_rows = 3;
  sized.target_vertices = 2;
  EXPECT_EQ(parse("1\n2\n2\n", sized), (std::vector<Index>{0, 1, 1}));
  EXPECT_TRUE(has(input_error_of([&] { parse("1\n3\n2\n", sized); }), "line 2"));     // > |V_B|
  EXPECT_TRUE(has(input_error_of([&] { parse("1\n2\n", sized); }), "line 3"));        // too few
  EXPECT_TRUE(has(input_error_of([&] { parse("1\n2\n1\n2\n", sized); }), "line 4"));  // too many

  DenseMapFormat bad;
  bad.index_base = 2;
  EXPECT_THROW(parse("1\n", bad), UsageError);
}

}  // namespace lsmap
