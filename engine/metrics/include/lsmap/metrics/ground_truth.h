#pragma once
/// @file ground_truth.h
/// Ground-truth correspondences and the ground-truth map error of DESIGN §4.
///
/// For each vertex v of M1 that has a ground-truth image g(v) on M2, the map
/// M1 → M2 induced by M1' is φ(v) = the closest point on M2 to v's position in
/// M1'. The error of v is the geodesic distance on M2 between φ(v) and g(v)
/// (EdgeGraphGeodesics, see geodesic.h for the approximation) divided by
/// sqrt(area(M2)). Reported: mean, median, the cumulative curve and the
/// per-vertex errors.

#include <istream>
#include <string>
#include <utility>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"

namespace lsmap {

/// A ground-truth correspondence from the vertices of M1 to the vertices of M2.
class GroundTruth {
 public:
  /// How the correspondence was given.
  enum class Kind { identity, dense, sparse };

  /// Vertex i of M1 corresponds to vertex i of M2 (same vertex order; needs equal counts).
  static GroundTruth identity();
  /// `target_of[i]` is the M2 vertex of M1 vertex i, or −1 for none. Needs
  /// exactly one entry per M1 vertex (see read_dense_map()).
  static GroundTruth dense(std::vector<Index> target_of);
  /// Pairs (M1 vertex, M2 vertex), e.g. hand-picked markers. A source vertex
  /// may appear more than once (each pair is evaluated).
  static GroundTruth sparse(std::vector<std::pair<Index, Index>> pairs);

  /// How the correspondence was given.
  Kind kind() const { return kind_; }

  /// The (M1 vertex, M2 vertex) pairs for meshes of these sizes, in ascending
  /// order of the M1 vertex for identity and dense maps (entries −1 skipped),
  /// in the given order for sparse pairs.
  /// @throws InputError if the identity is asked for meshes of different vertex
  ///         counts, a dense map has not exactly `source_vertices` entries, or an
  ///         index is out of range (−1 is allowed in dense maps only).
  std::vector<std::pair<Index, Index>> pairs(Index source_vertices, Index target_vertices) const;

 private:
  Kind kind_ = Kind::identity;
  std::vector<Index> dense_;
  std::vector<std::pair<Index, Index>> sparse_;
};

/// Options of ground_truth_map_error().
struct MapErrorOptions {
  /// Evaluate at most this many ground-truth pairs (0 or less: all). When there are
  /// more, a deterministic, evenly spread subsample is taken: pair
  /// floor(k · n / max_evaluated) for k = 0 .. max_evaluated − 1.
  Index max_evaluated = 0;
};

/// Result of ground_truth_map_error().
struct MapError {
  /// Mean error over the evaluated pairs whose two points are connected on M2
  /// (unreachable pairs would make it infinite; they are counted in `unreachable`).
  Scalar mean = 0;
  /// Median over all evaluated pairs (unreachable ones sort last as +infinity;
  /// the mean of the two middle values for an even count).
  Scalar median = 0;
  Index evaluated = 0;    ///< number of evaluated pairs
  Index unreachable = 0;  ///< pairs whose points lie on different components of M2
  Scalar normalizer = 0;  ///< sqrt(area(M2)), which every error was divided by
  /// curve[k] = fraction of evaluated pairs with error ≤ curve_thresholds()[k]
  /// (0 everywhere when nothing was evaluated).
  std::vector<Scalar> curve;
  std::vector<Index> source_vertices;  ///< M1 vertex of each evaluated pair
  std::vector<Index> target_vertices;  ///< its ground-truth M2 vertex
  std::vector<Scalar> errors;          ///< error of each evaluated pair (+inf: unreachable)
};

/// The fixed threshold grid of the cumulative curve: 0, 0.005, ..., 0.25 (51 values,
/// computed as k / 200 so that they are exact to the last bit).
const std::vector<Scalar>& curve_thresholds();

/// Cumulative curve of `errors` on curve_thresholds(): the fraction of entries ≤ each
/// threshold (monotone non-decreasing; all zeros for an empty input).
std::vector<Scalar> cumulative_curve(const std::vector<Scalar>& errors);

/// The ground-truth map error of `mapped` (M1', M1's connectivity with positions
/// near M2) against `target` (M2). One early-terminating Dijkstra per evaluated
/// pair, in parallel over pairs (TBB); closest points through lsmap::spatial.
/// @throws InputError from GroundTruth::pairs(), or if `target` has no faces or
///         zero area.
MapError ground_truth_map_error(const Mesh& mapped, const Mesh& target, const GroundTruth& truth,
                                const MapErrorOptions& options = {});

/// The same error through a dense map that is already known (MapResult::m1_to_m2,
/// a map folder's m1_to_m2.csv): `m1_on_m2[v]` is the image of M1's vertex v on
/// `target`, so no closest point is queried again. With m1_on_m2 the closest
/// points of M1' on M2 it equals the overload above.
/// @throws InputError as the overload above, and naming the target and the
///         vertex if an evaluated point is out of range on it.
MapError ground_truth_map_error(const std::vector<MeshPoint>& m1_on_m2, const Mesh& target,
                                const GroundTruth& truth, const MapErrorOptions& options = {});

/// Format of a dense map file for read_dense_map().
struct DenseMapFormat {
  /// Index base of the values: 1 for SHREC'19 gt files, 0 for pyFM's lion2cat.
  int index_base = 0;
  /// Required number of rows (the M1 vertex count), or −1 for no check.
  Index expected_rows = -1;
  /// Number of M2 vertices, the exclusive upper bound of the 0-based values, or −1 for no check.
  Index target_vertices = -1;
};

/// Reads a dense map: one integer per line, line k (k = 1, 2, ...) holding the
/// M2 vertex of M1 vertex k − 1 in the given index base. Surrounding blank
/// space and CRLF line ends are accepted, blank lines only at the end. Returns
/// 0-based indices, ready for GroundTruth::dense().
/// @param source  name for error messages (usually the file path).
/// @throws InputError naming `source` and the line for a non-integer line, a
///         value below the base or not below target_vertices + base, or a row
///         count different from expected_rows.
/// @throws UsageError if index_base is neither 0 nor 1.
std::vector<Index> read_dense_map(std::istream& in, const std::string& source,
                                  const DenseMapFormat& format = {});

}  // namespace lsmap
