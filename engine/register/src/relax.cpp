#include "lsmap/register/relax.h"

#include <algorithm>
#include <cmath>
#include <string>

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

// The unit target normal interpolated at a surface point (zero if it vanishes).
Vec3 sheet_normal(const TargetSurface& target, const SurfacePoint& h) {
  const Triangles& TF = target.mesh->faces();
  Vec3 nt = Vec3::Zero();
  for (int c = 0; c < 3; ++c) nt += h.weights[c] * target.normals.row(TF(h.face, c)).transpose();
  const Scalar len = nt.norm();
  return len > 0 ? Vec3(nt / len) : Vec3(Vec3::Zero());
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
  std::vector<std::uint8_t> held(static_cast<std::size_t>(n), 0);
  for (Index i = 0; i < n; ++i)
    held[static_cast<std::size_t>(i)] = !locked.empty() && locked[static_cast<std::size_t>(i)];
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.face_count[e] != 2)
      for (int c = 0; c < 2; ++c) held[static_cast<std::size_t>(topo.endpoints(e, c))] = 1;

  const Neighbours nb = relaxation_weights(source, !o.mean_value_weights);
  const Adjacency faces_of = vertex_faces(source);
  const Scalar min_cos = std::cos(std::clamp<Scalar>(o.sheet_angle_degrees, 0, 180) * M_PI / 180);
  const Scalar reach = o.reach_edges * target.mean_edge_length;
  const Scalar floor = o.distance_floor_edges * target.mean_edge_length;

  std::vector<std::uint8_t> flipped = centroid_faces != nullptr
                                          ? flipped_faces(F, P, target, *centroid_faces)
                                          : flipped_faces(F, P, target);
  std::vector<std::uint8_t> folded = folded_face_flags(source, topo, P);
  auto count = [](const std::vector<std::uint8_t>& flags) {
    Index c = 0;
    for (std::uint8_t x : flags) c += x != 0;
    return c;
  };
  result.flipped_before = count(flipped);
  result.folded_before = count(folded);
  classify(topo, flipped, result);

  std::vector<int> stamp(static_cast<std::size_t>(F.rows()), -1);
  int visit = 0;
  for (int round = 0; round < o.rounds; ++round) {
    // The free vertices: those of the bad faces plus rings, in connected parts.
    std::vector<std::uint8_t> in(static_cast<std::size_t>(n), 0);
    std::vector<Index> seeds;
    for (Index f = 0; f < F.rows(); ++f) {
      if (!flipped[static_cast<std::size_t>(f)] && !folded[static_cast<std::size_t>(f)]) continue;
      for (int c = 0; c < 3; ++c) {
        const Index v = F(f, c);
        if (!in[static_cast<std::size_t>(v)])
          in[static_cast<std::size_t>(v)] = 1, seeds.push_back(v);
      }
    }
    if (seeds.empty()) break;
    grow_by_rings(model.W, seeds, o.rings + round * o.ring_growth, in);
    const std::vector<std::vector<Index>> parts =
        connected_parts(model.W, seeds, in, held, o.max_region_share * static_cast<Scalar>(n));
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
      sheet[static_cast<std::size_t>(k)] = sheet_normal(target, h);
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
        const Vec3 ns = sheet_normal(target, h);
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
          const Vec3 ns = sheet_normal(target, a);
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
    std::vector<Index> local(static_cast<std::size_t>(n), -1);
    for (Index k = 0; k < m; ++k)
      local[static_cast<std::size_t>(free[static_cast<std::size_t>(k)])] = k;
    Index kept_here = 0;
    for (const auto& part : parts) {
      ++result.parts;
      ++visit;
      Index fb = 0, fa = 0, gb = 0, ga = 0;
      Scalar db = 0, da = 0;
      for (Index v : part) {
        const std::size_t lk = static_cast<std::size_t>(local[static_cast<std::size_t>(v)]);
        db += dist_before[lk];
        da += hits[lk].found() ? hits[lk].distance : 0;
        for (Index f : faces_of.row(v)) {
          if (stamp[static_cast<std::size_t>(f)] == visit) continue;
          stamp[static_cast<std::size_t>(f)] = visit;
          const std::size_t sf = static_cast<std::size_t>(f);
          fb += flipped[sf], gb += folded[sf], fa += flipped_now[sf], ga += folded_now[sf];
        }
      }
      const Scalar size = static_cast<Scalar>(part.size());
      const bool keep = fa <= fb && fa + ga < fb + gb && (o.folds_may_grow || ga <= gb) &&
                        da / size <= (1 + o.distance_tolerance) * (db / size) + floor;
      if (keep) {
        ++result.parts_kept;
        ++kept_here;
        result.vertices_moved += static_cast<Index>(part.size());
        for (Index v : part)
          for (Index f : faces_of.row(v))
            flipped[static_cast<std::size_t>(f)] = flipped_now[static_cast<std::size_t>(f)];
      } else {
        for (Index v : part) P.row(v) = start.row(v);
      }
    }
    folded = folded_face_flags(source, topo, P);
    if (kept_here == 0) break;
  }
  result.flipped_after = count(flipped);
  result.folded_after = count(folded);
  return result;
}

}  // namespace lsmap
