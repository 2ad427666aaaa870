#include "lsmap/register/untangle.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/laplacian/laplacian.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/on_sheet.h"
#include "lsmap/solve/cholesky.h"

namespace lsmap {

namespace {

Vec3 face_normal(const Points& V, const Triangles& F, Index f) {
  const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

std::vector<std::uint8_t> folded_flags(const Mesh& source, const EdgeTopology& topo,
                                       const Points& P) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(source.num_faces()), 0);
  for (Index f : find_folds(source, topo, P).folded_faces) out[static_cast<std::size_t>(f)] = 1;
  return out;
}

// Distance of each listed vertex to its closest point on the target.
std::vector<Scalar> distances(const TargetSurface& target, const Points& P,
                              const std::vector<Index>& vertices) {
  Points q(static_cast<Index>(vertices.size()), 3);
  for (std::size_t k = 0; k < vertices.size(); ++k)
    q.row(static_cast<Index>(k)) = P.row(vertices[k]);
  const std::vector<SurfacePoint> hits = target.index->closest_points(q);
  std::vector<Scalar> d(vertices.size(), 0);
  for (std::size_t k = 0; k < vertices.size(); ++k) d[k] = hits[k].found() ? hits[k].distance : 0;
  return d;
}

}  // namespace

namespace {

// The orientation of flipped_share(): -1 when M' and the target are wound in opposite directions.
Scalar orientation_of(const Triangles& F, const Points& P, const TargetSurface& target) {
  const Mesh& t = *target.mesh;
  return signed_volume6(P, F) * signed_volume6(t.vertices(), t.faces()) < 0 ? -1 : 1;
}

// flipped_faces()' test on the listed faces only, into their entries of `out`.
void test_faces(const Triangles& F, const Points& P, const TargetSurface& target,
                Scalar orientation, const std::vector<Index>& faces,
                std::vector<std::uint8_t>& out) {
  if (faces.empty()) return;
  Points centroids(static_cast<Index>(faces.size()), 3);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Index f = faces[k];
    centroids.row(static_cast<Index>(k)) = (P.row(F(f, 0)) + P.row(F(f, 1)) + P.row(F(f, 2))) / 3;
  }
  const std::vector<SurfacePoint> closest = target.index->closest_points(centroids);
  const Mesh& t = *target.mesh;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Index f = faces[k];
    const SurfacePoint& p = closest[k];
    const Vec3 theirs =
        p.found() ? face_normal(t.vertices(), t.faces(), p.face) : Vec3(Vec3::Zero());
    out[static_cast<std::size_t>(f)] = orientation * face_normal(P, F, f).dot(theirs) < 0;
  }
}

}  // namespace

std::vector<std::uint8_t> flipped_faces(const Triangles& F, const Points& P,
                                        const TargetSurface& target) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(F.rows()), 0);
  std::vector<Index> all(static_cast<std::size_t>(F.rows()));
  for (Index f = 0; f < F.rows(); ++f) all[static_cast<std::size_t>(f)] = f;
  test_faces(F, P, target, orientation_of(F, P, target), all, out);
  return out;
}

