#include "lsmap/register/consistency.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/laplacian/laplacian.h"
#include "lsmap/register/untangle.h"
#include "lsmap/solve/cholesky.h"

namespace lsmap {

std::vector<SurfacePoint> inverse_estimate(const Mesh& source, const Mesh& target,
                                           const Mesh& reverse, const SurfaceIndex& reverse_index) {
  if (reverse.num_vertices() != target.num_vertices() || reverse.faces() != target.faces())
    throw InputError("inverse_estimate: the reverse map (" +
                     std::to_string(reverse.num_vertices()) +
                     " vertices) does not have the target's connectivity (" +
                     std::to_string(target.num_vertices()) + " vertices)");
  std::vector<SurfacePoint> hits = reverse_index.closest_points(source.vertices());
  const Points& X = target.vertices();
  const Triangles& F = target.faces();
  for (SurfacePoint& h : hits) {
    if (!h.found()) continue;
    const Index f = h.face;
    h.point = h.weights[0] * X.row(F(f, 0)).transpose() +
              h.weights[1] * X.row(F(f, 1)).transpose() + h.weights[2] * X.row(F(f, 2)).transpose();
  }
  return hits;
}

Vector disagreement(const Points& forward, const std::vector<SurfacePoint>& inverse,
                    const Mesh& target) {
  if (static_cast<std::size_t>(forward.rows()) != inverse.size())
    throw InputError("disagreement: " + std::to_string(forward.rows()) + " positions but " +
                     std::to_string(inverse.size()) + " inverse estimates");
  const Scalar area = target.area();
  if (!(area > 0)) throw InputError("disagreement: the target has no area");
  const Scalar scale = 1 / std::sqrt(area);
  Vector d = Vector::Zero(forward.rows());
  for (Index v = 0; v < forward.rows(); ++v) {
    const SurfacePoint& h = inverse[static_cast<std::size_t>(v)];
    if (h.found()) d[v] = (forward.row(v).transpose() - h.point).norm() * scale;
  }
  return d;
}

ConsistencyResult make_consistent(const Mesh& source, const EdgeTopology& topo,
                                  const TargetSurface& target, const ArapModel& model, Points& P,
                                  const std::vector<std::uint8_t>& locked,
                                  const std::vector<SurfacePoint>& inverse,
                                  const CorrespondenceOptions& copts,
                                  const ConsistencyOptions& options,
                                  const std::vector<Index>* centroid_faces,
                                  const ConsistencyReuse* reuse) {
  const Index n = source.num_vertices();
  const Triangles& F = source.faces();
  const Index nf = F.rows();
  if (P.rows() != n || model.rest.rows() != n || static_cast<Index>(inverse.size()) != n ||
      (!locked.empty() && static_cast<Index>(locked.size()) != n))
    throw InputError(
        "make_consistent: positions, model, locked flags and inverse estimates "
        "need one entry per source vertex (" +
        std::to_string(n) + ")");
  ConsistencyResult result;
  if (n == 0 || nf == 0) return result;
  auto is_locked = [&](Index i) { return !locked.empty() && locked[static_cast<std::size_t>(i)]; };
  const Mesh& T = *target.mesh;
  const Vector d0 = disagreement(P, inverse, T);
  result.disagreement_before = result.disagreement_after = d0.mean();
  Points B = P;
  for (Index i = 0; i < n; ++i)
    if (inverse[static_cast<std::size_t>(i)].found())
      B.row(i) = inverse[static_cast<std::size_t>(i)].point;
  std::vector<std::uint8_t> flipped = centroid_faces != nullptr
                                          ? flipped_faces(F, P, target, *centroid_faces)
                                          : flipped_faces(F, P, target);
  auto count = [](const std::vector<std::uint8_t>& v) {
    Index c = 0;
    for (std::uint8_t x : v) c += x != 0;
    return c;
  };
  result.flipped_before = result.flipped_after = count(flipped);

  // 1. Regions of disagreeing vertices (edge-connected through W's graph).
  const SparseMatrix& W = model.W;
  std::vector<std::uint8_t> dis(static_cast<std::size_t>(n), 0);
  for (Index i = 0; i < n; ++i)
    if (d0[i] > options.tolerance && !is_locked(i))
      dis[static_cast<std::size_t>(i)] = 1, ++result.disagreeing;
  if (result.disagreeing == 0) return result;
  const Adjacency faces_of = vertex_faces(source);
  std::vector<int> face_stamp(static_cast<std::size_t>(nf), -1);
  int stamp = 0;
  std::vector<std::uint8_t> pulled(static_cast<std::size_t>(n), 0);
  std::vector<std::vector<Index>> parts;  // global vertex ids
  if (options.average > 0) {
    // The average of both maps: every unlocked vertex pulled towards the point `average` of the
    // way from M'(v) to its inverse estimate, projected onto the target; one part, the mesh.
    Points C = P;
    for (Index i = 0; i < n; ++i)
      if (inverse[static_cast<std::size_t>(i)].found())
        C.row(i) = P.row(i) + options.average * (B.row(i) - P.row(i));
    const std::vector<SurfacePoint> on = target.index->closest_points(C);
    std::vector<Index> all;
    for (Index i = 0; i < n; ++i) {
      if (is_locked(i)) continue;
      all.push_back(i);
      if (inverse[static_cast<std::size_t>(i)].found() && on[static_cast<std::size_t>(i)].found()) {
        B.row(i) = on[static_cast<std::size_t>(i)].point.transpose();
        pulled[static_cast<std::size_t>(i)] = 1;
      } else {
        B.row(i) = P.row(i);
      }
    }
    result.regions = result.regions_trusted = all.empty() ? 0 : 1;
    if (all.empty()) return result;
    parts.push_back(std::move(all));
  } else {
    const std::vector<std::uint8_t> flipped_inverse = flipped_faces(F, B, target);
    std::vector<Index> region(static_cast<std::size_t>(n), -1);
    std::vector<std::uint8_t> in(static_cast<std::size_t>(n), 0);
    std::vector<Index> front;
    for (Index s0 = 0; s0 < n; ++s0) {
      if (!dis[static_cast<std::size_t>(s0)] || region[static_cast<std::size_t>(s0)] >= 0) continue;
      std::vector<Index> members{s0};
      region[static_cast<std::size_t>(s0)] = s0;
      for (std::size_t q = 0; q < members.size(); ++q)
        for (SparseMatrix::InnerIterator it(W, members[q]); it; ++it) {
          const Index j = it.row();
          if (dis[static_cast<std::size_t>(j)] && region[static_cast<std::size_t>(j)] < 0) {
            region[static_cast<std::size_t>(j)] = s0;
            members.push_back(j);
          }
        }
      if (static_cast<Index>(members.size()) < options.min_vertices) continue;
      ++result.regions;
      // 2. Trusted where the inverse estimate flips fewer of the faces around the region.
      ++stamp;
      Index mine = 0, theirs = 0;
      for (Index i : members)
        for (Index f : faces_of.row(i)) {
          if (face_stamp[static_cast<std::size_t>(f)] == stamp) continue;
          face_stamp[static_cast<std::size_t>(f)] = stamp;
          mine += flipped[static_cast<std::size_t>(f)];
          theirs += flipped_inverse[static_cast<std::size_t>(f)];
        }
      if (theirs >= mine) continue;
      ++result.regions_trusted;
      for (Index i : members) in[static_cast<std::size_t>(i)] = 2, front.push_back(i);
    }
    if (front.empty()) return result;
    for (Index i : front) pulled[static_cast<std::size_t>(i)] = 1;
    const std::vector<Index> all = grow_by_rings(W, std::move(front), options.rings, in);

    // The free vertices: connected parts of the grown regions within the budget.
    parts = connected_parts(W, all, in, locked, options.max_region_share * n);
  }
  std::vector<Index> free;
  for (const std::vector<Index>& members : parts)
    free.insert(free.end(), members.begin(), members.end());
  if (free.empty()) return result;
  std::sort(free.begin(), free.end());
  const Index m = static_cast<Index>(free.size());
  std::vector<Index> local(static_cast<std::size_t>(n), -1);
  for (Index k = 0; k < m; ++k)
    local[static_cast<std::size_t>(free[static_cast<std::size_t>(k)])] = k;
  std::vector<Index> active = free;  // the free vertices and their held neighbours: rotations
  for (Index i : free)
    for (SparseMatrix::InnerIterator it(W, i); it; ++it)
      if (local[static_cast<std::size_t>(it.row())] < 0) active.push_back(it.row());
  std::sort(active.begin(), active.end());
  active.erase(std::unique(active.begin(), active.end()), active.end());

  Vector share = vertex_areas(source);
  share /= std::max(share.sum(), 1e-300);
  const Scalar tie = 1e-8 * model.mean_weight;
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
  auto fit_all = [&] { fit_rotations_at(model, P, active, true, options.parallel, R); };
  const Points before = P;
  Matrix rhs(m, 3), x(m, 3);
  // Every solve below (3a, the stages of 3b, the on-sheet pass) factorizes a matrix of the same
  // free vertices, i.e. one pattern: one ordering for all of them.
  SharedAnalysis own_analysis;
  const bool whole = options.average > 0 && reuse != nullptr;  // all unlocked vertices free
  SharedAnalysis& analysis = whole && reuse->analysis != nullptr ? *reuse->analysis : own_analysis;
  OnSheetCache* on_sheet_cache = whole ? reuse->on_sheet : nullptr;
  // 3a. Soft targets: the disagreeing vertices towards their inverse estimates.
  if (options.target_iterations > 0) {
    Vector extra(m);
    for (Index k = 0; k < m; ++k) {
      const Index i = free[static_cast<std::size_t>(k)];
      extra[k] = (pulled[static_cast<std::size_t>(i)] ? options.target_weight * share[i] : 0) + tie;
    }
    CholeskySolver solver;
    solver.compute(arap_free_matrix(model, free, local, extra), analysis);
    for (int it = 0; it < options.target_iterations; ++it) {
      fit_all();
      for_each_row(m, options.parallel, [&](Index k) {
        const Index i = free[static_cast<std::size_t>(k)];
        Vec3 b = arap_rhs_at(model, R, i) + tie * P.row(i).transpose();
        if (pulled[static_cast<std::size_t>(i)])
          b += options.target_weight * share[i] * B.row(i).transpose();
        rhs.row(k) = minus_held_neighbours(model, P, local, i, b).transpose();
      });
      solver.solve(rhs, x);
      for (Index k = 0; k < m; ++k) P.row(free[static_cast<std::size_t>(k)]) = x.row(k);
    }
  }
  // 3b. A short ICP of the free vertices onto the target, stiff to soft.
  std::vector<std::uint8_t> flags(static_cast<std::size_t>(n), 0);
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.face_count[e] != 2)
      for (int c = 0; c < 2; ++c)
        flags[static_cast<std::size_t>(topo.endpoints(e, c))] |= kMayHitBoundary;
  for (Index i = 0; i < n; ++i)
    if (local[static_cast<std::size_t>(i)] < 0) flags[static_cast<std::size_t>(i)] |= kSkipVertex;
  const bool all_pulled = std::all_of(free.begin(), free.end(),
                                      [&](Index i) { return pulled[static_cast<std::size_t>(i)]; });
  const int stages = std::max(1, std::min(options.stages, options.iterations));
  const int per_stage = options.iterations / stages, extra_iterations = options.iterations % stages;
  for (int stage = 0; stage < stages && options.iterations > 0; ++stage) {
    const Scalar ratio = stages > 1 ? static_cast<Scalar>(stage) / (stages - 1) : 1;
    const Scalar lambda = options.data_weight_start *
                          std::pow(options.data_weight_end / options.data_weight_start, ratio);
    Vector extra(m);
    for (Index k = 0; k < m; ++k)
      extra[k] = lambda * share[free[static_cast<std::size_t>(k)]] + tie;
    CholeskySolver solver;
    solver.compute(arap_free_matrix(model, free, local, extra), analysis);
    const int iters = per_stage + (stage < extra_iterations ? 1 : 0);
    // In the first inverse_stages stages the pulled vertices take their inverse estimates, not
    // their closest points: when every free vertex is pulled (the averaging pass), no closest
    // point is read, so none is queried.
    const bool queries = stage >= options.inverse_stages || !all_pulled;
    for (int it = 0; it < iters; ++it) {
      Correspondences corr;
      if (queries)
        corr =
            find_correspondences(target, P, vertex_normals(P, F), copts, flags, options.parallel);
      fit_all();
      for_each_row(m, options.parallel, [&](Index k) {
        const Index i = free[static_cast<std::size_t>(k)];
        // The first inverse_stages stages pull the trusted vertices to their inverse estimates.
        const bool to_inverse =
            stage < options.inverse_stages && pulled[static_cast<std::size_t>(i)];
        const Vec3 c =
            to_inverse ? Vec3(B.row(i).transpose()) : Vec3(corr.targets.row(i).transpose());
        const Vec3 b =
            arap_rhs_at(model, R, i) + tie * P.row(i).transpose() + lambda * share[i] * c;
        rhs.row(k) = minus_held_neighbours(model, P, local, i, b).transpose();
      });
      solver.solve(rhs, x);
      for (Index k = 0; k < m; ++k) P.row(free[static_cast<std::size_t>(k)]) = x.row(k);
    }
  }
  if (!P.allFinite()) {
    P = before;
    throw NumericalError("make_consistent: a region's solve is not finite");
  }
  std::vector<std::uint8_t> held(static_cast<std::size_t>(n), 1);
  for (Index i : free) held[static_cast<std::size_t>(i)] = 0;
  if (options.repair_folds) {
    FoldRepairOptions fo = options.fold_repair;
    fo.parallel = options.parallel;
    repair_folds(source, topo, model, P, held, fo);
  }
  if (options.on_sheet_pass)
    move_onto_own_sheet(source, topo, target, P, &model, held, copts, options.on_sheet,
                        options.parallel, on_sheet_cache, &analysis);

