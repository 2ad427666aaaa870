#include "lsmap/register/untangle.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/laplacian/laplacian.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/normal_search.h"
#include "lsmap/register/on_sheet.h"
#include "lsmap/solve/cholesky.h"

namespace lsmap {

namespace {

Vec3 face_normal(const Points& V, const Triangles& F, Index f) {
  const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

// The closest point on the target of each listed vertex.
std::vector<SurfacePoint> closest_hits(const TargetSurface& target, const Points& P,
                                       const std::vector<Index>& vertices) {
  Points q(static_cast<Index>(vertices.size()), 3);
  for (std::size_t k = 0; k < vertices.size(); ++k)
    q.row(static_cast<Index>(k)) = P.row(vertices[k]);
  return target.index->closest_points(q);
}

// The guard's distance of a vertex to the target (0 when no closest point was found).
Scalar distance_of(const SurfacePoint& h) { return h.found() ? h.distance : 0; }

}  // namespace

namespace {

// The orientation of flipped_share(): -1 when M' and the target are wound in opposite directions.
Scalar orientation_of(const Triangles& F, const Points& P, const TargetSurface& target) {
  const Mesh& t = *target.mesh;
  return signed_volume6(P, F) * signed_volume6(t.vertices(), t.faces()) < 0 ? -1 : 1;
}

// flipped_faces()' test on the listed faces only, into their entries of `out`.
// `closest` (optional): the target face nearest each listed face's centroid, in list order.
void test_faces(const Triangles& F, const Points& P, const TargetSurface& target,
                Scalar orientation, const std::vector<Index>& faces, std::vector<std::uint8_t>& out,
                std::vector<Index>* closest_faces = nullptr) {
  if (closest_faces != nullptr) closest_faces->assign(faces.size(), -1);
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
    if (closest_faces != nullptr) (*closest_faces)[k] = p.face;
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

std::vector<std::uint8_t> flipped_faces(const Triangles& F, const Points& P,
                                        const TargetSurface& target,
                                        const std::vector<Index>& centroid_faces) {
  if (static_cast<Index>(centroid_faces.size()) != F.rows())
    throw_input_error("flipped_faces", "",
                      "expected one centroid face per face (" + std::to_string(F.rows()) + ")");
  const Scalar orientation = orientation_of(F, P, target);
  const Mesh& t = *target.mesh;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(F.rows()), 0);
  for (Index f = 0; f < F.rows(); ++f) {
    const Index g = centroid_faces[static_cast<std::size_t>(f)];
    const Vec3 theirs = g >= 0 ? face_normal(t.vertices(), t.faces(), g) : Vec3(Vec3::Zero());
    out[static_cast<std::size_t>(f)] = orientation * face_normal(P, F, f).dot(theirs) < 0;
  }
  return out;
}

void retest_flipped_faces(const Triangles& F, const Points& P, const TargetSurface& target,
                          const std::vector<Index>& listed, std::vector<std::uint8_t>& flags) {
  test_faces(F, P, target, orientation_of(F, P, target), listed, flags);
}

void retest_flipped_faces_around(const Triangles& F, const Points& P, const TargetSurface& target,
                                 const Adjacency& faces_of, const std::vector<Index>& vertices,
                                 std::vector<std::uint8_t>& flags) {
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(F.rows()), 0);
  std::vector<Index> around;
  for (Index i : vertices)
    for (Index f : faces_of.row(i))
      if (!seen[static_cast<std::size_t>(f)])
        seen[static_cast<std::size_t>(f)] = 1, around.push_back(f);
  retest_flipped_faces(F, P, target, around, flags);
}

namespace {

// A connected part of a round's free vertices (in W's graph), with the held vertices its restart
// is fitted to.
struct Part {
  std::vector<Index> vertices;  // sorted
  std::vector<Index> fit_to;    // its rim and the held ring beyond it
};

// What every solve of one untangle shares.
struct Solve {
  const Mesh& source;
  const EdgeTopology& topo;
  const TargetSurface& target;
  const ArapModel& model;
  const CorrespondenceOptions& copts;
  const UntangleOptions& options;
  Vector share;                          // vertex area shares of the whole mesh
  std::vector<std::uint8_t> base_flags;  // CorrespondenceFlag bits (source boundary)
  Scalar tie;                            // keeps a part touching no held vertex definite
  std::vector<Eigen::Matrix3d> R;        // rotations, one per vertex
  std::vector<Index> local;              // a free vertex's row, -1 when held
  // The ordering of a round's free-vertex matrix: its warm-up, stages and on-sheet pass all
  // factorize one pattern (arap_free_matrix of the same free vertices), so it is analyzed once.
  SharedAnalysis analysis;
};

// The pairs of the listed free vertices searched along their normals only (search_along_normal,
// `reach` either way, the normal test of `copts`); a vertex without one is paired with itself.
void pairs_along_normal(const Solve& s, const std::vector<Index>& free, const Points& P,
                        const Points& normals, Scalar reach, Points& targets, bool parallel) {
  const Scalar min_cos = std::cos(s.copts.max_normal_angle_degrees * M_PI / 180);
  auto one = [&](Index k) {
    const Index i = free[static_cast<std::size_t>(k)];
    targets.row(i) = P.row(i);
    const Vec3 ni = normals.row(i).transpose();
    if (ni.squaredNorm() == 0) return;
    const SurfacePoint h = search_along_normal(s.target, P.row(i).transpose(), ni, min_cos, reach);
    if (h.found() && !(s.copts.reject_boundary && on_target_boundary(s.target, h.face, h.weights) &&
                       !(s.base_flags[static_cast<std::size_t>(i)] & kMayHitBoundary)))
      targets.row(i) = h.point.transpose();
  };
  const Index m = static_cast<Index>(free.size());
  if (parallel && m > 256) {
    tbb::parallel_for(tbb::blocked_range<Index>(0, m, 64), [&](const tbb::blocked_range<Index>& r) {
      for (Index k = r.begin(); k < r.end(); ++k) one(k);
    });
  } else {
    for (Index k = 0; k < m; ++k) one(k);
  }
}

// One try at the listed parts: each restarted from its rest shape (restart_part_from_rest), bent
// onto its rim by pure ARAP, then the short ICP (pairs from closest points, or along the normal
// when `along_normal`), the fold repair and the on-sheet pass, all on the parts' vertices alone.
// False (P partly changed) when a solve is not finite.
bool solve_parts(Solve& s, const std::vector<const Part*>& parts, bool along_normal, Points& P) {
  const UntangleOptions& o = s.options;
  const Index n = s.source.num_vertices();
  std::vector<Index> free;
  for (const Part* part : parts)
    free.insert(free.end(), part->vertices.begin(), part->vertices.end());
  std::sort(free.begin(), free.end());
  const Index m = static_cast<Index>(free.size());
  if (m == 0) return true;
  for (Index k = 0; k < m; ++k)
    s.local[static_cast<std::size_t>(free[static_cast<std::size_t>(k)])] = k;
  std::vector<Index> rim;  // every held neighbour (their rotations enter the rhs)
  {
    std::vector<std::uint8_t> on_rim(static_cast<std::size_t>(n), 0);
    for (Index i : free)
      for (SparseMatrix::InnerIterator it(s.model.W, i); it; ++it) {
        const Index j = it.row();
        if (s.local[static_cast<std::size_t>(j)] < 0 && !on_rim[static_cast<std::size_t>(j)])
          on_rim[static_cast<std::size_t>(j)] = 1, rim.push_back(j);
      }
  }
  // The restart; fewer than 3 or collinear rim vertices: the part starts where it is.
  for (const Part* part : parts) {
    std::vector<Index> members(part->vertices.size());
    std::iota(members.begin(), members.end(), Index(0));
    restart_part_from_rest(s.model, part->fit_to, part->vertices, members, P);
  }
  std::vector<Index> active = free;  // vertices whose rotations change
  active.insert(active.end(), rim.begin(), rim.end());
  auto fit_all = [&] { fit_rotations_at(s.model, P, active, true, o.parallel, s.R); };
  Matrix rhs(m, 3), x(m, 3);
  // Pure ARAP: the restarted parts bend onto their rims.
  if (o.warmup_iterations > 0) {
    CholeskySolver solver;
    solver.compute(arap_free_matrix(s.model, free, s.local, Vector::Constant(m, s.tie)),
                   s.analysis);
    for (int it = 0; it < o.warmup_iterations; ++it) {
      fit_all();
      for_each_row(m, o.parallel, [&](Index k) {
        const Index i = free[static_cast<std::size_t>(k)];
        const Vec3 b = arap_rhs_at(s.model, s.R, i) + s.tie * P.row(i).transpose();
        rhs.row(k) = minus_held_neighbours(s.model, P, s.local, i, b).transpose();
      });
      solver.solve(rhs, x);
      for (Index k = 0; k < m; ++k) P.row(free[static_cast<std::size_t>(k)]) = x.row(k);
    }
  }
  // Short non-rigid ICP on the free vertices: stiff to soft.
  std::vector<std::uint8_t> flags = s.base_flags;
  for (Index i = 0; i < n; ++i)
    if (s.local[static_cast<std::size_t>(i)] < 0) flags[static_cast<std::size_t>(i)] |= kSkipVertex;
  const int stages = std::max(1, std::min(o.stages, o.iterations));
  const int per_stage = o.iterations / stages, extra = o.iterations % stages;
  const Scalar reach = o.normal_pairs_reach_edges * s.target.mean_edge_length;
  Points targets = P;
  for (int stage = 0; stage < stages && o.iterations > 0; ++stage) {
    const Scalar ratio = stages > 1 ? static_cast<Scalar>(stage) / (stages - 1) : 1;
    const Scalar lambda =
        o.data_weight_start * std::pow(o.data_weight_end / o.data_weight_start, ratio);
    Vector extra_diag(m);
    for (Index k = 0; k < m; ++k)
      extra_diag[k] = lambda * s.share[free[static_cast<std::size_t>(k)]] + s.tie;
    CholeskySolver solver;
    solver.compute(arap_free_matrix(s.model, free, s.local, extra_diag), s.analysis);
    const int iters = per_stage + (stage < extra ? 1 : 0);
    for (int it = 0; it < iters; ++it) {
      const Points normals = vertex_normals(P, s.source.faces());
      if (along_normal) {
        pairs_along_normal(s, free, P, normals, reach, targets, o.parallel);
      } else {
        targets = find_correspondences(s.target, P, normals, s.copts, flags, o.parallel).targets;
      }
      fit_all();
      for_each_row(m, o.parallel, [&](Index k) {
        const Index i = free[static_cast<std::size_t>(k)];
        const Vec3 b = arap_rhs_at(s.model, s.R, i) + s.tie * P.row(i).transpose() +
                       lambda * s.share[i] * targets.row(i).transpose();
        rhs.row(k) = minus_held_neighbours(s.model, P, s.local, i, b).transpose();
      });
      solver.solve(rhs, x);
      for (Index k = 0; k < m; ++k) P.row(free[static_cast<std::size_t>(k)]) = x.row(k);
    }
  }
  for (Index i : free) s.local[static_cast<std::size_t>(i)] = -1;
  bool finite = true;
  for (Index i : free) finite = finite && P.row(i).allFinite();
  if (!finite) return false;
  // Onto the target: the fold repair (folds.h) and the on-sheet pass (on_sheet.h) on the free
  // vertices alone, so that a part is judged as the registration leaves the rest of the mesh
  // (both ran there already).
  std::vector<std::uint8_t> held(static_cast<std::size_t>(n), 1);
  for (Index i : free) held[static_cast<std::size_t>(i)] = 0;
  if (o.repair_folds) {
    FoldRepairOptions fo = o.fold_repair;
    fo.parallel = o.parallel;
    repair_folds(s.source, s.topo, s.model, P, held, fo);
  }
  if (o.on_sheet_pass)
    move_onto_own_sheet(s.source, s.topo, s.target, P, &s.model, held, s.copts, o.on_sheet,
                        o.parallel, nullptr, &s.analysis);
  return true;
}

}  // namespace

UntangleResult untangle_flipped_regions(const Mesh& source, const EdgeTopology& topo,
                                        const TargetSurface& target, const ArapModel& model,
                                        Points& P, const std::vector<std::uint8_t>& locked,
                                        const CorrespondenceOptions& copts,
                                        const UntangleOptions& options,
                                        const std::vector<Index>* centroid_faces,
                                        UntangleMeasure* measure) {
  const Index n = source.num_vertices();
  if (P.rows() != n || model.rest.rows() != n ||
      (!locked.empty() && static_cast<Index>(locked.size()) != n))
    throw_input_error(source.source(), "",
                      "untangle_flipped_regions: expected positions, rest shape and locks for " +
                          std::to_string(n) + " vertices");
  UntangleResult result;
  const Triangles& F = source.faces();
  const Index nf = F.rows();
  if (measure != nullptr) {
    if (static_cast<Index>(measure->hits.size()) != n ||
        static_cast<Index>(measure->centroid_faces.size()) != nf)
      throw_input_error(source.source(), "",
                        "untangle_flipped_regions: the measure needs one closest point per vertex "
                        "and one closest face per face");
    centroid_faces = &measure->centroid_faces;
  }
  if (nf == 0 || n == 0) return result;

  std::vector<std::uint8_t> flipped = centroid_faces != nullptr
                                          ? flipped_faces(F, P, target, *centroid_faces)
                                          : flipped_faces(F, P, target);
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
  Solve s{source,
          topo,
          target,
          model,
          copts,
          options,
          vertex_areas(source),
          {},
          1e-8 * model.mean_weight,
          std::vector<Eigen::Matrix3d>(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity()),
          std::vector<Index>(static_cast<std::size_t>(n), -1),
          {}};
  s.share /= std::max(s.share.sum(), 1e-300);
  s.base_flags.assign(static_cast<std::size_t>(n), 0);
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.face_count[e] != 2)
      for (int c = 0; c < 2; ++c)
        s.base_flags[static_cast<std::size_t>(topo.endpoints(e, c))] |= kMayHitBoundary;
  const Adjacency faces_of = vertex_faces(source);
  std::vector<std::uint8_t> moved(static_cast<std::size_t>(n), 0);
  std::vector<int> face_stamp(static_cast<std::size_t>(nf), -1);
  std::vector<Scalar> dist_was(static_cast<std::size_t>(n), 0);
  std::vector<Index> face_slot(measure != nullptr ? static_cast<std::size_t>(nf) : 0, -1);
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
    // The parts: connected sets of the grown regions' vertices but the locked ones, less every
    // part larger than the budget (max_region_share), which keeps its positions.
    std::vector<Part> parts;
    for (std::vector<Index>& members :
         connected_parts(W, all, in, locked, options.max_region_share * n)) {
      std::sort(members.begin(), members.end());
      Part part;
      part.vertices = std::move(members);
      parts.push_back(std::move(part));
    }
    if (parts.empty()) break;
    std::vector<Index> free;
    for (const Part& part : parts)
      free.insert(free.end(), part.vertices.begin(), part.vertices.end());
    // Each part's restart is fitted to its rim and the held ring beyond it (two rings: a rim
    // alone can be collinear, as along a strip's cross-section).
    for (Index i : free) s.local[static_cast<std::size_t>(i)] = 0;
    for (Part& part : parts) {
      std::vector<Index> rim;
      for (Index i : part.vertices)
        for (SparseMatrix::InnerIterator it(W, i); it; ++it)
          if (s.local[static_cast<std::size_t>(it.row())] < 0) rim.push_back(it.row());
      std::sort(rim.begin(), rim.end());
      rim.erase(std::unique(rim.begin(), rim.end()), rim.end());
      part.fit_to = rim;
      for (Index j : rim)
        for (SparseMatrix::InnerIterator it(W, j); it; ++it)
          if (s.local[static_cast<std::size_t>(it.row())] < 0) part.fit_to.push_back(it.row());
      std::sort(part.fit_to.begin(), part.fit_to.end());
      part.fit_to.erase(std::unique(part.fit_to.begin(), part.fit_to.end()), part.fit_to.end());
    }
    for (Index i : free) s.local[static_cast<std::size_t>(i)] = -1;

