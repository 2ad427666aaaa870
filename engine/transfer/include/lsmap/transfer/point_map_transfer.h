#pragma once
/// @file point_map_transfer.h
/// Transfer through a dense map that is already known (beyond the thesis):
/// the map's `m1_to_m2` / `m2_to_m1` (MapResult, or a map folder's
/// m1_to_m2.csv / m2_to_m1.csv) give each vertex of one mesh a point on the
/// other. Carrying f from M1 to M2 reads it at M2's points on M1 (m2_to_m1):
/// g(v) = sum of the weights of v's point times f at its face's corners. No
/// closest-point query is repeated, so the transfer is exactly the map that
/// `lsmap map` computed and evaluated. (PointwiseTransfer instead projects
/// M2's vertices onto M1'.)

#include <vector>

#include "lsmap/core/types.h"
#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"

namespace lsmap {

/// f (one row per vertex of `source`, any columns) read at `points` (points on
/// `source`, one per target vertex): points.size() x f.cols().
/// @throws UsageError if f.rows() is not source.num_vertices().
/// @throws InputError naming the source mesh and the point if a point's
///         vertex or face is out of range on `source`.
Matrix transfer_through_points(const Mesh& source, const std::vector<MeshPoint>& points,
                               const Matrix& f);

}  // namespace lsmap
