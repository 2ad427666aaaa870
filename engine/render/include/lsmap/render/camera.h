#pragma once
/// @file camera.h
/// An orthographic camera fitted to a mesh's bounding box.
///
/// The projection is orthographic (parallel rays along the view direction):
/// pictures of M1 and M2' rendered with the same camera line up exactly, the
/// scale does not depend on depth, and fitting to a bounding box is exact.

#include <string>
#include <vector>

#include "lsmap/core/types.h"
#include "lsmap/mesh/mesh.h"

namespace lsmap {

/// Fixed view directions, given in a Frame (the world's axes unless a frame is
/// passed): the frame's +Y is "up" in every view except `top`.
enum class View {
  front,          ///< looking along -Z (the camera sits on the +Z side)
  side,           ///< looking along -X (the camera sits on the +X side)
  top,            ///< looking along -Y, +Z towards the bottom of the image
  three_quarter,  ///< from the +X +Y +Z octant: 35 degrees azimuth, 25 degrees elevation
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

/// A right-handed orthonormal frame the views are given in: X to the right of
/// the front view, Y up, Z towards the front view's camera.
struct Frame {
  Vec3 origin = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns X, Y, Z (world coordinates)
};

/// Which world direction is up in a figure.
enum class UpAxis { automatic, x, y, z, minus_x, minus_y, minus_z };

/// Parses "auto", "x", "y", "z", "-x", "-y", "-z" (also "+x" ...).
/// Throws UsageError for anything else.
UpAxis parse_up_axis(const std::string& name);

/// A figure frame from the principal axes (PCA, vertex-weighted covariance) of
/// `points` (one row each): origin at their centroid, Y = the chosen world up
/// axis, Z = the direction of least spread orthogonal to Y (so that `front`
/// looks at the broadest side), X = Y x Z. UpAxis::automatic takes meshes to
/// be y-up or z-up: +y when the direction of least spread is closest to z, +z
/// when it is closest to y, and when it is closest to x, whichever of +y, +z
/// the points spread less along (an animal's height is less than its length;
/// CGAL's cow is y-up, TOSCA's and the thesis' horse z-up). Z's sign puts the camera on the
/// positive side of its largest world component. Fewer than 3 points or a degenerate spread give
/// the world axes (with the chosen up).
Frame pca_frame(const Points& points, UpAxis up = UpAxis::automatic);

/// A camera looking from `view` (in `frame`) at every row of every matrix of
/// `point_sets`, zoomed so that all of them project inside the image with a
/// margin of `margin` (a fraction of the image half-size) on the tighter side
/// and centred on their extent. No points give a unit view at the frame origin.
/// Throws UsageError for a non-positive image size.
Camera fit_camera(const std::vector<const Points*>& point_sets, View view, const Frame& frame,
                  int width, int height, Scalar margin = 0.06);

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
