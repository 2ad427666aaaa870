// Tests of engine/transfer: basis change (thesis §5.3.3) and pointwise transfer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "generated_meshes.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/metrics/transfer_error.h"
#include "lsmap/pipeline/surface_mapper.h"
#include "lsmap/transfer/basis_transfer.h"
#include "lsmap/transfer/point_map_transfer.h"
#include "lsmap/transfer/pointwise_transfer.h"
#include "test_data.h"

namespace lsmap {
namespace {

/// An identity pair: the committed E2 tori (the same 40 x 25 grid, vertex i
/// <-> vertex i, radii 0.5 and 0.2), mapped from their 16 landmarks without
/// the enrichment guard.
struct IdentityPair {
  Mesh m1 = read_mesh(test::source_file("data/e2/m1.off"));
  Mesh m2 = read_mesh(test::source_file("data/e2/m2.off"));
  Landmarks landmarks;
  MapResult map;
  IdentityPair() {
    std::ifstream in(test::source_file("data/e2/landmarks.csv"));
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream ss(line);
      Index i = -1, j = -1;
      if (ss >> i >> j) landmarks.push_back({"", MeshPoint::at_vertex(i), MeshPoint::at_vertex(j)});
    }
    MapOptions o;
    o.compute_metrics = false;
    // The thesis' map (no enrichment guard): these tests compare transfers
    // through one map. With the guard E2 keeps fewer pairs; its M1' is then
    // off by 2.8e-4 diagonals instead of 1.3e-4, and a sharp disc's pointwise
    // transfer (0.411) no longer beats the basis change (0.405).
    o.guard_tolerance = 0;
    map = map_surfaces(m1, m2, landmarks, o);
  }
  std::vector<MeshPoint> side(bool src) const {
    std::vector<MeshPoint> p;
    for (const LandmarkPair& l : map.correspondences) p.push_back(src ? l.src : l.dst);
    return p;
  }
};

const IdentityPair& pair() {
  static const IdentityPair p;
  return p;
}

/// A sharp field: 1 inside the Euclidean ball of radius r around vertex c, 0 outside.
Matrix disc(const Mesh& m, Index c, Scalar r) {
  Matrix f(m.num_vertices(), 1);
  for (Index v = 0; v < m.num_vertices(); ++v)
    f(v, 0) = (m.vertex(v) - m.vertex(c)).norm() < r ? 1.0 : 0.0;
  return f;
}

struct Systems {
  LeastSquaresMesh s1, s2;
  explicit Systems(const IdentityPair& p) : s1(p.m1), s2(p.m2) {
    s1.set_constraints(p.side(true));
    s2.set_constraints(p.side(false));
  }
};

TEST(BasisTransfer, ConstantFieldTransfersExactlyBlockedAndWhole) {
  const IdentityPair& p = pair();
  Systems s(p);
  for (std::size_t bytes : {std::size_t{0}, std::size_t{1} << 30}) {
    BasisTransferOptions o;
    o.block_columns = 7;  // several blocks, a ragged last one
    o.materialize_bytes = bytes;
    BasisTransfer t(s.s1, s.s2, o);
    EXPECT_EQ(t.materialized(Side::m1), bytes > 0);
    const Matrix one12 = Matrix::Constant(p.m1.num_vertices(), 2, 1.0);
    const Matrix g = t.transfer_1_to_2(one12 * 3.5);
    ASSERT_EQ(g.rows(), p.m2.num_vertices());
    EXPECT_LT((g.array() - 3.5).abs().maxCoeff(), 1e-8);
    const Matrix h = t.transfer_2_to_1(Matrix::Constant(p.m2.num_vertices(), 1, -2.0));
    ASSERT_EQ(h.rows(), p.m1.num_vertices());
    EXPECT_LT((h.array() + 2.0).abs().maxCoeff(), 1e-8);
  }
}

TEST(BasisTransfer, BlockedGramMatchesTheExplicitBasis) {
  const IdentityPair& p = pair();
  Systems s(p);
  BasisTransferOptions blocked, whole;
  blocked.materialize_bytes = 0;
  blocked.block_columns = 16;
  BasisTransfer tb(s.s1, s.s2, blocked), tw(s.s1, s.s2, whole);
  const Matrix& gb = tb.gram(Side::m1);
  const Matrix& gw = tw.gram(Side::m1);
  EXPECT_LT((gb - gw).norm() / gw.norm(), 1e-8);
  const Matrix f = p.m1.vertices().col(2);
  const Matrix a = tb.transfer_1_to_2(f), b = tw.transfer_1_to_2(f);
  EXPECT_LT((a - b).norm() / b.norm(), 1e-7);
}

// The set-up from a map's correspondences gives the transfer of systems built
// by hand from the same points, and still carries constants exactly.
TEST(MapBasisTransfer, MatchesSystemsBuiltFromTheCorrespondences) {
  const IdentityPair& p = pair();
  Systems s(p);
  BasisTransfer by_hand(s.s1, s.s2);
  MapBasisTransfer from_map(p.m1, p.m2, p.map.correspondences, LsMeshOptions{});
  EXPECT_EQ(from_map.basis().num_constraints(), static_cast<Index>(p.map.correspondences.size()));
  const Matrix f = p.m1.vertices();
  EXPECT_EQ(from_map.transfer_1_to_2(f), by_hand.transfer_1_to_2(f));
  const Matrix one = Matrix::Constant(p.m2.num_vertices(), 1, 4.0);
  EXPECT_LT((from_map.transfer_2_to_1(one).array() - 4.0).abs().maxCoeff(), 1e-8);
  EXPECT_THROW(MapBasisTransfer(p.m1, p.m2, {}, LsMeshOptions{}), UsageError);
}

TEST(BasisTransfer, RejectsMismatchedInputs) {
  const IdentityPair& p = pair();
  Systems s(p);
  BasisTransfer t(s.s1, s.s2);
  EXPECT_THROW(t.transfer_1_to_2(Matrix::Zero(3, 1)), UsageError);
  Matrix f = Matrix::Zero(p.m1.num_vertices(), 1);
  f(4, 0) = std::nan("");
  EXPECT_THROW(t.transfer_1_to_2(f), InputError);
  LeastSquaresMesh other(p.m2);
  other.set_constraints({MeshPoint::at_vertex(0)});
  EXPECT_THROW(BasisTransfer(s.s1, other), UsageError);
}

TEST(PointwiseTransfer, ConstantFieldTransfersExactly) {
  const IdentityPair& p = pair();
  PointwiseTransfer t(p.m1.with_vertices(p.map.m1_as_m2), p.m2);
  EXPECT_TRUE(t.match().unmatched.empty());
  const Matrix g = t.transfer(Matrix::Constant(p.m1.num_vertices(), 3, 0.25));
  EXPECT_LT((g.array() - 0.25).abs().maxCoeff(), 1e-12);
}

// The ground truth of an identity pair is f itself; the per-vertex distance of
// M1' from M2 (|M1'(v) - M2(v)|) is the map's error at v. Transferring M1's
// coordinates must come back within (a small multiple of) that error.
TEST(Transfer, CoordinatesThroughAnIdentityPairWithinTheMapError) {
  const IdentityPair& p = pair();
  const Points& f = p.m1.vertices();
  const Scalar map_error =
      (p.map.m1_as_m2 - p.m2.vertices()).rowwise().norm().mean() / p.m2.bbox_diagonal();
  const Scalar diag = p.m1.bbox_diagonal();

  PointwiseTransfer pw(p.m1.with_vertices(p.map.m1_as_m2), p.m2);
  const Matrix gp = pw.transfer(f);
  const Scalar err_pw = (gp - Matrix(f)).rowwise().norm().mean() / diag;

  Systems s(p);
  BasisTransfer bt(s.s1, s.s2);
  const Matrix gb = bt.transfer_1_to_2(f);
  const Scalar err_b = (gb - Matrix(f)).rowwise().norm().mean() / diag;
  EXPECT_LT(err_pw, 2.0 * map_error + 1e-3) << "map error " << map_error;
  EXPECT_LT(err_b, 3.0 * map_error + 5e-3) << "map error " << map_error;
  // The same in the relative L2 norm: the map's own relative L2 error is |M1' - M2| / |M2|.
  const Scalar map_l2 = transfer_error(Matrix(p.map.m1_as_m2), Matrix(p.m2.vertices())).overall;
  EXPECT_LT(transfer_error(gp, f).overall, 2.0 * map_l2 + 0.01) << "map L2 error " << map_l2;
  EXPECT_LT(transfer_error(gb, f).overall, 2.0 * map_l2 + 0.01) << "map L2 error " << map_l2;
}

TEST(Transfer, PointwiseBeatsBasisOnASharpPattern) {
  const IdentityPair& p = pair();
  const Matrix f = disc(p.m1, 12 * 40 + 5, 0.5);
  PointwiseTransfer pw(p.m1.with_vertices(p.map.m1_as_m2), p.m2);
  Systems s(p);
  BasisTransfer bt(s.s1, s.s2);
  const Scalar ep = transfer_error(pw.transfer(f), f, p.m2).overall;
  const Scalar eb = transfer_error(bt.transfer_1_to_2(f), f, p.m2).overall;
  EXPECT_LT(ep, eb);
  RecordProperty("pointwise", std::to_string(ep));
  RecordProperty("basis", std::to_string(eb));
}

// Through the map's own dense correspondences (MapResult::m2_to_m1: each M2
// vertex's point on M1): constants come back exactly, and on the identity pair
// M1's coordinates read at M2's points come back up to the map's
// error (vertex i of M1 is vertex i of M2, so the truth at M2's vertex i is
// f(i): M1's coordinates of vertex i).
TEST(PointMapTransfer, ReadsTheFieldAtTheMapsPoints) {
  const IdentityPair& p = pair();
  ASSERT_EQ(p.map.m2_to_m1.size(), static_cast<size_t>(p.m2.num_vertices()));
  const Matrix one = Matrix::Constant(p.m1.num_vertices(), 2, -0.75);
  const Matrix c = transfer_through_points(p.m1, p.map.m2_to_m1, one);
  ASSERT_EQ(c.rows(), p.m2.num_vertices());
  EXPECT_LT((c.array() + 0.75).abs().maxCoeff(), 1e-14);

  const Matrix g = transfer_through_points(p.m1, p.map.m2_to_m1, Matrix(p.m1.vertices()));
  const Scalar diag = p.m1.bbox_diagonal();
  const Scalar err = (g - Matrix(p.m1.vertices())).rowwise().norm().mean() / diag;
  const Scalar map_error =
      (p.map.m2_as_m1 - p.m1.vertices()).rowwise().norm().mean() / p.m1.bbox_diagonal();
  EXPECT_LT(err, 2.0 * map_error + 1e-3) << "map error " << map_error;
  // A vertex point reads the vertex's value, a face point the weighted corners.
  const MeshPoint at3 = MeshPoint::at_vertex(3);
  const MeshPoint mid = MeshPoint::on_face(p.m1, 10, Vec3(0.5, 0.25, 0.25));
  const Matrix two = transfer_through_points(p.m1, {at3, mid}, Matrix(p.m1.vertices()));
  EXPECT_EQ(Vec3(two.row(0).transpose()), p.m1.vertex(3));
  const auto f10 = p.m1.faces().row(10);
  const Vec3 expect =
      0.5 * p.m1.vertex(f10[0]) + 0.25 * p.m1.vertex(f10[1]) + 0.25 * p.m1.vertex(f10[2]);
  EXPECT_LT((Vec3(two.row(1).transpose()) - expect).norm(), 1e-15);

  EXPECT_THROW(transfer_through_points(p.m1, p.map.m2_to_m1, Matrix::Zero(3, 1)), UsageError);
  EXPECT_THROW(transfer_through_points(p.m1, {MeshPoint::at_vertex(p.m1.num_vertices())}, one),
               InputError);
}

TEST(PointwiseTransfer, CutoffReportsUnmatchedVertices) {
  const IdentityPair& p = pair();
  Points moved = p.m2.vertices();
  moved.row(3) += Vec3(0, 0, 0.5).transpose();
  const Mesh target = p.m2.with_vertices(moved);
  PointwiseOptions o;
  o.max_distance_fraction = 0.05;
  PointwiseTransfer t(p.m1.with_vertices(p.map.m1_as_m2), target, o);
  ASSERT_EQ(t.match().unmatched.size(), 1u);
  EXPECT_EQ(t.match().unmatched[0], 3);
  const Matrix g = t.transfer(Matrix::Ones(p.m1.num_vertices(), 1));
  EXPECT_TRUE(std::isnan(g(3, 0)));
  EXPECT_EQ(g(4, 0), 1.0);
}

// A torus whose UVs have a seam at u = 0: pointwise transfer onto the same
// torus keeps the seam (the two sides of the seam get u near 0 and near 1).
TEST(PointwiseTransfer, CornerUVsKeepTheirSeams) {
  const int nu = 24, nv = 10;
  const Mesh base = test::torus(nu, nv);
  CornerUVs cu;
  cu.uv.resize((nu + 1) * (nv + 1), 2);
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j) cu.uv.row(i * (nv + 1) + j) << double(i) / nu, double(j) / nv;
  cu.faces.resize(base.num_faces(), 3);
  for (Index f = 0; f < base.num_faces(); ++f) {
    const Index c0 = base.faces()(f, 0);
    const int i0 = c0 / nv, j0 = c0 % nv;
    for (int c = 0; c < 3; ++c) {
      const Index v = base.faces()(f, c);
      int i = v / nv, j = v % nv;
      if (i < i0 - 1) i += nu;  // unwrap across the seams, relative to corner 0
      if (j < j0 - 1) j += nv;
      if (i0 == nu - 1 && i == 0) i = nu;
      if (j0 == nv - 1 && j == 0) j = nv;
      cu.faces(f, c) = i * (nv + 1) + j;
    }
  }
  const Mesh src(base.vertices(), base.faces(), {}, cu, "uv torus");
  PointwiseTransfer t(src, base);
  const CornerUVs out = t.transfer_corner_uvs();
  ASSERT_EQ(out.faces.rows(), base.num_faces());
  Scalar worst = 0;
  for (Index f = 0; f < base.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, (out.uv.row(out.faces(f, c)) - cu.uv.row(cu.faces(f, c))).norm());
  EXPECT_LT(worst, 1e-9);
}

TEST(Normals, RenormalizeFallsBackOnZeroRows) {
  Points n(2, 3), fb(2, 3);
  n << 0, 0, 2, 0, 0, 0;
  fb << 1, 0, 0, 0, 1, 0;
  const Points r = renormalize(n, fb);
  EXPECT_DOUBLE_EQ(r(0, 2), 1.0);
  EXPECT_DOUBLE_EQ(r(1, 1), 1.0);
  const Points vn = vertex_normals(test::torus(12, 8));
  EXPECT_NEAR(vn.rowwise().norm().minCoeff(), 1.0, 1e-12);
}

}  // namespace
}  // namespace lsmap