    const Points before = P;
    const std::vector<std::uint8_t> folds_was = folded_face_flags(source, topo, before);
    if (measure != nullptr) {  // the measure is of P as it is: no query
      for (Index i : free)
        dist_was[static_cast<std::size_t>(i)] =
            distance_of(measure->hits[static_cast<std::size_t>(i)]);
    } else {
      const std::vector<SurfacePoint> h = closest_hits(target, before, free);
      for (std::size_t k = 0; k < free.size(); ++k)
        dist_was[static_cast<std::size_t>(free[k])] = distance_of(h[k]);
    }
    // The tries: all parts with the first pairing (closest points, or along the normal with
    // pairs_along_normal); with retry_rejected the parts the guard rejected once more with the
    // other pairing (with best_of_both every part, each keeping the better result that passes).
    std::vector<std::uint8_t> kept(parts.size(), 0);
    std::vector<Index> score(parts.size(), 0);  // flipped + folded faces of a kept part
    const std::vector<std::uint8_t> flipped_start = flipped;
    Points first;  // with best_of_both: the first try's result
    const int tries = options.retry_rejected ? 2 : 1;
    for (int attempt = 0; attempt < tries; ++attempt) {
      std::vector<const Part*> trying;
      for (std::size_t p = 0; p < parts.size(); ++p)
        if (!kept[p] || options.best_of_both) trying.push_back(&parts[p]);
      if (trying.empty()) break;
      if (attempt > 0 && options.best_of_both) {
        first = P;
        for (const Part* part : trying)
          for (Index i : part->vertices) P.row(i) = before.row(i);
      }
      const bool along_normal = (attempt > 0) != options.pairs_along_normal;
      if (!solve_parts(s, trying, along_normal, P)) {
        P = before;
        throw NumericalError("untangle_flipped_regions: a region's solve is not finite");
      }
      // The guard, part by part: fewer flipped faces, no more folded ones, no farther away.
      std::vector<Index> touched, tried;
      ++stamp;
      for (const Part* part : trying) {
        tried.insert(tried.end(), part->vertices.begin(), part->vertices.end());
        for (Index i : part->vertices)
          for (Index f : faces_of.row(i))
            if (face_stamp[static_cast<std::size_t>(f)] != stamp)
              face_stamp[static_cast<std::size_t>(f)] = stamp, touched.push_back(f);
      }
      std::vector<std::uint8_t> flipped_now = flipped;
      std::vector<Index> touched_closest;  // with a measure: its entries for the kept parts
      test_faces(F, P, target, orientation, touched, flipped_now,
                 measure != nullptr ? &touched_closest : nullptr);
      if (measure != nullptr)
        for (std::size_t k = 0; k < touched.size(); ++k)
          face_slot[static_cast<std::size_t>(touched[k])] = static_cast<Index>(k);
      const std::vector<std::uint8_t> folds_now = folded_face_flags(source, topo, P);
      const std::vector<SurfacePoint> h_now = closest_hits(target, P, tried);
      std::size_t at = 0;
      for (std::size_t p = 0, t = 0; p < parts.size(); ++p) {
        if (kept[p] && !options.best_of_both) continue;
        const Part& part = *trying[t++];
        ++stamp;
        Index flip0 = 0, flip1 = 0, fold0 = 0, fold1 = 0;
        Scalar dist0 = 0, dist1 = 0;
        const std::size_t first_hit = at;
        for (Index i : part.vertices) {
          dist0 += dist_was[static_cast<std::size_t>(i)];
          dist1 += distance_of(h_now[at++]);
          for (Index f : faces_of.row(i)) {
            const std::size_t sf = static_cast<std::size_t>(f);
            if (face_stamp[sf] == stamp) continue;
            face_stamp[sf] = stamp;
            flip0 += flipped_start[sf];
            flip1 += flipped_now[sf];
            fold0 += folds_was[sf];
            fold1 += folds_now[sf];
          }
        }
        if (attempt == 0)
          ++result.regions;
        else
          ++result.retries;
        const Scalar size = static_cast<Scalar>(part.vertices.size());
        const bool keep =
            flip1 < flip0 &&
            (options.folds_with_flips ? flip1 + fold1 < flip0 + fold0 : fold1 <= fold0) &&
            dist1 <= dist0 * (1 + std::max<Scalar>(options.distance_tolerance, 0)) +
                         size * options.distance_floor_edges * target.mean_edge_length;
        const bool better = keep && (!kept[p] || flip1 + fold1 < score[p]);
        if (better) {
          if (!kept[p]) ++result.regions_kept;
          kept[p] = 1;
          score[p] = flip1 + fold1;
          if (attempt > 0) ++result.retries_kept;
          for (Index i : part.vertices) {
            moved[static_cast<std::size_t>(i)] = 1;
            for (Index f : faces_of.row(i))
              flipped[static_cast<std::size_t>(f)] = flipped_now[static_cast<std::size_t>(f)];
          }
          if (measure != nullptr) {  // the guard's queries are the measure of the part's state
            std::size_t k = first_hit;
            for (Index i : part.vertices) {
              measure->hits[static_cast<std::size_t>(i)] = h_now[k++];
              for (Index f : faces_of.row(i))
                measure->centroid_faces[static_cast<std::size_t>(f)] =
                    touched_closest[static_cast<std::size_t>(
                        face_slot[static_cast<std::size_t>(f)])];
            }
          }
        } else if (kept[p]) {
          for (Index i : part.vertices) P.row(i) = first.row(i);
        } else {
          for (Index i : part.vertices) P.row(i) = before.row(i);
        }
      }
    }
    ++result.rounds;
  }
  result.flipped_after = count(flipped);
  for (std::uint8_t v : moved) result.vertices_moved += v;
  return result;
}

}  // namespace lsmap
