#include "flipped_parts.h"

#include "lsmap/register/folds.h"

namespace lsmap::flipped_parts {

Vec3 target_normal_at(const TargetSurface& target, const SurfacePoint& h) {
  const Triangles& TF = target.mesh->faces();
  Vec3 nt = Vec3::Zero();
  for (int c = 0; c < 3; ++c) nt += h.weights[c] * target.normals.row(TF(h.face, c)).transpose();
  const Scalar len = nt.norm();
  return len > 0 ? Vec3(nt / len) : Vec3(Vec3::Zero());
}

Index count(const std::vector<std::uint8_t>& flags) {
  Index c = 0;
  for (std::uint8_t x : flags) c += x != 0;
  return c;
}

std::vector<std::uint8_t> held_vertices(Index num_vertices, const std::vector<std::uint8_t>& locked,
                                        const EdgeTopology& topology) {
  std::vector<std::uint8_t> held(static_cast<std::size_t>(num_vertices), 0);
  for (Index i = 0; i < num_vertices; ++i)
    held[static_cast<std::size_t>(i)] = !locked.empty() && locked[static_cast<std::size_t>(i)];
  for (Index e = 0; e < topology.num_edges(); ++e)
    if (topology.face_count[e] != 2)
      for (int c = 0; c < 2; ++c) held[static_cast<std::size_t>(topology.endpoints(e, c))] = 1;
  return held;
}

std::vector<std::vector<Index>> bad_face_parts(const Triangles& faces, const SparseMatrix& W,
                                               const std::vector<std::uint8_t>& flipped,
                                               const std::vector<std::uint8_t>& folded,
                                               const std::vector<std::uint8_t>& held, int rings,
                                               Scalar max_size) {
  std::vector<std::uint8_t> in(static_cast<std::size_t>(W.rows()), 0);
  std::vector<Index> seeds;
  for (Index f = 0; f < faces.rows(); ++f) {
    if (!flipped[static_cast<std::size_t>(f)] && !folded[static_cast<std::size_t>(f)]) continue;
    for (int c = 0; c < 3; ++c) {
      const Index v = faces(f, c);
      if (!in[static_cast<std::size_t>(v)]) in[static_cast<std::size_t>(v)] = 1, seeds.push_back(v);
    }
  }
  if (seeds.empty()) return {};
  grow_by_rings(W, seeds, rings, in);
  return connected_parts(W, seeds, in, held, max_size);
}

Index guard_parts(const std::vector<std::vector<Index>>& parts,
                  const std::vector<std::uint8_t>& tried,
                  const std::vector<Scalar>& distance_before,
                  const std::vector<SurfacePoint>& hits_after, const Adjacency& faces_of,
                  const std::vector<std::uint8_t>& folded,
                  const std::vector<std::uint8_t>& flipped_now,
                  const std::vector<std::uint8_t>& folded_now, const GuardRule& rule,
                  const Points& start, Points& positions, std::vector<std::uint8_t>& flipped,
                  Index& vertices_moved) {
  // Each face is counted once per part (a face touches up to three of its vertices).
  std::vector<std::size_t> seen(flipped.size(), 0);
  std::size_t visit = 0;
  std::size_t base = 0;
  Index kept = 0;
  for (std::size_t pi = 0; pi < parts.size(); ++pi) {
    const std::vector<Index>& part = parts[pi];
    const std::size_t first = base;
    base += part.size();
    if (!tried.empty() && !tried[pi]) continue;
    ++visit;
    Index fb = 0, fa = 0, gb = 0, ga = 0;
    Scalar db = 0, da = 0;
    for (std::size_t k = 0; k < part.size(); ++k) {
      db += distance_before[first + k];
      const SurfacePoint& h = hits_after[first + k];
      da += h.found() ? h.distance : 0;
      for (Index f : faces_of.row(part[k])) {
        const std::size_t sf = static_cast<std::size_t>(f);
        if (seen[sf] == visit) continue;
        seen[sf] = visit;
        fb += flipped[sf], gb += folded[sf], fa += flipped_now[sf], ga += folded_now[sf];
      }
    }
    const Scalar size = static_cast<Scalar>(part.size());
    const bool keep =
        fa <= fb && fa + ga < fb + gb && (rule.folds_may_grow || ga <= gb) &&
        da / size <= (1 + rule.distance_tolerance) * (db / size) + rule.distance_floor;
    if (keep) {
      ++kept;
      vertices_moved += static_cast<Index>(part.size());
      for (Index v : part)
        for (Index f : faces_of.row(v))
          flipped[static_cast<std::size_t>(f)] = flipped_now[static_cast<std::size_t>(f)];
    } else {
      for (Index v : part) positions.row(v) = start.row(v);
    }
  }
  return kept;
}

}  // namespace lsmap::flipped_parts
