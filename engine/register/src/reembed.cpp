#include "lsmap/register/reembed.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "flipped_parts.h"
#include "lsmap/core/error.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/normal_search.h"
#include "lsmap/register/untangle.h"
#include "lsmap/solve/cholesky.h"

namespace lsmap {

namespace {

// Symmetrized mean-value weights of the source: w_ij = w_ji = the sum, over the faces at edge ij,
// of tan(a_i / 2) / |e| + tan(a_j / 2) / |e| (a_i the face's angle at i); always positive.
SparseMatrix symmetric_mean_value_weights(const Mesh& source) {
  const Points& V = source.vertices();
  const Triangles& F = source.faces();
  std::vector<Eigen::Triplet<Scalar, Index>> entries;
  entries.reserve(static_cast<std::size_t>(F.rows()) * 12);
  for (Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index i = F(f, c), j = F(f, (c + 1) % 3), k = F(f, (c + 2) % 3);
      if (i == j || i == k || j == k) continue;
      const Vec3 a = V.row(j) - V.row(i), b = V.row(k) - V.row(i);
      const Scalar la = a.norm(), lb = b.norm();
      if (la <= 0 || lb <= 0) continue;
      const Scalar t = std::tan(std::atan2(a.cross(b).norm(), a.dot(b)) / 2);
      for (const auto& [j2, l] : {std::pair<Index, Scalar>{j, la}, {k, lb}}) {
        const Scalar w = std::max<Scalar>(t / l, 1e-12);
        entries.emplace_back(i, j2, w);
        entries.emplace_back(j2, i, w);
      }
    }
  SparseMatrix W(source.num_vertices(), source.num_vertices());
  W.setFromTriplets(entries.begin(), entries.end());
  return W;
}

using flipped_parts::count;

}  // namespace

ReembedResult reembed_flipped_regions(const Mesh& source, const EdgeTopology& topo,
                                      const TargetSurface& target, const ArapModel& model,
                                      Points& P, const std::vector<std::uint8_t>& locked,
                                      const ReembedOptions& o,
                                      const std::vector<Index>* centroid_faces) {
  const Index n = source.num_vertices();
  if (P.rows() != n || (!locked.empty() && static_cast<Index>(locked.size()) != n) ||
      model.rest.rows() != n)
    throw_input_error(source.source(), "",
                      "reembed_flipped_regions: expected positions, locks and rest shape for " +
                          std::to_string(n) + " vertices");
  ReembedResult result;
  const Triangles& F = source.faces();
  if (n == 0 || F.rows() == 0) return result;

  // Held: the locked vertices and the source's boundary (as relax_flipped_faces()).
  const std::vector<std::uint8_t> held = flipped_parts::held_vertices(n, locked, topo);

  std::vector<std::uint8_t> flipped = centroid_faces != nullptr
                                          ? flipped_faces(F, P, target, *centroid_faces)
                                          : flipped_faces(F, P, target);
  std::vector<std::uint8_t> folded = folded_face_flags(source, topo, P);
  result.flipped_before = count(flipped);
  result.folded_before = count(folded);
  if (result.flipped_before + result.folded_before == 0) {
    result.flipped_after = result.flipped_before;
    result.folded_after = result.folded_before;
    return result;
  }

  const SparseMatrix Wmv = symmetric_mean_value_weights(source);
  const Adjacency faces_of = vertex_faces(source);
  const Scalar min_cos = std::cos(std::clamp<Scalar>(o.sheet_angle_degrees, 0, 180) * M_PI / 180);
  const Scalar rim_cos = std::cos(std::clamp<Scalar>(o.max_rim_angle_degrees, 0, 180) * M_PI / 180);
  const Scalar floor = o.distance_floor_edges * target.mean_edge_length;
  std::vector<Index> local(static_cast<std::size_t>(n), -1);
  std::vector<int> stamp(static_cast<std::size_t>(F.rows()), -1);
  int visit = 0;

  for (int round = 0; round < o.rounds; ++round) {
    const std::vector<std::vector<Index>> parts = flipped_parts::bad_face_parts(
        F, model.W, flipped, folded, held, o.rings + round * o.ring_growth,
        o.max_region_share * static_cast<Scalar>(n));
    if (parts.empty()) break;
    ++result.rounds;
    const Points start = P;

    std::vector<Index> free;
    for (const auto& part : parts) free.insert(free.end(), part.begin(), part.end());
    const Index m = static_cast<Index>(free.size());
    Points q(m, 3);
    for (Index k = 0; k < m; ++k) q.row(k) = P.row(free[static_cast<std::size_t>(k)]);
    std::vector<SurfacePoint> hits = target.index->closest_points(q);
    std::vector<Scalar> dist_before(static_cast<std::size_t>(m), 0);
    for (Index k = 0; k < m; ++k)
      if (hits[static_cast<std::size_t>(k)].found())
        dist_before[static_cast<std::size_t>(k)] = hits[static_cast<std::size_t>(k)].distance;

    std::vector<std::uint8_t> tried(parts.size(), 0);
    for (std::size_t pi = 0; pi < parts.size(); ++pi) {
      const std::vector<Index>& part = parts[pi];
      ++result.parts;
      const Index pm = static_cast<Index>(part.size());
      for (Index k = 0; k < pm; ++k)
        local[static_cast<std::size_t>(part[static_cast<std::size_t>(k)])] = k;
      // The rim: the part's neighbours (all fixed in this round).
      std::vector<Index> rim;
      for (Index i : part)
        for (SparseMatrix::InnerIterator it(Wmv, i); it; ++it)
          if (local[static_cast<std::size_t>(it.row())] < 0) rim.push_back(it.row());
      std::sort(rim.begin(), rim.end());
      rim.erase(std::unique(rim.begin(), rim.end()), rim.end());
      auto clear_local = [&] {
        for (Index i : part) local[static_cast<std::size_t>(i)] = -1;
      };
      if (rim.size() < 3) {
        clear_local();
        continue;
      }
      // The Tutte system of the part: sum_j w_ij (x_i - x_j) = 0, the rim's x_j = fixed(j) given
      // (d coordinates each).
      auto tutte = [&](int d, const std::function<Eigen::VectorXd(Index)>& fixed) {
        std::vector<Eigen::Triplet<Scalar, Index>> entries;
        Matrix rhs = Matrix::Zero(pm, d);
        for (Index k = 0; k < pm; ++k) {
          const Index i = part[static_cast<std::size_t>(k)];
          Scalar diag = 0;
          for (SparseMatrix::InnerIterator it(Wmv, i); it; ++it) {
            const Index j = it.row();
            if (j == i) continue;
            const Scalar w = it.value();
            diag += w;
            const Index lj = local[static_cast<std::size_t>(j)];
            if (lj >= 0)
              entries.emplace_back(k, lj, -w);
            else
              rhs.row(k) += w * fixed(j).transpose();
          }
          entries.emplace_back(k, k, diag * (1 + 1e-12));
        }
        SparseMatrix L(pm, pm);
        L.setFromTriplets(entries.begin(), entries.end());
        CholeskySolver solver;
        solver.compute(L);
        return Matrix(solver.solve(rhs));
      };
      // The plane: through the rim's mean, normal to the mean target normal at the rim.
      Points rq(static_cast<Index>(rim.size()), 3);
      for (std::size_t r = 0; r < rim.size(); ++r) rq.row(static_cast<Index>(r)) = P.row(rim[r]);
      const std::vector<SurfacePoint> rh = target.index->closest_points(rq);
      Vec3 nsum = Vec3::Zero(), origin = Vec3::Zero();
      std::vector<Vec3> rn(rim.size(), Vec3::Zero());
      for (std::size_t r = 0; r < rim.size(); ++r) {
        origin += rq.row(static_cast<Index>(r)).transpose();
        if (rh[r].found()) rn[r] = flipped_parts::target_normal_at(target, rh[r]);
        nsum += rn[r];
      }
      origin /= static_cast<Scalar>(rim.size());
      bool flat = nsum.norm() > 0;
      const Vec3 nrm = flat ? Vec3(nsum.normalized()) : Vec3(Vec3::UnitZ());
      for (const Vec3& x : rn) flat = flat && x.dot(nrm) >= rim_cos;
      if (!flat) {
        ++result.parts_curved;
        if (!o.curved_membrane) {
          clear_local();
          continue;
        }
        // The membrane: the part solved in space with its rim fixed, each vertex then lifted
        // onto the target along the membrane's normal there.
        const Matrix X = tutte(3, [&](Index j) { return Eigen::VectorXd(P.row(j).transpose()); });
        auto at = [&](Index vtx) -> Vec3 {
          const Index lk = local[static_cast<std::size_t>(vtx)];
          return lk >= 0 ? Vec3(X.row(lk).transpose()) : Vec3(P.row(vtx).transpose());
        };
        Scalar radius = 0;
        for (std::size_t r = 0; r < rim.size(); ++r)
          radius = std::max(radius, (rq.row(static_cast<Index>(r)).transpose() - origin).norm());
        const Scalar reach = radius + o.reach_edges * target.mean_edge_length;
        std::vector<Vec3> lifted_to(static_cast<std::size_t>(pm));
        for_each_row(pm, o.parallel, [&](Index k) {
          const Index i = part[static_cast<std::size_t>(k)];
          Vec3 nv = Vec3::Zero();
          for (Index f : faces_of.row(i)) {
            const Vec3 a = at(F(f, 0)), b = at(F(f, 1)), c = at(F(f, 2));
            nv += (b - a).cross(c - a);
          }
          const Vec3 p = X.row(k).transpose();
          Vec3 to = p;
          if (nv.norm() > 0) {
            const Vec3 nn = nv.normalized();
            const SurfacePoint a = search_along_normal(target, p, nn, min_cos, reach);
            if (a.found()) {
              to = a.point;
            } else {
              const SurfacePoint h = target.index->closest_point(p);
              if (h.found() && flipped_parts::target_normal_at(target, h).dot(nn) >= min_cos)
                to = h.point;
            }
          }
          lifted_to[static_cast<std::size_t>(k)] = to;
        });
        for (Index k = 0; k < pm; ++k)
          P.row(part[static_cast<std::size_t>(k)]) =
              lifted_to[static_cast<std::size_t>(k)].transpose();
        tried[pi] = 1;
        clear_local();
        continue;
      }
      const Vec3 u =
          (std::abs(nrm.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(nrm).normalized();
      const Vec3 v = nrm.cross(u);
      auto flat_of = [&](const Vec3& p) {
        const Vec3 d = p - origin;
        return Eigen::Vector2d(d.dot(u), d.dot(v));
      };
      Scalar height = 0;
      for (std::size_t r = 0; r < rim.size(); ++r)
        height = std::max(height,
                          std::abs((rq.row(static_cast<Index>(r)).transpose() - origin).dot(nrm)));

      const Matrix x =
          tutte(2, [&](Index j) { return Eigen::VectorXd(flat_of(P.row(j).transpose())); });

      // Orientation of the embedding, face by face (the rim's faces included).
      ++visit;
      bool injective = true;
      auto flat_pos = [&](Index vtx) -> Eigen::Vector2d {
        const Index lk = local[static_cast<std::size_t>(vtx)];
        return lk >= 0 ? Eigen::Vector2d(x.row(lk).transpose()) : flat_of(P.row(vtx).transpose());
      };
      for (Index i : part)
        for (Index f : faces_of.row(i)) {
          if (stamp[static_cast<std::size_t>(f)] == visit) continue;
          stamp[static_cast<std::size_t>(f)] = visit;
          const Eigen::Vector2d a = flat_pos(F(f, 0)), b = flat_pos(F(f, 1)), c = flat_pos(F(f, 2));
          const Eigen::Vector2d e1 = b - a, e2 = c - a;
          if (e1.x() * e2.y() - e1.y() * e2.x() <= 0) injective = false;
        }
      result.parts_injective += injective;

      // The lift: along the plane's normal onto the target, on a sheet that faces its way.
      const Scalar reach = 2 * height + o.reach_edges * target.mean_edge_length;
      Points lifted(pm, 3);
      for (Index k = 0; k < pm; ++k)
        lifted.row(k) = (origin + x(k, 0) * u + x(k, 1) * v).transpose();
      const std::vector<SurfacePoint> ch = target.index->closest_points(lifted);
      for_each_row(pm, o.parallel, [&](Index k) {
        const Vec3 p = lifted.row(k).transpose();
        const Index i = part[static_cast<std::size_t>(k)];
        const SurfacePoint a = search_along_normal(target, p, nrm, min_cos, reach);
        if (a.found()) {
          P.row(i) = a.point.transpose();
        } else if (ch[static_cast<std::size_t>(k)].found() &&
                   flipped_parts::target_normal_at(target, ch[static_cast<std::size_t>(k)])
                           .dot(nrm) >= min_cos) {
          P.row(i) = ch[static_cast<std::size_t>(k)].point.transpose();
        } else {
          P.row(i) = p.transpose();
        }
      });
      tried[pi] = 1;
      clear_local();
    }

    // The guard, part by part (a face touches at most one part).
    // Only the faces around the free vertices can have changed: only they are tested again.
    std::vector<std::uint8_t> flipped_now = flipped;
    retest_flipped_faces_around(F, P, target, faces_of, free, flipped_now);
    const std::vector<std::uint8_t> folded_now = folded_face_flags(source, topo, P);
    for (Index k = 0; k < m; ++k) q.row(k) = P.row(free[static_cast<std::size_t>(k)]);
    hits = target.index->closest_points(q);
    // The flipped faces may turn into folded ones (folds_may_grow), as long as both drop.
    const Index kept_here = flipped_parts::guard_parts(
        parts, tried, dist_before, hits, faces_of, folded, flipped_now, folded_now,
        {o.distance_tolerance, floor, true}, start, P, flipped, result.vertices_moved);
    result.parts_kept += kept_here;
    folded = folded_face_flags(source, topo, P);
    if (kept_here == 0) break;
  }
  result.flipped_after = count(flipped);
  result.folded_after = count(folded);
  return result;
}

}  // namespace lsmap
