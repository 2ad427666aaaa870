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
/// More flipped faces than this share of M1' (or M2') is a warning.
inline constexpr double flipped_warning_share = 0.05;

/// One sentence per problem of `r`: M1' or M2' collapsed (bounding-box diagonal
/// below collapse_fraction of M2's, resp. M1's), or more than
/// flipped_warning_share of its faces flipped (needs r's metrics; `metrics`
/// false skips that check). Empty when all is well.
std::vector<std::string> map_result_warnings(const Mesh& m1, const Mesh& m2, const MapResult& r,
                                             bool metrics);

}  // namespace lsmap::cli
