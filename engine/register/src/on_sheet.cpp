#include "lsmap/register/on_sheet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/laplacian/laplacian.h"
#include "lsmap/solve/cholesky.h"

namespace lsmap {

OnSheetCache::OnSheetCache() = default;
OnSheetCache::~OnSheetCache() = default;
OnSheetCache::OnSheetCache(OnSheetCache&&) noexcept = default;
OnSheetCache& OnSheetCache::operator=(OnSheetCache&&) noexcept = default;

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

// The stiff stage of the pass: `iterations` ARAP local/global iterations with the data term at
// `data_weight` (vertex area shares, as register_surface), pairs found anew each iteration
// (rejected ones pull to their own position), the kSkipVertex vertices fixed. Returns the
// positions it reaches (P0 is not changed).
// `cache` (optional) holds the stage's factorization from an earlier pass over the same source,
// model, flags and data weight (OnSheetCache), or receives this one's.
Points solve_stage(const Mesh& source, const ArapModel& model, const TargetSurface& target,
                   const Points& P0, const std::vector<std::uint8_t>& flags,
                   const CorrespondenceOptions& copts, const OnSheetOptions& options, bool parallel,
                   OnSheetCache* cache, SharedAnalysis* analysis) {
  const Index n = source.num_vertices();
  Vector area = vertex_areas(source);
  area /= std::max(area.sum(), 1e-300);
  std::vector<Index> local(static_cast<std::size_t>(n), -1), free;
  for (Index i = 0; i < n; ++i)
    if (!(flags[static_cast<std::size_t>(i)] & kSkipVertex)) {
      local[static_cast<std::size_t>(i)] = static_cast<Index>(free.size());
      free.push_back(i);
    }
  const Index m = static_cast<Index>(free.size());
  Points P = P0;
  if (m == 0) return P;
  const Scalar tie = 1e-8 * model.mean_weight;  // a free part that touches no fixed vertex
  std::unique_ptr<CholeskySolver> own;
  if (cache == nullptr || !cache->solver) {
    Vector extra(m);
    for (Index k = 0; k < m; ++k)
      extra[k] = options.data_weight * area[free[static_cast<std::size_t>(k)]] + tie;
    own = std::make_unique<CholeskySolver>();
    const SparseMatrix A = arap_free_matrix(model, free, local, extra);
    if (analysis != nullptr)
      own->compute(A, *analysis);
    else
      own->compute(A);
    if (cache != nullptr) {
      cache->solver = std::move(own);
      ++cache->factorizations;
    }
  }
  if (cache != nullptr && cache->solver->rows() != m)
    throw UsageError("move_onto_own_sheet: the cache was made for another set of free vertices");
  const CholeskySolver& solver = cache != nullptr ? *cache->solver : *own;
  Matrix rhs(m, 3), x(m, 3);
  // The rotations the right-hand side needs: the free vertices' and their held neighbours'. When
  // most vertices are held (the region untangle's pass, untangle.h) only those are fitted (the
  // same fit_rotation() values); else all of them.
  std::vector<Index> needed;
  if (2 * m < n) {
    std::vector<std::uint8_t> mark(static_cast<std::size_t>(n), 0);
    for (Index i : free)
      for (SparseMatrix::InnerIterator it(model.W, i); it; ++it)
        if (!mark[static_cast<std::size_t>(it.row())])
          mark[static_cast<std::size_t>(it.row())] = 1, needed.push_back(it.row());
  }
  std::vector<Eigen::Matrix3d> R;
  for (int it = 0; it < options.solve_iterations; ++it) {
    const Points normals = vertex_normals(P, source.faces());
    const Correspondences corr = find_correspondences(target, P, normals, copts, flags, parallel);
    if (needed.empty()) {
      R = fit_rotations(model, P, parallel);
    } else {
      R.assign(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
      fit_rotations_at(model, P, needed, false, parallel, R);  // fit_rotation()'s, in parallel
    }
    for_each_row(m, parallel, [&](Index k) {
      const Index i = free[static_cast<std::size_t>(k)];
      const Vec3 b = arap_rhs_at(model, R, i) + tie * P.row(i).transpose() +
                     options.data_weight * area[i] * corr.targets.row(i).transpose();
      rhs.row(k) = minus_held_neighbours(model, P, local, i, b).transpose();
    });
    solver.solve(rhs, x);
    for (Index k = 0; k < m; ++k) P.row(free[static_cast<std::size_t>(k)]) = x.row(k);
  }
  return P;
}

}  // namespace

OnSheetResult move_onto_own_sheet(const Mesh& source, const EdgeTopology& topo,
                                  const TargetSurface& target, Points& P, const ArapModel* model,
                                  const std::vector<std::uint8_t>& locked,
                                  const CorrespondenceOptions& copts, const OnSheetOptions& options,
                                  bool parallel, OnSheetCache* cache, SharedAnalysis* analysis) {
  const Index n = source.num_vertices();
  if (P.rows() != n || (!locked.empty() && static_cast<Index>(locked.size()) != n) ||
      (model != nullptr && model->rest.rows() != n))
    throw_input_error(source.source(), "",
                      "move_onto_own_sheet: expected positions, locks and rest shape for " +
                          std::to_string(n) + " vertices");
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
  const Scalar min_turn_cos = std::max<Scalar>(
      0, std::cos(std::clamp<Scalar>(options.max_turn_degrees, 0, 90) * M_PI / 180));

  // A face is bad when it turned over against its pre-pass normal, collapsed, or has an edge
  // that is a fold now and was not one before.
  auto bad = [&](Index f) {
    const Vec3 now = face_normal(P, F, f);
    const Vec3 was = normals0.row(f).transpose();
    if (was.squaredNorm() > 0 && (now.dot(was) <= min_turn_cos * now.norm() * was.norm() ||
                                  now.norm() < min_ratio * was.norm()))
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

  std::vector<std::uint8_t> moved(static_cast<std::size_t>(n), 0);  // halvings left + 1, or 0
  std::vector<Scalar> share(static_cast<std::size_t>(n), 0);        // of the way to the goal
  std::vector<int> stamp(static_cast<std::size_t>(nf), -1);
  std::vector<Index> work, next;
  int visit = 0;
  // Moves every vertex with `go` set to its row of `goal`, then takes back (halfway
  // backtrack_steps times, then entirely) the moved vertices of every bad face, and of the face
  // across a new fold edge, until no face is bad. Returns the moves taken back entirely.
  auto guarded_move = [&](const Points& goal, const std::vector<std::uint8_t>& go) {
    const Points before = P;
    const std::uint8_t steps =
        static_cast<std::uint8_t>(1 + std::clamp(options.backtrack_steps, 0, 16));
    work.clear();
    ++visit;
    for (Index i = 0; i < n; ++i) {
      const std::size_t s = static_cast<std::size_t>(i);
      moved[s] = go[s] ? steps : 0;
      if (!go[s]) continue;
      share[s] = 1;
      P.row(i) = goal.row(i);
      for (Index f : faces_of.row(i))
        if (stamp[static_cast<std::size_t>(f)] != visit)
          stamp[static_cast<std::size_t>(f)] = visit, work.push_back(f);
    }
    Index undone = 0;
    auto undo_face = [&](Index f) {
      for (int c = 0; c < 3; ++c) {
        const Index v = F(f, c);
        const std::size_t sv = static_cast<std::size_t>(v);
        if (!moved[sv]) continue;
        if (--moved[sv] > 0) {
          share[sv] /= 2;
          P.row(v) = before.row(v) + share[sv] * (goal.row(v) - before.row(v));
        } else {
          P.row(v) = before.row(v);
          ++undone;
        }
        for (Index g : faces_of.row(v))
          if (stamp[static_cast<std::size_t>(g)] != visit)
            stamp[static_cast<std::size_t>(g)] = visit, next.push_back(g);
      }
    };
    while (!work.empty()) {
      next.clear();
      ++visit;
      for (Index f : work) {
        const Index b = bad(f);
        if (b == -1) continue;
        undo_face(f);
        if (b >= 0) undo_face(b);
      }
      work.swap(next);
    }
    return undone;
  };

  std::vector<std::uint8_t> go(static_cast<std::size_t>(n), 0);
  if (model != nullptr && options.solve_iterations > 0 && options.data_weight > 0) {
    // A last stiff stage: ARAP with the data term at data_weight, the locked vertices fixed.
    const Points goal =
        solve_stage(source, *model, target, P, flags, copts, options, parallel, cache, analysis);
    for (Index i = 0; i < n; ++i)
      go[static_cast<std::size_t>(i)] = !(flags[static_cast<std::size_t>(i)] & kSkipVertex);
    result.undone += guarded_move(goal, go);
  }
  for (int round = 0; round < options.rounds; ++round) {
    const Points vn = vertex_normals(P, F);
    const Correspondences corr = find_correspondences(target, P, vn, copts, flags, parallel);
    Index count = 0;
    for (Index i = 0; i < n; ++i) {
      const std::size_t s = static_cast<std::size_t>(i);
      go[s] = 0;
      if (!corr.accepted[s] || (flags[s] & kSkipVertex)) continue;
      if (round == 0) ++result.candidates;
      if ((corr.targets.row(i) - P.row(i)).norm() > max_move) continue;
      go[s] = 1;
      ++count;
    }
    const Index undone = guarded_move(corr.targets, go);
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
