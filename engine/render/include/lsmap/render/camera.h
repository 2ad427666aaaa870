#pragma once
/// @file camera.h
/// An orthographic camera fitted to a mesh's bounding box.
///
/// The projection is orthographic (parallel rays along the view direction):
/// pictures of M1 and M2' rendered with the same camera line up exactly, the
/// scale does not depend on depth, and fitting to a bounding box is exact.

#include <string>

#include "lsmap/core/types.h"
#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// Fixed view directions. The world's +y is "up" in every view except `top`.
enum class View {
  front,          ///< looking along -z (the camera sits on the +z side)
  side,           ///< looking along -x (the camera sits on the +x side)
  top,            ///< looking along -y, +z towards the bottom of the image
  three_quarter,  ///< from the +x +y +z octant: 35 degrees azimuth, 25 degrees elevation
};

/// Parses "front", "side", "top", "three-quarter" (also "three_quarter").
/// Throws UsageError for anything else.
View parse_view(const std::string& name);
/// The name parse_view() accepts for `view` ("three-quarter" for three_quarter).
std::string to_string(View view);

/// A ray: origin + t * direction, direction of unit length.
struct Ray {
  Vec3 origin = Vec3::Zero();
  Vec3 direction = Vec3::UnitZ();
};

/// An orthographic camera producing width x height pixel images.
///
/// Image coordinates are continuous: pixel (i, j) covers [i, i+1) x [j, j+1),
/// x grows to the right, y grows downwards; the primary ray of pixel (i, j)
/// passes through its centre (i + 0.5, j + 0.5).
struct Camera {
  Vec3 center = Vec3::Zero();     ///< the world point seen at the image centre
  Vec3 forward = -Vec3::UnitZ();  ///< view direction (unit)
  Vec3 right = Vec3::UnitX();     ///< image +x direction (unit, orthogonal to forward)
  Vec3 up = Vec3::UnitY();        ///< image -y direction (unit, orthogonal to both)
  Scalar half_width = 1;          ///< half the visible width, world units
  Scalar half_height = 1;         ///< half the visible height, world units
  Scalar distance = 1;            ///< distance from `center` back to the plane rays start on
  int width = 512, height = 512;  ///< image size in pixels

  /// The primary ray through image point (x, y) (continuous coordinates).
  Ray ray(Scalar x, Scalar y) const;
  /// Image coordinates (x, y) of world point p and, as z, its depth: the ray
  /// parameter t at which the ray through (x, y) reaches p.
  Vec3 project(const Vec3& p) const;
  /// World length of one pixel.
  Scalar pixel_size() const { return 2 * half_height / height; }
};

/// A camera looking from `view` at the box [lo, hi], centred on the box centre
/// and zoomed so that all eight box corners project inside the image with a
/// margin of `margin` (a fraction of the image half-size) on the tighter side.
/// A degenerate (empty or zero-size) box gets a unit view.
/// @throws UsageError for an image size below 1 pixel.
Camera fit_camera(const Vec3& lo, const Vec3& hi, View view, int width, int height,
                  Scalar margin = 0.06);

/// fit_camera() on the mesh's bounding box.
/// @throws UsageError for an image size below 1 pixel; what fit_camera() above throws.
Camera fit_camera(const Mesh& mesh, View view, int width, int height, Scalar margin = 0.06);

}  // namespace lsmap
