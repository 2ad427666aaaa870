#pragma once
/// @file figures.h
/// The thesis' figures as pictures: surface mapping results (Fig. 6.2), morph
/// sequences (Fig. 6.4), approximate Voronoi diagrams (Fig. 5.3) and detail
/// transfer (Fig. 6.5). Everything in memory: images or PNG bytes, no files.

#include <string>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/render/compose.h"
#include "lsmap/render/image.h"
#include "lsmap/render/render.h"

namespace lsmap {

/// Options shared by the figures.
struct FigureOptions {
  int panel_width = 400;   ///< pixels per panel
  int panel_height = 400;  ///< pixels per panel
  View view = View::front;
  bool smooth = true;
  /// Upper end of the error / field colormap; <= 0 picks it from the data.
  Scalar range_max = 0;
  ComposeOptions layout;
};

/// Per-vertex approximation error of `mapped` to `target`: the distance of every
/// vertex of `mapped` to the closest point on `target`'s surface
/// (SurfaceIndex::closest_points, in parallel), divided by target.bbox_diagonal()
/// (DESIGN §4). Throws InputError if `target` has no faces or a zero diagonal.
Vector approximation_errors(const Mesh& mapped, const Mesh& target);

/// Thesis Fig. 6.2, one row: M1 | M2' | M1' | M2, with a legend underneath.
/// The outer columns are the inputs, shaded plainly, with the constrained
/// vertices as green dots; the middle columns are the approximations coloured
/// by their approximation error (fractions of the bounding-box diagonal, one
/// colormap range for both). M2' is seen through M1's camera and M1' through
/// M2's, so each approximation lines up with the input it approximates.
///
/// @param m1_as_m2  M1' (M1's connectivity, M2's shape)
/// @param m2_as_m1  M2' (M2's connectivity, M1's shape)
/// @param error1    per vertex of M1': distance to M2 (approximation_errors(m1_as_m2, m2))
/// @param error2    per vertex of M2': distance to M1
/// @param constrained1, constrained2  constrained vertices of M1 and M2
/// Throws UsageError when vertex counts or index ranges do not match.
Image figure_6_2(const Mesh& m1, const Mesh& m1_as_m2, const Mesh& m2, const Mesh& m2_as_m1,
                 const Vector& error1, const Vector& error2, const std::vector<Index>& constrained1,
                 const std::vector<Index>& constrained2, const FigureOptions& options = {});

/// figure_6_2() with the errors computed by approximation_errors(), encoded as
/// PNG: what `lsmap map --pictures` and `lsmap render --map` write.
/// @throws UsageError if a mapped mesh's vertex count differs from its original's or
///         a constrained vertex is out of range; InputError if a target mesh has no
///         faces or a zero bounding-box diagonal; NumericalError if libpng fails.
std::vector<unsigned char> figure_6_2_png(const Mesh& m1, const Mesh& m1_as_m2, const Mesh& m2,
                                          const Mesh& m2_as_m1,
                                          const std::vector<Index>& constrained1,
                                          const std::vector<Index>& constrained2,
                                          const FigureOptions& options = {});

/// Thesis Fig. 6.4: the frames of a morph side by side, all through one camera
/// fitted to the union of their bounding boxes, titled t = 0 ... 1 (frame k of
/// n is t = k / (n - 1)) unless `titles` gives one per frame.
/// @throws UsageError without frames or for a bad image size.
Image morph_strip(const std::vector<Mesh>& frames, const FigureOptions& options = {},
                  const std::vector<std::string>& titles = {});

/// Thesis Fig. 5.3: an approximate Voronoi diagram, each cell (face_cell[f] is
/// the cell of face f; negative: unclassified, grey) in a distinct colour and
/// the sites (vertex indices) as green dots. Throws UsageError on size mismatch.
Image voronoi_picture(const Mesh& mesh, const std::vector<Index>& face_cell,
                      const std::vector<Index>& sites, const FigureOptions& options = {});

/// One panel of transfer_picture(): a mesh with either a scalar field (one value
/// per vertex, through viridis) or colours (one RGB row per vertex).
struct FieldPanel {
  const Mesh* mesh = nullptr;
  Vector scalar;       ///< used when not empty
  ColorMatrix colors;  ///< used when `scalar` is empty
  std::string title;
};

/// Thesis Fig. 6.5: colour fields on meshes side by side (e.g. f on M1, its
/// transfer g on M2, a pointwise transfer). Scalar panels share one colormap
/// range (lo..hi of all of them, or [lo, options.range_max]) and get a legend.
/// @throws UsageError without panels, for a panel without a mesh or with a field
///         of the wrong length.
Image transfer_picture(const std::vector<FieldPanel>& panels, const FigureOptions& options = {});

/// transfer_picture() of f on M1 and g on M2, titled "f on M1" and "g on M2".
/// @throws what the panel overload throws.
Image transfer_picture(const Mesh& m1, const Vector& f, const Mesh& m2, const Vector& g,
                       const FigureOptions& options = {});

}  // namespace lsmap
