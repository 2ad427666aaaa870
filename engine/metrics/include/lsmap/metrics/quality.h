#pragma once
/// @file quality.h
/// Triangle shape quality and flipped-triangle share (DESIGN §4).

#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap {

class SurfaceIndex;  // lsmap/spatial/surface_index.h

/// Summary of triangle_quality() over the faces of a mesh.
struct TriangleQuality {
  Scalar mean = 0;         ///< mean quality over all faces (0 for a mesh without faces)
  Scalar min = 0;          ///< smallest quality (0 for a mesh without faces)
  Scalar share_below = 0;  ///< fraction of faces with quality < 0.1
  Index faces = 0;         ///< number of faces summarised
  Vector per_face;         ///< quality of every face; empty unless requested
};

/// Quality threshold under which a triangle counts as bad in TriangleQuality::share_below.
inline constexpr Scalar kBadTriangleQuality = 0.1;

/// Shape quality q = 2·r_in / r_circ of the triangle (a, b, c): 1 for an
/// equilateral triangle, 2(√2−1) for a right isosceles one, 0 for a degenerate
/// one. Computed as q = 16·A² / (P·l_a·l_b·l_c) (A area, P perimeter, l edge
/// lengths) with the area from the cross product of the two shortest edges;
/// the result is clamped to [0, 1] and is 0 (never NaN) when an edge has zero
/// length or a coordinate is not finite.
Scalar triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c);

/// Quality of every face of `mesh` (faces with a repeated vertex index count as
/// degenerate, q = 0) and its mean, minimum and share below 0.1.
/// @param per_face  also fill TriangleQuality::per_face.
/// Never throws (beyond std::bad_alloc); a mesh without faces gives the empty statistics.
TriangleQuality triangle_quality(const Mesh& mesh, bool per_face = false);

/// Share of the faces of `mapped` whose normal points more than 90° away from
/// the normal of `target` at the closest point: for each face of `mapped`, the
/// closest point on `target` to the face's centroid is looked up, and the face
/// counts as flipped when the dot product of its (unnormalised) face normal
/// with the face normal of that closest target face is negative.
///
/// Degenerate faces (zero-length normal, on either side) are counted as not
/// flipped; they stay in the denominator, which is mapped.num_faces(). Returns
/// 0 for a mapped mesh without faces.
/// @throws InputError if `target` has no faces.
/// If the two meshes are wound in opposite directions (the signs of their
/// enclosed signed volumes differ, e.g. one faces inwards), the target's
/// normals are reversed first: a global winding difference is not a fold.
Scalar flipped_share(const Mesh& mapped, const Mesh& target);

/// flipped_share() through a prebuilt index of the target (a mapper keeps one
/// per side). `target_index` must index `target`.
/// @throws InputError as flipped_share().
Scalar flipped_share(const Mesh& mapped, const Mesh& target, const SurfaceIndex& target_index);

/// flipped_share()'s queries: for every face of `mapped`, the face of `target_index`'s mesh
/// closest to the face's centroid (-1 where none is found). With `faces`, only those entries of
/// `closest` (which must then have one per face of `mapped` already) are queried again, the
/// others kept: after a change of some vertices, the faces around them are all that can differ
/// (each query depends on its centroid alone), so the answer is the full one.
/// @throws InputError if `closest` has the wrong size for an update or a face is out of range.
void centroid_closest_faces(const Mesh& mapped, const SurfaceIndex& target_index,
                            std::vector<Index>& closest, const std::vector<Index>* faces = nullptr);

/// flipped_share() from centroid_closest_faces()' answer for `mapped` (the same test and the
/// same value as flipped_share(mapped, target, index), without its queries).
/// @throws InputError as flipped_share(), or if `closest` does not have one entry per face.
Scalar flipped_share(const Mesh& mapped, const Mesh& target, const std::vector<Index>& closest);

}  // namespace lsmap