  // 4. The guard, part by part.
  // Only the faces around the free vertices are read below (a face has at most one part's
  // vertices), so only they are tested again; the others keep the flags from the start.
  std::vector<std::uint8_t> flipped_now = flipped;
  retest_flipped_faces_around(F, P, target, faces_of, free, flipped_now);
  const std::vector<std::uint8_t> folds_was = folded_face_flags(source, topo, before);
  const std::vector<std::uint8_t> folds_now = folded_face_flags(source, topo, P);
  const Vector d1 = disagreement(P, inverse, T);
  Points q_before(m, 3), q_now(m, 3);
  for (Index k = 0; k < m; ++k) {
    q_before.row(k) = before.row(free[static_cast<std::size_t>(k)]);
    q_now.row(k) = P.row(free[static_cast<std::size_t>(k)]);
  }
  const std::vector<SurfacePoint> h_before = target.index->closest_points(q_before);
  const std::vector<SurfacePoint> h_now = target.index->closest_points(q_now);
  for (const std::vector<Index>& members : parts) {
    ++result.parts;
    ++stamp;
    Index flip0 = 0, flip1 = 0, fold0 = 0, fold1 = 0;
    Scalar dis0 = 0, dis1 = 0, dist0 = 0, dist1 = 0;
    for (Index i : members) {
      dis0 += d0[i];
      dis1 += d1[i];
      const std::size_t k = static_cast<std::size_t>(local[static_cast<std::size_t>(i)]);
      dist0 += h_before[k].found() ? h_before[k].distance : 0;
      dist1 += h_now[k].found() ? h_now[k].distance : 0;
      for (Index f : faces_of.row(i)) {
        const std::size_t sf = static_cast<std::size_t>(f);
        if (face_stamp[sf] == stamp) continue;
        face_stamp[sf] = stamp;
        flip0 += flipped[sf];
        flip1 += flipped_now[sf];
        fold0 += folds_was[sf];
        fold1 += folds_now[sf];
      }
    }
    const Scalar size = static_cast<Scalar>(members.size());
    const bool keep =
        flip1 <= flip0 && flip1 + fold1 <= flip0 + fold0 && dis1 < dis0 &&
        dist1 <= dist0 + size * options.distance_floor_edges * target.mean_edge_length;
    if (keep) {
      ++result.parts_kept;
      result.vertices_moved += static_cast<Index>(members.size());
      for (Index i : members)
        for (Index f : faces_of.row(i))
          flipped[static_cast<std::size_t>(f)] = flipped_now[static_cast<std::size_t>(f)];
    } else {
      for (Index i : members) P.row(i) = before.row(i);
    }
  }
  result.flipped_after = count(flipped);
  result.disagreement_after = disagreement(P, inverse, T).mean();
  return result;
}

}  // namespace lsmap
