#pragma once
/// @file render.h
/// Ray-cast pictures of a triangle mesh: one primary ray per pixel (Embree,
/// through lsmap::spatial), Lambert shading with a headlight and ambient term,
/// colours from a uniform colour, per-vertex or per-face colours or a scalar
/// field through the viridis colormap, and depth-tested dots. Rows are
/// rendered in parallel (TBB); the output is deterministic: the same input
/// gives the same pixels, whatever the thread count.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/render/camera.h"
#include "lsmap/render/colormap.h"
#include "lsmap/render/font.h"
#include "lsmap/render/image.h"

namespace lsmap {

/// Row-major colours, one row (r, g, b in [0, 1]) per vertex or face.
using ColorMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Where the surface colour comes from.
enum class ColorSource {
  uniform,        ///< RenderStyle::base_color everywhere
  vertex_colors,  ///< RenderStyle::colors, one row per vertex, interpolated barycentrically
  face_colors,    ///< RenderStyle::colors, one row per face
  scalar,         ///< RenderStyle::scalar, one value per vertex, interpolated, then viridis
};

/// Points drawn as filled discs with a darker rim (e.g. constrained vertices).
/// A dot appears only where it is not hidden by the surface; its label (if
/// any) is written beside it, above and to the right, with a light halo.
struct DotSet {
  std::vector<Vec3> points;  ///< world positions
  Color color{0.10, 0.80, 0.20};
  /// Disc radius in pixels; 0 picks max(2.5, min(width, height) / 130).
  Scalar radius = 0;
  /// One label per point, or none (empty vector). Needs RenderStyle::font.
  std::vector<std::string> labels;
};

/// How a picture is drawn.
struct RenderStyle {
  int width = 800;   ///< image width in pixels
  int height = 800;  ///< image height in pixels
  /// View direction used to fit a camera to the mesh when `camera` is empty.
  View view = View::front;
  /// A given camera (e.g. shared by M1 and M2'); its width/height override the above.
  std::optional<Camera> camera;

  Rgb background{255, 255, 255};
  /// Interpolated vertex normals (true) or the triangles' own normals (false).
  bool smooth = true;
  /// Share of ambient light; the rest is Lambert from a headlight at the camera.
  Scalar ambient = 0.25;

  ColorSource color_source = ColorSource::uniform;
  Color base_color{0.78, 0.76, 0.72};
  ColorMatrix colors;  ///< vertex_colors / face_colors
  Vector scalar;       ///< ColorSource::scalar: one value per vertex (NaN: grey)
  /// How `scalar` maps to colours; empty: linear over its finite extent.
  std::optional<ColorScale> scale;

  /// Dot sets, drawn in order (later sets over earlier ones).
  std::vector<DotSet> dots;
  /// Font of dot labels (needed only when a DotSet has labels).
  std::shared_ptr<const Font> font;
  int label_px = 14;  ///< pixel size of dot labels
};

/// The colour scale render_mesh() uses for `style`: style.scale, or linear over
/// the finite extent of the scalar field ([0, 1] when there is none).
ColorScale scalar_scale(const RenderStyle& style);

/// The camera render_mesh() uses: style.camera, or fit_camera(mesh, style.view, ...).
Camera camera_for(const Mesh& mesh, const RenderStyle& style);

/// Renders `mesh` as described by `style`. Both sides of every triangle are
/// lit (open meshes and holes look right). Throws UsageError if colours or the
/// scalar field have the wrong number of rows for the chosen ColorSource, a
/// DotSet has labels but not one per point or there is no font for them, or
/// the image size is not positive.
Image render_mesh(const Mesh& mesh, const RenderStyle& style);

}  // namespace lsmap
