#pragma once
/// @file map_warnings.h
/// Warnings about a finished mapping that is probably not what the user wanted
/// (issue 14): printed on stderr and listed in report.json `warnings`.

#include <string>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/pipeline/surface_mapper.h"

namespace lsmap::cli {

/// M1' (or M2') whose bounding-box diagonal is below this fraction of its
/// target's has collapsed.
inline constexpr double collapse_fraction = 0.01;

/// One sentence per collapsed side of `r`: M1' or M2' whose bounding-box
/// diagonal is below collapse_fraction of M2's, resp. M1's. Empty when all is
/// well. (Folds and coverage are the engine's quality_warnings(), map_result.h.)
std::vector<std::string> map_result_warnings(const Mesh& m1, const Mesh& m2, const MapResult& r);

}  // namespace lsmap::cli
