#pragma once
/// @file mapped_metrics.h
/// The metrics of a mapping side's M', measured through the sides' own
/// spatial indices (no BVH is built here).

#include <vector>

#include "lsmap/pairing/mapping_side.h"
#include "lsmap/pipeline/map_result.h"

namespace lsmap {

/// The dense map of side `s`: per vertex of its mesh, the closest point on the
/// other side's mesh to its position in M' (dense_map() through the other
/// side's `surface` index).
/// @throws InputError if the other mesh has no faces.
std::vector<MeshPoint> side_dense_map(const MappingSides& sides, Side s);

/// Approximation error, triangle quality, flipped share, coverage, area
/// distortion and round trip of side `s`'s M' (sides[s].mapped with
/// sides[s].mesh's faces) against the other side's mesh, through the other
/// side's `surface` index. `dense` is side_dense_map(sides, s) (the round
/// trip goes through it and the other side's M'). Coverage, area distortion
/// and round trip stay 0 where an area they divide by is zero. `flipped`, when given, is
/// M''s flipped share as flipped_share() through the same index already gave it (the
/// registration's measure), taken instead of querying the face centroids again.
/// @throws InputError if the other mesh has no faces or a zero bounding box.
MappedMetrics mapped_metrics(const MappingSides& sides, Side s, const std::vector<MeshPoint>& dense,
                             const Scalar* flipped = nullptr);

}  // namespace lsmap
