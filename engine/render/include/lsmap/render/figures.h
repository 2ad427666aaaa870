#pragma once
/// @file figures.h
/// The thesis' figures as pictures: surface mapping results (Fig. 6.2), morph
/// sequences (Fig. 6.4), approximate Voronoi diagrams (Fig. 5.3) and detail
/// transfer (Fig. 6.5). Everything in memory: images or PNG bytes, no files.

#include <Eigen/Geometry>
#include <optional>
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
  /// The view, in the figure's PCA frame (pca_frame()): `front` faces the
  /// shape's broadest side with `up` up.
  View view = View::front;
  UpAxis up = UpAxis::automatic;
  bool smooth = true;
  /// Panels as tall as their content needs (at most panel_height, at least a
  /// third of it) instead of always panel_height.
  bool trim_height = true;
  /// Upper end of the error / field colour scale; <= 0 picks it from the data
  /// (clip_percentile).
  Scalar range_max = 0;
  /// Without range_max, the scale ends at this percentile of the values (100:
  /// their maximum); larger values get the top colour and the legend's arrow.
  Scalar clip_percentile = 95;
  bool log_scale = false;  ///< a logarithmic colour scale
  ComposeOptions layout;   ///< layout and font (the font is required: there are titles)
  /// figure_6_2: the M1 -> M2 alignment (the landmarks' similarity). M1 and M2'
  /// are drawn moved by it, so that all four panels share M2's frame and one
  /// camera. Empty: drawn where they are.
  std::optional<Eigen::Affine3d> m1_to_m2;
};

/// The constraints figure_6_2() marks on the inputs: the user's landmarks
/// (large, numbered 1, 2, ... in this order) and the pairs the enrichment added
/// (small, in another colour). Vertex indices of M1 and of M2.
struct FigureConstraints {
  std::vector<Index> landmarks1, landmarks2;
  std::vector<Index> enrichment1, enrichment2;
};

/// The colour scale figure_6_2() and transfer_picture() use for `values`:
/// [0 (or the data's minimum when it is negative), range_max] when range_max > 0,
/// otherwise up to the clip_percentile-th percentile; log or linear per options.
ColorScale figure_scale(const std::vector<Scalar>& values, const FigureOptions& options);

/// Per-vertex approximation error of `mapped` to `target`: the distance of every
/// vertex of `mapped` to the closest point on `target`'s surface
/// (SurfaceIndex::closest_points, in parallel), divided by target.bbox_diagonal()
/// (DESIGN §4). Throws InputError if `target` has no faces or a zero diagonal.
Vector approximation_errors(const Mesh& mapped, const Mesh& target);

/// Thesis Fig. 6.2, one row: M1 | M2' | M1' | M2, with a legend underneath.
/// The outer columns are the inputs, shaded plainly, with the landmarks
/// numbered and the enrichment constraints as small dots; the middle columns
/// are the approximations coloured by their approximation error (fractions of
/// the bounding-box diagonal, one scale for both, see figure_scale()). One
/// camera for all four, from the PCA frame of M2 (with M1 and M2' moved by
/// options.m1_to_m2).
///
/// @param m1_as_m2  M1' (M1's connectivity, M2's shape)
/// @param m2_as_m1  M2' (M2's connectivity, M1's shape)
/// @param error1    per vertex of M1': distance to M2 (approximation_errors(m1_as_m2, m2))
/// @param error2    per vertex of M2': distance to M1
/// @param constraints  landmarks and enrichment constraints to mark
/// Throws UsageError when vertex counts or index ranges do not match, or
/// options.layout has no font.
Image figure_6_2(const Mesh& m1, const Mesh& m1_as_m2, const Mesh& m2, const Mesh& m2_as_m1,
                 const Vector& error1, const Vector& error2, const FigureConstraints& constraints,
                 const FigureOptions& options);

/// figure_6_2() with the errors computed by approximation_errors(), encoded as
/// PNG: what `lsmap map --pictures` and `lsmap render --map` write.
/// @throws UsageError if a mapped mesh's vertex count differs from its original's or
///         a constrained vertex is out of range; InputError if a target mesh has no
///         faces or a zero bounding-box diagonal; NumericalError if libpng fails.
std::vector<unsigned char> figure_6_2_png(const Mesh& m1, const Mesh& m1_as_m2, const Mesh& m2,
                                          const Mesh& m2_as_m1,
                                          const FigureConstraints& constraints,
                                          const FigureOptions& options);

/// Thesis Fig. 6.4: the frames of a morph side by side, all through one camera
/// fitted to all of them in the PCA frame of the last frame, titled t = 0 ... 1
/// (frame k of n is t = k / (n - 1)) unless `titles` gives one per frame.
/// @throws UsageError without frames or for a bad image size.
Image morph_strip(const std::vector<Mesh>& frames, const FigureOptions& options,
                  const std::vector<std::string>& titles = {});

/// Thesis Fig. 5.3: an approximate Voronoi diagram, each cell (face_cell[f] is
/// the cell of face f; negative: unclassified, grey) in a distinct colour and
/// the sites (vertex indices) as green dots. Throws UsageError on size mismatch.
Image voronoi_picture(const Mesh& mesh, const std::vector<Index>& face_cell,
                      const std::vector<Index>& sites, const FigureOptions& options);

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
Image transfer_picture(const std::vector<FieldPanel>& panels, const FigureOptions& options);

/// transfer_picture() of f on M1 and g on M2, titled "f on M1" and "g on M2".
/// @throws what the panel overload throws.
Image transfer_picture(const Mesh& m1, const Vector& f, const Mesh& m2, const Vector& g,
                       const FigureOptions& options);

}  // namespace lsmap
