#include "lsmap/metrics/quality.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lsmap/core/error.h"
#include "lsmap/mesh/volume.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

namespace {

// Relative tolerance of a zero-area face, as in lsmap::degenerate_faces().
constexpr Scalar kZeroArea = 1e-12;

// The face's unnormalised normal, or zero when the face is degenerate:
// |(b-a) x (c-a)| <= kZeroArea * (longest edge)^2.
Vec3 face_normal(const Points& v, const Triangles& f, Index face) {
  const Vec3 a = v.row(f(face, 0)).transpose();
  const Vec3 b = v.row(f(face, 1)).transpose();
  const Vec3 c = v.row(f(face, 2)).transpose();
  const Vec3 n = (b - a).cross(c - a);
  const Scalar longest_sq =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  if (!(n.norm() > kZeroArea * longest_sq)) {
    return Vec3::Zero();
  }
  return n;
}

}  // namespace

Scalar triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  // Edge vectors opposite each corner, and their lengths.
  const Vec3 e[3] = {c - b, a - c, b - a};
  const Scalar l[3] = {e[0].norm(), e[1].norm(), e[2].norm()};
  const Scalar product = l[0] * l[1] * l[2];
  const Scalar perimeter = l[0] + l[1] + l[2];
  if (!(product > 0) || !std::isfinite(product) || !std::isfinite(perimeter)) {
    return 0;
  }
  // Twice the area from the two shortest edges (the most accurate pair for slivers).
  const int longest = static_cast<int>(std::max_element(l, l + 3) - l);
  const Scalar twice_area = e[(longest + 1) % 3].cross(e[(longest + 2) % 3]).norm();
  // q = 2 r_in / r_circ with r_in = 2A / P and r_circ = l0 l1 l2 / (4A): q = 16 A² / (P l0 l1 l2).
  const Scalar q = 4 * twice_area * twice_area / (perimeter * product);
  if (!std::isfinite(q)) {
    return 0;
  }
  return std::clamp(q, Scalar(0), Scalar(1));
}

TriangleQuality triangle_quality(const Mesh& mesh, bool per_face) {
  TriangleQuality result;
  const Index n = mesh.num_faces();
  result.faces = n;
  if (per_face) {
    result.per_face.resize(n);
  }
  if (n == 0) {
    return result;
  }
  const Points& v = mesh.vertices();
  const Triangles& f = mesh.faces();
  Scalar sum = 0, min = 1;
  Index bad = 0;
  for (Index i = 0; i < n; ++i) {
    const bool repeated = f(i, 0) == f(i, 1) || f(i, 1) == f(i, 2) || f(i, 2) == f(i, 0);
    const Scalar q = repeated
                         ? Scalar(0)
                         : triangle_quality(v.row(f(i, 0)).transpose(), v.row(f(i, 1)).transpose(),
                                            v.row(f(i, 2)).transpose());
    if (per_face) {
      result.per_face[i] = q;
    }
    sum += q;
    min = std::min(min, q);
    if (q < kBadTriangleQuality) {
      ++bad;
    }
  }
  result.mean = sum / n;
  result.min = min;
  result.share_below = static_cast<Scalar>(bad) / n;
  return result;
}

Scalar flipped_share(const Mesh& mapped, const Mesh& target) {
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "flipped share: the target mesh has no faces");
  }
  return flipped_share(mapped, target, SurfaceIndex(target));
}

Scalar flipped_share(const Mesh& mapped, const Mesh& target, const SurfaceIndex& index) {
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "flipped share: the target mesh has no faces");
  }
  if (mapped.num_faces() == 0) {
    return 0;
  }
  std::vector<Index> closest;
  centroid_closest_faces(mapped, index, closest);
  return flipped_share(mapped, target, closest);
}

void centroid_closest_faces(const Mesh& mapped, const SurfaceIndex& index,
                            std::vector<Index>& closest, const std::vector<Index>* faces) {
  const Index n = mapped.num_faces();
  const Points& v = mapped.vertices();
  const Triangles& f = mapped.faces();
  if (faces != nullptr && static_cast<Index>(closest.size()) != n) {
    throw_input_error(mapped.source(), "",
                      "centroid_closest_faces: an update needs one closest face per face (" +
                          std::to_string(n) + ")");
  }
  const Index m = faces != nullptr ? static_cast<Index>(faces->size()) : n;
  auto face_at = [&](Index k) {
    const Index i = faces != nullptr ? (*faces)[static_cast<std::size_t>(k)] : k;
    if (i < 0 || i >= n) {
      throw_input_error(mapped.source(), "",
                        "centroid_closest_faces: face " + std::to_string(i) + " out of range");
    }
    return i;
  };
  Points centroids(m, 3);
  for (Index k = 0; k < m; ++k) {
    const Index i = face_at(k);
    centroids.row(k) = (v.row(f(i, 0)) + v.row(f(i, 1)) + v.row(f(i, 2))) / 3;
  }
  const std::vector<SurfacePoint> hits = index.closest_points(centroids);
  if (faces == nullptr) closest.assign(static_cast<std::size_t>(n), -1);
  for (Index k = 0; k < m; ++k)
    closest[static_cast<std::size_t>(face_at(k))] = hits[static_cast<std::size_t>(k)].face;
}

Scalar flipped_share(const Mesh& mapped, const Mesh& target, const std::vector<Index>& closest) {
  if (target.num_faces() == 0) {
    throw_input_error(target.source(), "", "flipped share: the target mesh has no faces");
  }
  const Index n = mapped.num_faces();
  if (n == 0) {
    return 0;
  }
  if (static_cast<Index>(closest.size()) != n) {
    throw_input_error(mapped.source(), "",
                      "flipped share: expected one closest face per face (" + std::to_string(n) +
                          "), got " + std::to_string(closest.size()));
  }
  const Points& v = mapped.vertices();
  const Triangles& f = mapped.faces();
  // Meshes wound in opposite directions (one facing inwards) are compared with
  // the target's normals reversed, so a global winding difference is not
  // counted as flips; only folds are.
  const bool opposite = signed_volume6(mapped.vertices(), mapped.faces()) *
                            signed_volume6(target.vertices(), target.faces()) <
                        0;
  const Scalar orientation = opposite ? -1 : 1;
  Index flipped = 0;
  for (Index i = 0; i < n; ++i) {
    const Index face = closest[static_cast<std::size_t>(i)];
    if (face < 0) {
      continue;
    }
    const Vec3 mine = face_normal(v, f, i);
    const Vec3 theirs = face_normal(target.vertices(), target.faces(), face);
    // A degenerate face on either side has a zero normal, so a zero dot product: not flipped.
    if (orientation * mine.dot(theirs) < 0) {
      ++flipped;
    }
  }
  return static_cast<Scalar>(flipped) / n;
}

}  // namespace lsmap
