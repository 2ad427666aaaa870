#pragma once
/// @file validate.h
/// Checks that a set of landmark pairs can drive a mapping between two meshes:
/// no point constrained to two different targets, at least one landmark, a
/// landmark on every connected component (or a record of which components the
/// caller must pin in place), at least three landmarks not on one line on every
/// component that holds any, and a warning when the two sides' pairwise
/// distances hardly agree (swapped meshes or columns).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "lsmap/mesh/mesh.h"
#include "lsmap/mesh/mesh_point.h"

namespace lsmap {

/// What to do with a connected component that holds no landmark.
enum class ComponentPolicy {
  /// Fail with InputError: the Laplacian system of such a component has no
  /// constraint and no unique solution.
  require,
  /// Regularise: the component stays where it is. validate_landmarks() only
  /// lists such components; the caller constrains each of their vertices to its
  /// own position (which makes the system well posed without moving them).
  pin,
};

/// A connected component of M1 or M2 that holds no landmark.
struct UnconstrainedComponent {
  Index component = 0;       ///< id from connected_components() (topology.h)
  Index vertices = 0;        ///< number of vertices in it
  Index faces = 0;           ///< number of faces in it
  Index example_vertex = 0;  ///< its lowest vertex index
  /// All its vertices, ascending (what the caller pins).
  std::vector<Index> vertex_list;
};

/// The result of validate_landmarks().
struct LandmarkReport {
  /// The input landmarks without exact duplicates (first occurrences, in order).
  Landmarks landmarks;
  /// For each kept landmark, its index in the input.
  std::vector<std::size_t> input_index;
  /// Input indices of dropped exact duplicates.
  std::vector<std::size_t> dropped_duplicates;
  /// Number of connected components (with faces) of M1 and of M2.
  Index m1_components = 0;
  Index m2_components = 0;
  /// Components without a landmark (non-empty only under ComponentPolicy::pin).
  std::vector<UnconstrainedComponent> m1_unconstrained;
  std::vector<UnconstrainedComponent> m2_unconstrained;
  /// Vertices no face references, ascending; the caller pins them.
  std::vector<Index> m1_unreferenced;
  std::vector<Index> m2_unreferenced;
  /// Human-readable notes (dropped duplicates, pinned components, unreferenced
  /// vertices, landmarks on unreferenced vertices), one sentence each.
  std::vector<std::string> notes;
  /// Pearson correlation of the pairwise landmark distances on M1 and on M2
  /// (landmark_distance_correlation()); NaN with fewer than 4 landmarks.
  Scalar distance_correlation = 0;
  /// Signs of a probably wrong input that is still usable (a distance
  /// correlation below distance_correlation_warning), one sentence each.
  std::vector<std::string> warnings;
};

/// Below this correlation of pairwise landmark distances, validate_landmarks()
/// warns that M1/M2 or the file's columns may be swapped. Measured on the six real
/// landmark sets the project uses (E2 16 pairs, the cow/bull demo 36, E1 cow/horse
/// 51, horse/camel 107, cat/lion 55, pyFM cat/lion 20): 0.857 to 0.986; with one
/// side's indices shuffled (20 shuffles each): at most 0.140.
inline constexpr Scalar distance_correlation_warning = 0.5;

/// Pearson correlation between the Euclidean distances |p_i - p_j| of the M1
/// sides and those of the M2 sides, over all pairs i < j of the first 2000
/// landmarks. Close to 1 when the landmarks sit at corresponding places of two
/// shapes of similar proportions, whatever their scale, position or rotation;
/// near 0 for unrelated points. NaN with fewer than 4 landmarks or when one
/// side's distances are all equal. Points must be in range (validate_landmarks()
/// checks that first).
Scalar landmark_distance_correlation(const Landmarks& landmarks, const Mesh& m1, const Mesh& m2);

/// Validates landmark pairs between M1 (src sides) and M2 (dst sides).
///
/// - Both meshes must have faces (message as the pipeline's, naming the mesh).
/// - Every point must be in range (vertex index, face index and its corners).
/// - Two pairs that put the same point of M1 (or of M2) on different points of
///   the other mesh are an error naming both. Points are compared by their
///   weighted vertices, so a vertex, a face point with weights (1, 0, 0) on a
///   face of that vertex, and the same edge point given on either adjacent face
///   are the same point (weights equal to 1e-9).
/// - Exact duplicate pairs are dropped with a note.
/// - There must be at least one landmark.
/// - Every connected component with faces (connected_components() in
///   topology.h) must contain a landmark point; see ComponentPolicy.
/// - A component that holds landmarks must hold at least 3 that are not on one
///   line (within 1e-6 of their largest distance): with fewer, the mapped
///   component collapses onto a point, a segment or a line.
/// - A landmark_distance_correlation() below distance_correlation_warning adds
///   a warning (not an error).
/// - Unreferenced vertices are listed (not an error).
///
/// @param source    the landmark file's name, which messages start with.
/// @param policy    what to do with components without landmarks.
/// @param elements  optional, one label per landmark ("line 7"), as
///   ResolveReport::elements gives; without it messages say "landmark 3" (0-based).
/// @throws InputError  for any of the errors above; a missing landmark on a
///   component names the mesh, the component id, its vertex count and a vertex of
///   it; too few or collinear landmarks name the mesh, the component and the landmarks.
LandmarkReport validate_landmarks(const Landmarks& landmarks, const Mesh& m1, const Mesh& m2,
                                  const std::string& source,
                                  ComponentPolicy policy = ComponentPolicy::require,
                                  const std::vector<std::string>& elements = {});

/// The vertices a mapping keeps in place under ComponentPolicy::pin: every
/// vertex of M1's (index 0) and of M2's (index 1) components without a
/// landmark, in the report's order; the `pins` argument of SurfaceMapper.
/// Never throws (beyond std::bad_alloc).
std::array<std::vector<Index>, 2> pinned_vertices(const LandmarkReport& report);

}  // namespace lsmap
