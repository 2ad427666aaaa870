#include "lsmap/register/on_sheet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {

namespace {

Vec3 face_normal(const Points& V, const Triangles& F, Index f) {
  const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

Points face_normals(const Points& V, const Triangles& F) {
  Points N(F.rows(), 3);
  for (Index f = 0; f < F.rows(); ++f) N.row(f) = face_normal(V, F, f).transpose();
  return N;
}

}  // namespace

OnSheetResult move_onto_own_sheet(const Mesh& source, const EdgeTopology& topo,
                                  const TargetSurface& target, Points& P,
                                  const std::vector<std::uint8_t>& locked,
                                  const CorrespondenceOptions& copts, const OnSheetOptions& options,
                                  bool parallel) {
  const Index n = source.num_vertices();
  if (P.rows() != n || (!locked.empty() && static_cast<Index>(locked.size()) != n))
    throw_input_error(
        source.source(), "",
        "move_onto_own_sheet: expected positions and locks for " + std::to_string(n) + " vertices");
  OnSheetResult result;
  const Triangles& F = source.faces();
  const Index nf = F.rows();
  if (nf == 0 || n == 0) return result;

  // Pair flags: the locked vertices are left out, the source's rim may land on the target's.
  std::vector<std::uint8_t> flags(static_cast<std::size_t>(n), 0);
  for (Index i = 0; i < n; ++i)
    if (!locked.empty() && locked[static_cast<std::size_t>(i)])
      flags[static_cast<std::size_t>(i)] = kSkipVertex;
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.face_count[e] != 2)
      for (int c = 0; c < 2; ++c)
        flags[static_cast<std::size_t>(topo.endpoints(e, c))] |= kMayHitBoundary;

  // What the pass must not break: the faces' pre-pass normals, and which edges were folds.
  const Points start = P;
  const Points normals0 = face_normals(P, F);
  const Points source_normals = face_normals(source.vertices(), F);
  auto other_face = [&](Index e, Index f) {
    const IndexRange fs = topo.edge_faces.row(e);
    return fs[0] == f ? fs[1] : fs[0];
  };
  auto is_fold = [&](const Points& N, Index f, Index g) {
    return N.row(f).dot(N.row(g)) < 0 && source_normals.row(f).dot(source_normals.row(g)) > 0;
  };
  std::vector<std::uint8_t> fold_before(static_cast<std::size_t>(topo.num_edges()), 0);
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.face_count[e] == 2) {
      const IndexRange fs = topo.edge_faces.row(e);
      if (fs[0] != fs[1] && is_fold(normals0, fs[0], fs[1]))
        fold_before[static_cast<std::size_t>(e)] = 1;
    }
  const Adjacency faces_of = vertex_faces(source);
  const Scalar max_move = options.max_move_edges > 0
                              ? options.max_move_edges * target.mean_edge_length
                              : std::numeric_limits<Scalar>::infinity();
  const Scalar min_ratio = std::max<Scalar>(options.min_area_ratio, 0);

  // A face is bad when it turned over against its pre-pass normal, collapsed, or has an edge
  // that is a fold now and was not one before.
  auto bad = [&](Index f) {
    const Vec3 now = face_normal(P, F, f);
    const Vec3 was = normals0.row(f).transpose();
    if (was.squaredNorm() > 0 && (now.dot(was) <= 0 || now.norm() < min_ratio * was.norm()))
      return Index(-2);
    for (int c = 0; c < 3; ++c) {
      const Index e = topo.face_edges(f, c);
      if (e < 0 || topo.face_count[e] != 2 || fold_before[static_cast<std::size_t>(e)]) continue;
      const Index g = other_face(e, f);
      if (g == f) continue;
      const Vec3 ng = face_normal(P, F, g);
      if (now.dot(ng) < 0 && source_normals.row(f).dot(source_normals.row(g)) > 0) return g;
    }
    return Index(-1);
  };

  std::vector<std::uint8_t> moved(static_cast<std::size_t>(n), 0);
  std::vector<int> stamp(static_cast<std::size_t>(nf), -1);
  std::vector<Index> work, next;
  int visit = 0;
  for (int round = 0; round < std::max(1, options.rounds); ++round) {
    const Points before = P;
    const Points vn = vertex_normals(P, F);
    const Correspondences corr = find_correspondences(target, P, vn, copts, flags, parallel);
    std::fill(moved.begin(), moved.end(), 0);
    Index count = 0;
    for (Index i = 0; i < n; ++i) {
      const std::size_t s = static_cast<std::size_t>(i);
      if (!corr.accepted[s] || (flags[s] & kSkipVertex)) continue;
      if (round == 0) ++result.candidates;
      const Vec3 c = corr.targets.row(i).transpose();
      if ((c - P.row(i).transpose()).norm() > max_move) continue;
      P.row(i) = c.transpose();
      moved[s] = 1;
      ++count;
    }
    // Undo: check the faces around moved vertices; a bad face's moved vertices (and those of
    // the face across a new fold edge) go back, and their faces are checked again.
    work.clear();
    ++visit;
    for (Index i = 0; i < n; ++i)
      if (moved[static_cast<std::size_t>(i)])
        for (Index f : faces_of.row(i))
          if (stamp[static_cast<std::size_t>(f)] != visit)
            stamp[static_cast<std::size_t>(f)] = visit, work.push_back(f);
    Index undone = 0;
    while (!work.empty()) {
      next.clear();
      ++visit;
      auto undo_face = [&](Index f) {
        for (int c = 0; c < 3; ++c) {
          const Index v = F(f, c);
          if (!moved[static_cast<std::size_t>(v)]) continue;
          moved[static_cast<std::size_t>(v)] = 0;
          P.row(v) = before.row(v);
          ++undone;
          for (Index g : faces_of.row(v))
            if (stamp[static_cast<std::size_t>(g)] != visit)
              stamp[static_cast<std::size_t>(g)] = visit, next.push_back(g);
        }
      };
      for (Index f : work) {
        const Index b = bad(f);
        if (b == -1) continue;
        undo_face(f);
        if (b >= 0) undo_face(b);
      }
      work.swap(next);
    }
    result.undone += undone;
    ++result.rounds;
    if (count - undone <= 0) break;  // nothing moved this round
  }
  Scalar sum = 0;
  for (Index i = 0; i < n; ++i) {
    const Scalar d = (P.row(i) - start.row(i)).norm();
    if (d > 0) {
      ++result.moved;
      sum += d;
      result.max_move = std::max(result.max_move, d);
    }
  }
  result.mean_move = result.moved > 0 ? sum / result.moved : 0;
  return result;
}

}  // namespace lsmap
