#pragma once
/// @file gt_landmarks.h
/// Landmark pairs taken from a ground-truth correspondence (the `gt-landmarks`
/// subcommand of lsmap-experiments): vertices of M1 chosen by farthest-point
/// sampling in edge-graph distance, each paired with its ground-truth image on
/// M2. Deterministic: the same inputs give the same bytes.

#include <string>
#include <utility>
#include <vector>

#include "lsmap/mesh/mesh.h"

namespace lsmap::experiments {

/// Inputs of generate_gt_landmarks().
struct GtLandmarkOptions {
  std::string m1;               ///< mesh A (the landmarks' source side)
  std::string m2;               ///< mesh B (the target side)
  std::string gt = "identity";  ///< "identity" or a dense map file (line k = image of A's vertex k)
  int gt_base = 0;              ///< index base of the dense map's values (0 or 1)
  Index count = 30;             ///< number of landmark pairs wanted
  std::string out;              ///< the CSV file to write (0-based `i,j` lines)
  bool verbose = true;          ///< print a one-line summary to stdout
};

/// Picks `count` landmark pairs from a ground-truth vertex map.
///
/// The candidates are the vertices v of `m1` that some face references and
/// whose image target_of[v] is defined (≥ 0) and referenced by a face of `m2`.
/// They are sampled by farthest_point_sample() (mesh_ops.h). Where two sampled
/// vertices have the same image (many-to-one maps such as SHREC'19's), the later
/// one is excluded and the sampling is repeated, so that no M2 vertex is the
/// target of two landmarks.
/// @param target_of  one entry per vertex of m1: its M2 vertex, or −1 for none.
/// @returns the pairs (M1 vertex, M2 vertex) in sampling order; fewer than
///   `count` only if there are fewer usable candidates.
/// @throws InputError if target_of has not one entry per m1 vertex or an entry
///   is not below m2's vertex count.
std::vector<std::pair<Index, Index>> gt_landmark_pairs(const Mesh& m1, const Mesh& m2,
                                                       const std::vector<Index>& target_of,
                                                       Index count);

/// The ground-truth image of every vertex of m1 as `options` describes it (options.gt and
/// gt_base; m1, m2 already read): the identity, or the dense map file read with read_dense_map().
/// @throws InputError for an identity between meshes of different vertex counts, an unreadable
///   or malformed map file.
std::vector<Index> read_ground_truth(const GtLandmarkOptions& options, const Mesh& m1,
                                     const Mesh& m2);

/// Reads the meshes and the ground truth of `options`, picks the pairs with
/// gt_landmark_pairs() and writes them as a CSV landmark file (a `#` header
/// naming the inputs, then one 0-based `i,j` line per pair).
/// @throws UsageError for a count below 1 or a gt_base other than 0 and 1.
/// @throws InputError for unreadable inputs, an identity between meshes of
///   different vertex counts, a malformed map file, or no usable candidate.
void generate_gt_landmarks(const GtLandmarkOptions& options);

}  // namespace lsmap::experiments
