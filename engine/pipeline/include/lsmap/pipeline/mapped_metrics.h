#pragma once
/// @file mapped_metrics.h
/// The metrics of a mapping side's M', measured through the sides' own
/// spatial indices (no BVH is built here).

#include "lsmap/pairing/mapping_side.h"
#include "lsmap/pipeline/map_result.h"

namespace lsmap {

/// Approximation error, triangle quality and flipped share of side `s`'s M'
/// (sides[s].mapped with sides[s].mesh's faces) against the other side's
/// mesh, through the other side's `surface` index.
/// @throws InputError if the other mesh has no faces or a zero bounding box.
MappedMetrics mapped_metrics(const MappingSides& sides, Side s);

}  // namespace lsmap
