#include "lsmap/register/relax.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "flipped_parts.h"
#include "lsmap/core/error.h"
#include "lsmap/register/arap.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/normal_search.h"
#include "lsmap/register/untangle.h"

namespace lsmap {

namespace {

// A vertex's neighbours with their relaxation weights.
struct Neighbours {
  std::vector<Index> start;  // n + 1 offsets
  std::vector<Index> vertex;
  std::vector<Scalar> weight;
};

// Mean-value weights of the source (w_ij = sum over the faces at edge ij of tan(a/2) / |e_ij|,
// a the face's angle at i; not symmetric, always positive), or 1 per edge when `uniform`.
Neighbours relaxation_weights(const Mesh& source, bool uniform) {
  const Index n = source.num_vertices();
  const Points& V = source.vertices();
  const Triangles& F = source.faces();
  std::vector<std::vector<std::pair<Index, Scalar>>> rows(static_cast<std::size_t>(n));
  auto add = [&](Index i, Index j, Scalar w) {
    auto& r = rows[static_cast<std::size_t>(i)];
    for (auto& e : r)
      if (e.first == j) {
        if (!uniform) e.second += w;
        return;
      }
    r.emplace_back(j, uniform ? Scalar(1) : w);
  };
  for (Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index i = F(f, c), j = F(f, (c + 1) % 3), k = F(f, (c + 2) % 3);
      if (i == j || i == k || j == k) continue;
      const Vec3 a = V.row(j) - V.row(i), b = V.row(k) - V.row(i);
      const Scalar la = a.norm(), lb = b.norm();
      if (la <= 0 || lb <= 0) continue;
      const Scalar angle = std::atan2(a.cross(b).norm(), a.dot(b));
      const Scalar t = std::tan(angle / 2);
      add(i, j, t / la);
      add(i, k, t / lb);
    }
  Neighbours out;
  out.start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (Index i = 0; i < n; ++i) {
    const auto& r = rows[static_cast<std::size_t>(i)];
    out.start[static_cast<std::size_t>(i) + 1] =
        out.start[static_cast<std::size_t>(i)] + static_cast<Index>(r.size());
    for (const auto& e : r) {
      out.vertex.push_back(e.first);
      out.weight.push_back(std::max<Scalar>(e.second, 1e-12));
    }
  }
  return out;
}

// The flipped faces by the size of their edge-connected region (RelaxResult's classes).
void classify(const EdgeTopology& topo, const std::vector<std::uint8_t>& flipped, RelaxResult& r) {
  const Index nf = static_cast<Index>(flipped.size());
  std::vector<std::uint8_t> seen(flipped.size(), 0);
  std::vector<Index> region;
  for (Index f0 = 0; f0 < nf; ++f0) {
    if (!flipped[static_cast<std::size_t>(f0)] || seen[static_cast<std::size_t>(f0)]) continue;
    region.assign(1, f0);
    seen[static_cast<std::size_t>(f0)] = 1;
    for (std::size_t q = 0; q < region.size(); ++q)
      for (int c = 0; c < 3; ++c) {
        const Index e = topo.face_edges(region[q], c);
        if (e < 0) continue;
        for (Index g : topo.edge_faces.row(e))
          if (flipped[static_cast<std::size_t>(g)] && !seen[static_cast<std::size_t>(g)]) {
            seen[static_cast<std::size_t>(g)] = 1;
            region.push_back(g);
          }
      }
    const Index s = static_cast<Index>(region.size());
    (s == 1     ? r.flipped_single
     : s == 2   ? r.flipped_pair
     : s <= 20  ? r.flipped_small
     : s <= 200 ? r.flipped_medium
                : r.flipped_large) += s;
  }
}

}  // namespace

RelaxResult relax_flipped_faces(const Mesh& source, const EdgeTopology& topo,
                                const TargetSurface& target, const ArapModel& model, Points& P,
                                const std::vector<std::uint8_t>& locked, const RelaxOptions& o,
                                const std::vector<Index>* centroid_faces) {
  const Index n = source.num_vertices();
  if (P.rows() != n || (!locked.empty() && static_cast<Index>(locked.size()) != n) ||
      model.rest.rows() != n)
    throw_input_error(source.source(), "",
                      "relax_flipped_faces: expected positions, locks and rest shape for " +
                          std::to_string(n) + " vertices");
  RelaxResult result;
  const Triangles& F = source.faces();
  if (n == 0 || F.rows() == 0) return result;

  // Held: the locked vertices and the source's boundary (a free rim would shrink onto its
  // neighbours under the averaging).
  const std::vector<std::uint8_t> held = flipped_parts::held_vertices(n, locked, topo);

  const Neighbours nb = relaxation_weights(source, !o.mean_value_weights);
  const Adjacency faces_of = vertex_faces(source);
  const Scalar min_cos = std::cos(std::clamp<Scalar>(o.sheet_angle_degrees, 0, 180) * M_PI / 180);
  const Scalar reach = o.reach_edges * target.mean_edge_length;
  const Scalar floor = o.distance_floor_edges * target.mean_edge_length;

  std::vector<std::uint8_t> flipped = centroid_faces != nullptr
                                          ? flipped_faces(F, P, target, *centroid_faces)
                                          : flipped_faces(F, P, target);
  std::vector<std::uint8_t> folded = folded_face_flags(source, topo, P);
  using flipped_parts::count;
  result.flipped_before = count(flipped);
  result.folded_before = count(folded);
  classify(topo, flipped, result);

  for (int round = 0; round < o.rounds; ++round) {
    // The free vertices: those of the bad faces plus rings, in connected parts.
    const std::vector<std::vector<Index>> parts = flipped_parts::bad_face_parts(
        F, model.W, flipped, folded, held, o.rings + round * o.ring_growth,
        o.max_region_share * static_cast<Scalar>(n));
    if (parts.empty()) break;
    ++result.rounds;
    std::vector<Index> free;
    for (const auto& part : parts) free.insert(free.end(), part.begin(), part.end());
    const Index m = static_cast<Index>(free.size());
    const Points start = P;

    // Each free vertex's sheet: the target's normal at its closest point.
    Points q(m, 3);
    for (Index k = 0; k < m; ++k) q.row(k) = P.row(free[static_cast<std::size_t>(k)]);
    std::vector<SurfacePoint> hits = target.index->closest_points(q);
    std::vector<Scalar> dist_before(static_cast<std::size_t>(m), 0);
    std::vector<Vec3> sheet(static_cast<std::size_t>(m), Vec3::Zero());
    for (Index k = 0; k < m; ++k) {
      const SurfacePoint& h = hits[static_cast<std::size_t>(k)];
      if (!h.found()) continue;
      dist_before[static_cast<std::size_t>(k)] = h.distance;
      sheet[static_cast<std::size_t>(k)] = flipped_parts::target_normal_at(target, h);
    }

    // The tangent step of free vertex k: toward the weighted average of its neighbours, in its
    // sheet's tangent plane.
    auto tangent_step = [&](Index k) -> Vec3 {
      const Index i = free[static_cast<std::size_t>(k)];
      Vec3 c = Vec3::Zero();
      Scalar wsum = 0;
      for (Index a = nb.start[static_cast<std::size_t>(i)];
           a < nb.start[static_cast<std::size_t>(i) + 1]; ++a) {
        const Scalar w = nb.weight[static_cast<std::size_t>(a)];
        c += w * P.row(nb.vertex[static_cast<std::size_t>(a)]).transpose();
        wsum += w;
      }
      const Vec3 p = P.row(i).transpose();
      if (wsum <= 0) return p;
      Vec3 d = c / wsum - p;
      const Vec3& s = sheet[static_cast<std::size_t>(k)];
      d -= s * s.dot(d);
      return p + d;
    };
    // Free vertex k put at p and back onto the target on the same sheet: the closest point `h`
    // if its normal agrees with the sheet's, else the nearest such point along the sheet's
    // normal, else p itself.
    auto land = [&](Index k, const Vec3& p, const SurfacePoint& h) {
      const std::size_t sk = static_cast<std::size_t>(k);
      const Index i = free[sk];
      Vec3& s = sheet[sk];
      if (h.found()) {
        const Vec3 ns = flipped_parts::target_normal_at(target, h);
        if (s.squaredNorm() == 0 || ns.dot(s) >= min_cos) {
          P.row(i) = h.point.transpose();
          s = ns;
          return;
        }
      }
      if (s.squaredNorm() > 0) {
        const SurfacePoint a = search_along_normal(target, p, s, min_cos, reach);
        if (a.found()) {
          P.row(i) = a.point.transpose();
          const Vec3 ns = flipped_parts::target_normal_at(target, a);
          if (ns.squaredNorm() > 0) s = ns;
          return;
        }
      }
      P.row(i) = p.transpose();
    };
    for (int sweep = 0; sweep < o.sweeps; ++sweep) {
      if (o.gauss_seidel) {
        for (Index k = 0; k < m; ++k) {
          const Vec3 p = tangent_step(k);
          land(k, p, target.index->closest_point(p));
        }
        continue;
      }
      // Jacobi: all the tangent steps, then one batch of closest points.
      for (Index k = 0; k < m; ++k) q.row(k) = tangent_step(k).transpose();
      hits = target.index->closest_points(q);
      for_each_row(m, true, [&](Index k) {
        land(k, q.row(k).transpose(), hits[static_cast<std::size_t>(k)]);
      });
    }

    // The guard, part by part (the parts are separated by held vertices, so a face touches at
    // most one part).
    // Only the faces around the free vertices can have changed: only they are tested again.
    std::vector<std::uint8_t> flipped_now = flipped;
    retest_flipped_faces_around(F, P, target, faces_of, free, flipped_now);
    const std::vector<std::uint8_t> folded_now = folded_face_flags(source, topo, P);
    for (Index k = 0; k < m; ++k) q.row(k) = P.row(free[static_cast<std::size_t>(k)]);
    hits = target.index->closest_points(q);
    result.parts += static_cast<Index>(parts.size());
    const Index kept_here = flipped_parts::guard_parts(
        parts, {}, dist_before, hits, faces_of, folded, flipped_now, folded_now,
        {o.distance_tolerance, floor, o.folds_may_grow}, start, P, flipped, result.vertices_moved);
    result.parts_kept += kept_here;
    folded = folded_face_flags(source, topo, P);
    if (kept_here == 0) break;
  }
  result.flipped_after = count(flipped);
  result.folded_after = count(folded);
  return result;
}

}  // namespace lsmap
