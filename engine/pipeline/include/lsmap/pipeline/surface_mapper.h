#pragma once
/// @file surface_mapper.h
/// The inter-surface mapping of thesis §5.3: the stateful mapper (one
/// iteration at a time, as the thesis GUI's "Bake mapping") and the one-call
/// map_surfaces(). In-memory only: no file I/O here.

#include <memory>

#include "lsmap/pipeline/map_options.h"
#include "lsmap/pipeline/map_result.h"

namespace lsmap {

/// Maps M1 onto M2 and M2 onto M1 from landmark pairs, refining with
/// enrichment iterations. Both meshes must outlive the mapper.
///
/// Construction builds both least-squares systems with the landmark
/// constraints (M1 at each pair's src, targeted at the dst position on M2, and
/// vice versa), factorizes them and solves M1', M2'. Vertices that no face
/// references are pinned to their own positions. Landmarks must already be
/// validated (see lsmap/landmarks/validate.h): every component of each mesh
/// needs one, or else is listed in `pin_components` to be kept in place.
class SurfaceMapper {
 public:
  SurfaceMapper(const Mesh& m1, const Mesh& m2, const Landmarks& landmarks,
                const MapOptions& options = {},
                const std::array<std::vector<Index>, 2>& pin_vertices = {});
  ~SurfaceMapper();

  /// One iteration: Voronoi enrichment on both meshes, symmetric sorting of
  /// the candidates into both systems, re-solve of M1' and M2'.
  void iterate();

  /// The registration stage (issue 12): moves M1' onto M2 and M2' onto M1
  /// with register_surface(), the landmarks (and pinned vertices) hard, the
  /// two sides in parallel in fast mode, whatever options.register_mode says
  /// (map_surfaces() calls it only for arap). Call it after the last
  /// iterate(): a further iterate() re-solves M1', M2' from the least-squares
  /// systems, which the registration leaves unchanged.
  /// @throws ResourceError / NumericalError from register_surface().
  void register_sides();

  /// Iterations done so far.
  int iterations() const;
  /// Landmarks plus the pairs enrichment added so far.
  std::size_t pair_count() const;
  /// The current result (positions, correspondences, statistics). Metrics are
  /// computed on request here (they need closest-point queries on both meshes).
  MapResult result(bool with_metrics) const;
  /// The current M1' / M2' positions (in M2's / M1's units; the mapper
  /// computes in unit frames, lsmap/pipeline/normalization.h).
  /// @throws InputError if a coordinate overflows in those units.
  Points m1_as_m2() const;
  Points m2_as_m1() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-call mapping: construct a SurfaceMapper, run up to options.iterations
/// iterations, stopping after one that adds no pair (the next would add none
/// either), then the registration stage if the resolved register_mode is arap,
/// and return the result (with metrics if options.compute_metrics).
MapResult map_surfaces(const Mesh& m1, const Mesh& m2, const Landmarks& landmarks,
                       const MapOptions& options = {},
                       const std::array<std::vector<Index>, 2>& pin_vertices = {});

/// Linear morph frame between positions a and b (Fig. 6.4): (1 − t) a + t b.
Points morph_frame(const Points& a, const Points& b, Scalar t);

}  // namespace lsmap
