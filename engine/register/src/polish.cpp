#include "lsmap/register/polish.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "flipped_parts.h"
#include "lsmap/core/error.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/normal_search.h"
#include "lsmap/register/untangle.h"

namespace lsmap {

namespace {

using flipped_parts::count;

Vec3 face_normal(const Points& V, const Triangles& F, Index f) {
  const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

}  // namespace

PolishResult polish_flips_and_folds(const Mesh& source, const EdgeTopology& topo,
                                    const TargetSurface& target, Points& P,
                                    const std::vector<std::uint8_t>& locked, const PolishOptions& o,
                                    const std::vector<Index>* centroid_faces) {
  const Index n = source.num_vertices();
  if (P.rows() != n || (!locked.empty() && static_cast<Index>(locked.size()) != n))
    throw_input_error(source.source(), "",
                      "polish_flips_and_folds: expected positions and locks for " +
                          std::to_string(n) + " vertices");
  PolishResult result;
  const Triangles& F = source.faces();
  const Points& X = source.vertices();
  if (n == 0 || F.rows() == 0) return result;

  const std::vector<std::uint8_t> held = flipped_parts::held_vertices(n, locked, topo);

  std::vector<std::uint8_t> flipped = centroid_faces != nullptr
                                          ? flipped_faces(F, P, target, *centroid_faces)
                                          : flipped_faces(F, P, target);
  std::vector<std::uint8_t> folded = folded_face_flags(source, topo, P);
  result.flipped_before = result.flipped_after = count(flipped);
  result.folded_before = result.folded_after = count(folded);
  if (result.flipped_before + result.folded_before == 0) return result;

  const Adjacency faces_of = vertex_faces(source);
  // flipped_faces()' test, face by face: the orientation (the two meshes wound the same way or
  // not) is that of the positions as given.
  const Points& TV = target.mesh->vertices();
  const Triangles& TF = target.mesh->faces();
  const Scalar orientation = signed_volume6(P, F) * signed_volume6(TV, TF) < 0 ? -1 : 1;
  const Scalar min_cos = std::cos(std::clamp<Scalar>(o.sheet_angle_degrees, 0, 180) * M_PI / 180);
  const Scalar reach = o.reach_edges * target.mean_edge_length;

  // Face g is folded (folds.h) when one of its edges is a fold.
  auto is_folded = [&](Index g) -> std::uint8_t {
    for (int c = 0; c < 3; ++c) {
      const Index e = topo.face_edges(g, c);
      if (e < 0 || topo.face_count[e] != 2) continue;
      const IndexRange fs = topo.edge_faces.row(e);
      const Index h = fs[0] == g ? fs[1] : fs[0];
      if (h != g && is_fold(F, X, P, g, h)) return 1;
    }
    return 0;
  };

  std::vector<Index> ring, near;  // a vertex's faces; those and their edge neighbours
  std::vector<int> stamp(static_cast<std::size_t>(F.rows()), -1);
  int visit = 0;
  std::vector<std::uint8_t> saved_flipped, trial_folded, best_folded;
  for (int sweep = 0; sweep < o.sweeps; ++sweep) {
    // The free vertices of the bad faces, in index order.
    std::vector<std::uint8_t> seed(static_cast<std::size_t>(n), 0);
    for (Index f = 0; f < F.rows(); ++f)
      if (flipped[static_cast<std::size_t>(f)] || folded[static_cast<std::size_t>(f)])
        for (int c = 0; c < 3; ++c) seed[static_cast<std::size_t>(F(f, c))] = 1;
    ++result.sweeps;
    Index kept_here = 0;
    for (Index v = 0; v < n; ++v) {
      if (!seed[static_cast<std::size_t>(v)] || held[static_cast<std::size_t>(v)]) continue;
      // Still next to a bad face (an earlier move of this sweep may have cleared it)?
      bool bad = false;
      for (Index f : faces_of.row(v))
        bad = bad || flipped[static_cast<std::size_t>(f)] || folded[static_cast<std::size_t>(f)];
      if (!bad) continue;
      ++result.moves_tried;
      ring.assign(faces_of.row(v).begin(), faces_of.row(v).end());
      ++visit;
      near.clear();
      for (Index f : ring) {
        if (stamp[static_cast<std::size_t>(f)] != visit)
          stamp[static_cast<std::size_t>(f)] = visit, near.push_back(f);
        for (int c = 0; c < 3; ++c) {
          const Index e = topo.face_edges(f, c);
          if (e < 0) continue;
          for (Index g : topo.edge_faces.row(e))
            if (stamp[static_cast<std::size_t>(g)] != visit)
              stamp[static_cast<std::size_t>(g)] = visit, near.push_back(g);
        }
      }
      Index fb = 0, gb = 0;
      for (Index f : ring) fb += flipped[static_cast<std::size_t>(f)];
      for (Index g : near) gb += folded[static_cast<std::size_t>(g)];

      // The vertex's sheet and distance to the target.
      const Vec3 p0 = P.row(v).transpose();
      const SurfacePoint h0 = target.index->closest_point(p0);
      if (!h0.found()) continue;
      const Vec3 sheet = flipped_parts::target_normal_at(target, h0);
      if (sheet.squaredNorm() == 0) continue;
      // The uniform average of its neighbours.
      Vec3 avg = Vec3::Zero();
      Index k = 0;
      for (Index f : ring)
        for (int c = 0; c < 3; ++c)
          if (F(f, c) != v) avg += P.row(F(f, c)).transpose(), ++k;
      if (k == 0) continue;
      avg /= static_cast<Scalar>(k);

      saved_flipped.resize(ring.size());
      for (std::size_t a = 0; a < ring.size(); ++a)
        saved_flipped[a] = flipped[static_cast<std::size_t>(ring[a])];
      Index best_score = fb + gb, best_flipped = fb;
      Vec3 best = p0;
      std::vector<std::uint8_t> best_ring_flipped;
      for (const Scalar t : {Scalar(1), Scalar(0.75), Scalar(0.5), Scalar(0.25)}) {
        const Vec3 q = p0 + t * (avg - p0);
        // Back onto the target on the vertex's sheet.
        Vec3 to;
        const SurfacePoint h = target.index->closest_point(q);
        if (h.found() && flipped_parts::target_normal_at(target, h).dot(sheet) >= min_cos) {
          to = h.point;
        } else {
          const SurfacePoint a = search_along_normal(target, q, sheet, min_cos, reach);
          if (!a.found()) continue;
          to = a.point;
        }
        P.row(v) = to.transpose();
        // The fold test first (no query); the flipped test, a query per face, only while the
        // move can still win (the same choice as testing everything).
        Index fa = 0, ga = 0;
        trial_folded.resize(near.size());
        for (std::size_t a = 0; a < near.size(); ++a) ga += trial_folded[a] = is_folded(near[a]);
        if (ga >= best_score) continue;
        for (Index f : ring) {
          const Vec3 a = P.row(F(f, 0)), b = P.row(F(f, 1)), c = P.row(F(f, 2));
          const SurfacePoint hc = target.index->closest_point((a + b + c) / 3);
          const Vec3 theirs = hc.found() ? face_normal(TV, TF, hc.face) : Vec3(Vec3::Zero());
          const bool now = orientation * (b - a).cross(c - a).dot(theirs) < 0;
          flipped[static_cast<std::size_t>(f)] = now;
          fa += now;
          if (fa > fb || fa + ga >= best_score) break;
        }
        if (fa <= fb && fa + ga < best_score) {
          best_score = fa + ga;
          best_flipped = fa;
          best = to;
          best_folded = trial_folded;
          best_ring_flipped.resize(ring.size());
          for (std::size_t a = 0; a < ring.size(); ++a)
            best_ring_flipped[a] = flipped[static_cast<std::size_t>(ring[a])];
        }
      }
      if (best_score < fb + gb && best_flipped <= fb) {
        P.row(v) = best.transpose();
        for (std::size_t a = 0; a < ring.size(); ++a)
          flipped[static_cast<std::size_t>(ring[a])] = best_ring_flipped[a];
        for (std::size_t a = 0; a < near.size(); ++a)
          folded[static_cast<std::size_t>(near[a])] = best_folded[a];
        ++result.moves_kept;
        ++kept_here;
      } else {
        P.row(v) = p0.transpose();
        for (std::size_t a = 0; a < ring.size(); ++a)
          flipped[static_cast<std::size_t>(ring[a])] = saved_flipped[a];
      }
    }
    if (kept_here == 0) break;
  }
  result.flipped_after = count(flipped);
  result.folded_after = count(folded);
  return result;
}

}  // namespace lsmap