UntangleResult untangle_flipped_regions(const Mesh& source, const EdgeTopology& topo,
                                        const TargetSurface& target, const ArapModel& model,
                                        Points& P, const std::vector<std::uint8_t>& locked,
                                        const CorrespondenceOptions& copts,
                                        const UntangleOptions& options) {
  const Index n = source.num_vertices();
  if (P.rows() != n || model.rest.rows() != n ||
      (!locked.empty() && static_cast<Index>(locked.size()) != n))
    throw_input_error(source.source(), "",
                      "untangle_flipped_regions: expected positions, rest shape and locks for " +
                          std::to_string(n) + " vertices");
  UntangleResult result;
  const Triangles& F = source.faces();
  const Index nf = F.rows();
  if (nf == 0 || n == 0) return result;
  auto is_locked = [&](Index i) { return !locked.empty() && locked[static_cast<std::size_t>(i)]; };

  std::vector<std::uint8_t> flipped = flipped_faces(F, P, target);
  // Kept for the whole untangle (a region's moves do not change how the meshes are wound), and
  // only the faces around a round's free vertices are tested again.
  const Scalar orientation = orientation_of(F, P, target);
  auto count = [](const std::vector<std::uint8_t>& v) {
    Index c = 0;
    for (std::uint8_t x : v) c += x != 0;
    return c;
  };
  result.flipped_before = result.flipped_after = count(flipped);
  if (result.flipped_before == 0) return result;

  const SparseMatrix& W = model.W;
  Vector share = vertex_areas(source);
  share /= std::max(share.sum(), 1e-300);
  const Adjacency faces_of = vertex_faces(source);
  std::vector<std::uint8_t> base_flags(static_cast<std::size_t>(n), 0);
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.face_count[e] != 2)
      for (int c = 0; c < 2; ++c)
        base_flags[static_cast<std::size_t>(topo.endpoints(e, c))] |= kMayHitBoundary;
  const Scalar tie = 1e-8 * model.mean_weight;
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
  std::vector<Index> local(static_cast<std::size_t>(n), -1);
  std::vector<std::uint8_t> moved(static_cast<std::size_t>(n), 0);
  std::vector<int> face_stamp(static_cast<std::size_t>(nf), -1);
  int stamp = 0;

  for (int round = 0; round < options.rounds; ++round) {
    // Edge-connected regions of flipped faces, the small ones left out.
    std::vector<Index> region_of(static_cast<std::size_t>(nf), -1);
    std::vector<std::uint8_t> in(static_cast<std::size_t>(n), 0);
    std::vector<Index> front;
    Index regions = 0;
    for (Index f0 = 0; f0 < nf; ++f0) {
      if (!flipped[static_cast<std::size_t>(f0)] || region_of[static_cast<std::size_t>(f0)] >= 0)
        continue;
      std::vector<Index> members{f0};
      region_of[static_cast<std::size_t>(f0)] = f0;
      for (std::size_t q = 0; q < members.size(); ++q) {
        const Index f = members[q];
        for (int c = 0; c < 3; ++c) {
          const Index e = topo.face_edges(f, c);
          if (e < 0) continue;
          for (Index g : topo.edge_faces.row(e))
            if (flipped[static_cast<std::size_t>(g)] &&
                region_of[static_cast<std::size_t>(g)] < 0) {
              region_of[static_cast<std::size_t>(g)] = f0;
              members.push_back(g);
            }
        }
      }
      if (static_cast<Index>(members.size()) < options.min_faces) continue;
      ++regions;
      for (Index f : members)
        for (int c = 0; c < 3; ++c)
          if (!in[static_cast<std::size_t>(F(f, c))])
            in[static_cast<std::size_t>(F(f, c))] = 1, front.push_back(F(f, c));
    }
    if (regions == 0) break;
    const std::vector<Index> all =
        grow_by_rings(W, std::move(front), options.rings + round * options.ring_growth, in);
    // The free vertices: the grown regions but the locked vertices, less every connected part
    // larger than the budget (max_region_share), which keeps its positions.
    std::vector<Index> free;
    {
      std::vector<std::uint8_t> seen(static_cast<std::size_t>(n), 0);
      const Scalar budget = options.max_region_share * n;
      for (Index s0 : all) {
        if (is_locked(s0) || seen[static_cast<std::size_t>(s0)]) continue;
        std::vector<Index> members{s0};
        seen[static_cast<std::size_t>(s0)] = 1;
        for (std::size_t q = 0; q < members.size(); ++q)
          for (SparseMatrix::InnerIterator it(W, members[q]); it; ++it) {
            const Index j = it.row();
            if (in[static_cast<std::size_t>(j)] && !is_locked(j) &&
                !seen[static_cast<std::size_t>(j)]) {
              seen[static_cast<std::size_t>(j)] = 1;
              members.push_back(j);
            }
          }
        if (static_cast<Scalar>(members.size()) <= budget)
          free.insert(free.end(), members.begin(), members.end());
      }
    }
    if (free.empty()) break;
    std::sort(free.begin(), free.end());
    const Index m = static_cast<Index>(free.size());
    for (Index k = 0; k < m; ++k)
      local[static_cast<std::size_t>(free[static_cast<std::size_t>(k)])] = k;

    // Connected parts of the free vertices (in W's graph), each with its rim of held vertices.
    std::vector<Index> part(static_cast<std::size_t>(m), -1);
    std::vector<std::vector<Index>> parts;  // local rows
    std::vector<Index> rim;                 // every held neighbour (their rotations enter the rhs)
    std::vector<std::uint8_t> on_rim(static_cast<std::size_t>(n), 0);
    const Points before = P;
    for (Index s = 0; s < m; ++s) {
      if (part[static_cast<std::size_t>(s)] >= 0) continue;
      const Index id = static_cast<Index>(parts.size());
      std::vector<Index> members{s}, rim_of;
      part[static_cast<std::size_t>(s)] = id;
      for (std::size_t q = 0; q < members.size(); ++q) {
        const Index gi = free[static_cast<std::size_t>(members[q])];
        for (SparseMatrix::InnerIterator it(W, gi); it; ++it) {
          const Index j = it.row();
          const Index lj = local[static_cast<std::size_t>(j)];
          if (lj >= 0 && part[static_cast<std::size_t>(lj)] < 0) {
            part[static_cast<std::size_t>(lj)] = id;
            members.push_back(lj);
          } else if (lj < 0 && j != gi) {
            rim_of.push_back(j);
          }
        }
      }
      std::sort(rim_of.begin(), rim_of.end());
      rim_of.erase(std::unique(rim_of.begin(), rim_of.end()), rim_of.end());
      for (Index j : rim_of)
        if (!on_rim[static_cast<std::size_t>(j)])
          on_rim[static_cast<std::size_t>(j)] = 1, rim.push_back(j);
      // The restart: the part's rest shape, rigidly fitted to its rim and the held ring beyond
      // it (two rings: a rim alone can be collinear, as along a strip's cross-section).
      std::vector<Index> fit_to = rim_of;
      for (Index j : rim_of)
        for (SparseMatrix::InnerIterator it(W, j); it; ++it)
          if (local[static_cast<std::size_t>(it.row())] < 0) fit_to.push_back(it.row());
      std::sort(fit_to.begin(), fit_to.end());
      fit_to.erase(std::unique(fit_to.begin(), fit_to.end()), fit_to.end());
      // Fewer than 3 or collinear rim vertices: the part starts where it is.
      restart_part_from_rest(model, fit_to, free, members, P);
      parts.push_back(std::move(members));
    }

    std::vector<Index> active = free;  // vertices whose rotations change
    active.insert(active.end(), rim.begin(), rim.end());
    const Index na = static_cast<Index>(active.size());
    auto fit_all = [&] {
      auto fit = [&](Index a) {
        const Index i = active[static_cast<std::size_t>(a)];
        R[static_cast<std::size_t>(i)] = closed_form_rotation(model, P, i);
      };
      if (options.parallel && na > 4096) {
        tbb::parallel_for(tbb::blocked_range<Index>(0, na, 1024),
                          [&](const tbb::blocked_range<Index>& r) {
                            for (Index a = r.begin(); a < r.end(); ++a) fit(a);
                          });
      } else {
        for (Index a = 0; a < na; ++a) fit(a);
      }
    };
    Matrix rhs(m, 3), x(m, 3);
    // Pure ARAP: the restarted parts bend onto their rims.
    if (options.warmup_iterations > 0) {
      CholeskySolver solver;
      solver.compute(arap_free_matrix(model, free, local, Vector::Constant(m, tie)));
      for (int it = 0; it < options.warmup_iterations; ++it) {
        fit_all();
        for (Index k = 0; k < m; ++k) {
          const Index i = free[static_cast<std::size_t>(k)];
          const Vec3 b = arap_rhs_at(model, R, i) + tie * P.row(i).transpose();
          rhs.row(k) = minus_held_neighbours(model, P, local, i, b).transpose();
        }
        solver.solve(rhs, x);
        for (Index k = 0; k < m; ++k) P.row(free[static_cast<std::size_t>(k)]) = x.row(k);
      }
    }
    // Short non-rigid ICP on the free vertices: stiff to soft.
    std::vector<std::uint8_t> flags = base_flags;
    for (Index i = 0; i < n; ++i)
      if (local[static_cast<std::size_t>(i)] < 0) flags[static_cast<std::size_t>(i)] |= kSkipVertex;
    const int stages = std::max(1, std::min(options.stages, options.iterations));
    const int per_stage = options.iterations / stages, extra = options.iterations % stages;
    for (int stage = 0; stage < stages && options.iterations > 0; ++stage) {
      const Scalar ratio = stages > 1 ? static_cast<Scalar>(stage) / (stages - 1) : 1;
      const Scalar lambda = options.data_weight_start *
                            std::pow(options.data_weight_end / options.data_weight_start, ratio);
      Vector extra_diag(m);
      for (Index k = 0; k < m; ++k)
        extra_diag[k] = lambda * share[free[static_cast<std::size_t>(k)]] + tie;
      CholeskySolver solver;
      solver.compute(arap_free_matrix(model, free, local, extra_diag));
      const int iters = per_stage + (stage < extra ? 1 : 0);
      for (int it = 0; it < iters; ++it) {
        const Points normals = vertex_normals(P, F);
        const Correspondences corr =
            find_correspondences(target, P, normals, copts, flags, options.parallel);
        fit_all();
        for (Index k = 0; k < m; ++k) {
          const Index i = free[static_cast<std::size_t>(k)];
          const Vec3 b = arap_rhs_at(model, R, i) + tie * P.row(i).transpose() +
                         lambda * share[i] * corr.targets.row(i).transpose();
          rhs.row(k) = minus_held_neighbours(model, P, local, i, b).transpose();
        }
        solver.solve(rhs, x);
        for (Index k = 0; k < m; ++k) P.row(free[static_cast<std::size_t>(k)]) = x.row(k);
      }
    }
    if (!P.allFinite()) {
      P = before;
      for (Index i : free) local[static_cast<std::size_t>(i)] = -1;
      throw NumericalError("untangle_flipped_regions: a region's solve is not finite");
    }

    // Onto the target: the on-sheet pass (on_sheet.h) on the free vertices alone, so that a part
    // is judged as the registration leaves the rest of the mesh (the pass ran there already).
    std::vector<std::uint8_t> held(static_cast<std::size_t>(n), 1);
    for (Index i : free) held[static_cast<std::size_t>(i)] = 0;
    // The folds the ICP made (folds.h), repaired within the free vertices.
    if (options.repair_folds) {
      FoldRepairOptions fo = options.fold_repair;
      fo.parallel = options.parallel;
      repair_folds(source, topo, model, P, held, fo);
    }
    if (options.on_sheet_pass) {
      move_onto_own_sheet(source, topo, target, P, &model, held, copts, options.on_sheet,
                          options.parallel);
    }

    // The guard, part by part: fewer flipped faces, no more folded ones, no farther away.
    std::vector<Index> touched;
    ++stamp;
    for (Index i : free)
      for (Index f : faces_of.row(i))
        if (face_stamp[static_cast<std::size_t>(f)] != stamp)
          face_stamp[static_cast<std::size_t>(f)] = stamp, touched.push_back(f);
    std::vector<std::uint8_t> flipped_now = flipped;
    test_faces(F, P, target, orientation, touched, flipped_now);
    const std::vector<std::uint8_t> folds_was = folded_flags(source, topo, before);
    const std::vector<std::uint8_t> folds_now = folded_flags(source, topo, P);
    const std::vector<Scalar> d_was = distances(target, before, free);
    const std::vector<Scalar> d_now = distances(target, P, free);
    for (const std::vector<Index>& members : parts) {
      ++stamp;
      Index flip0 = 0, flip1 = 0, fold0 = 0, fold1 = 0;
      Scalar dist0 = 0, dist1 = 0;
      for (Index lk : members) {
        dist0 += d_was[static_cast<std::size_t>(lk)];
        dist1 += d_now[static_cast<std::size_t>(lk)];
        for (Index f : faces_of.row(free[static_cast<std::size_t>(lk)])) {
          const std::size_t sf = static_cast<std::size_t>(f);
          if (face_stamp[sf] == stamp) continue;
          face_stamp[sf] = stamp;
          flip0 += flipped[sf];
          flip1 += flipped_now[sf];
          fold0 += folds_was[sf];
          fold1 += folds_now[sf];
        }
      }
      ++result.regions;
      const Scalar size = static_cast<Scalar>(members.size());
      const bool keep =
          flip1 < flip0 &&
          (options.folds_with_flips ? flip1 + fold1 < flip0 + fold0 : fold1 <= fold0) &&
          dist1 <= dist0 * (1 + std::max<Scalar>(options.distance_tolerance, 0)) +
                       size * options.distance_floor_edges * target.mean_edge_length;
      if (keep) {
        ++result.regions_kept;
        for (Index lk : members) {
          const Index gk = free[static_cast<std::size_t>(lk)];
          moved[static_cast<std::size_t>(gk)] = 1;
          for (Index f : faces_of.row(gk))
            flipped[static_cast<std::size_t>(f)] = flipped_now[static_cast<std::size_t>(f)];
        }
      } else {
        for (Index lk : members) {
          const Index gk = free[static_cast<std::size_t>(lk)];
          P.row(gk) = before.row(gk);
        }
      }
    }
    for (Index i : free) local[static_cast<std::size_t>(i)] = -1;
    ++result.rounds;
  }
  result.flipped_after = count(flipped);
  for (std::uint8_t v : moved) result.vertices_moved += v;
  return result;
}

}  // namespace lsmap
