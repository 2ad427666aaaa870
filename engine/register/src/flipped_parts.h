#pragma once
// Private helpers of the passes over flipped and folded faces: the surface relaxation
// (relax.cpp) and the local re-embedding (reembed.cpp) find parts the same way and judge each
// moved part by the same guard, only how a part is moved differs; the vertex polish (polish.cpp)
// shares the held vertices and the target's normal.

#include <cstdint>
#include <vector>

#include "lsmap/core/types.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/register/correspondences.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap::flipped_parts {

/// The unit target normal interpolated (target.normals, barycentric) at a point on the target;
/// zero where it vanishes. A moved vertex's "sheet".
Vec3 target_normal_at(const TargetSurface& target, const SurfacePoint& h);

/// Count of the nonzero flags.
Index count(const std::vector<std::uint8_t>& flags);

/// The vertices a pass never moves: the locked ones (`locked` empty: none) and the source's
/// boundary (a free rim would shrink onto its neighbours).
std::vector<std::uint8_t> held_vertices(Index num_vertices, const std::vector<std::uint8_t>& locked,
                                        const EdgeTopology& topology);

/// One round's parts: the vertices of the faces flagged flipped or folded, grown by `rings`
/// rings through W's nonzeros, split into connected parts without the held vertices
/// (connected_parts(), parts over `max_size` vertices left out). Empty: nothing to do.
std::vector<std::vector<Index>> bad_face_parts(const Triangles& faces, const SparseMatrix& W,
                                               const std::vector<std::uint8_t>& flipped,
                                               const std::vector<std::uint8_t>& folded,
                                               const std::vector<std::uint8_t>& held, int rings,
                                               Scalar max_size);

/// What the guard accepts of a moved part.
struct GuardRule {
  Scalar distance_tolerance = 0;  ///< mean distance to the target may grow by this share...
  Scalar distance_floor = 0;      ///< ... plus this (absolute)
  bool folds_may_grow = false;    ///< folded faces may grow (flipped + folded must still drop)
};

/// The guard of a round, part by part (the parts are separated by held vertices, so a face
/// touches at most one part). The vertices of the parts, in order (their concatenation), index
/// `distance_before` and `hits_after` (the closest points after the moves). The faces of a part
/// are those around its vertices; `flipped` and `folded` are their flags before the moves,
/// flipped_now and folded_now after. A tried part is kept when its flipped faces do not grow,
/// its flipped + folded faces drop, its folded ones do not grow (unless the rule lets them) and
/// its mean distance to the target stays within the rule; a kept part's faces take their
/// flipped flags from flipped_now, a part that is not kept goes back to `start`.
/// @param tried  one entry per part (empty: all were tried); an untried part is skipped.
/// @param vertices_moved  incremented by the kept parts' vertex counts.
/// @returns the number of parts kept.
Index guard_parts(const std::vector<std::vector<Index>>& parts,
                  const std::vector<std::uint8_t>& tried,
                  const std::vector<Scalar>& distance_before,
                  const std::vector<SurfacePoint>& hits_after, const Adjacency& faces_of,
                  const std::vector<std::uint8_t>& folded,
                  const std::vector<std::uint8_t>& flipped_now,
                  const std::vector<std::uint8_t>& folded_now, const GuardRule& rule,
                  const Points& start, Points& positions, std::vector<std::uint8_t>& flipped,
                  Index& vertices_moved);

}  // namespace lsmap::flipped_parts
