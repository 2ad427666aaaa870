// Landmark pairs from a ground-truth correspondence (see gt_landmarks.h).
#include "gt_landmarks.h"

#include <fstream>
#include <iostream>
#include <numeric>
#include <string>
#include <unordered_map>

#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/metrics/ground_truth.h"
#include "mesh_ops.h"

namespace lsmap::experiments {
namespace {

/// referenced[v] is true iff some face of `mesh` uses vertex v.
std::vector<bool> referenced_vertices(const Mesh& mesh) {
  std::vector<bool> used(static_cast<std::size_t>(mesh.num_vertices()), true);
  for (Index v : unreferenced_vertices(mesh)) used[static_cast<std::size_t>(v)] = false;
  return used;
}

}  // namespace

std::vector<Index> read_ground_truth(const GtLandmarkOptions& options, const Mesh& m1,
                                     const Mesh& m2) {
  if (options.gt == "identity") {
    if (m1.num_vertices() != m2.num_vertices()) {
      throw_input_error(options.m2, "",
                        "identity ground truth needs equal vertex counts (M1 has " +
                            std::to_string(m1.num_vertices()) + ", M2 has " +
                            std::to_string(m2.num_vertices()) + ")");
    }
    std::vector<Index> target(static_cast<std::size_t>(m1.num_vertices()));
    std::iota(target.begin(), target.end(), Index{0});
    return target;
  }
  std::ifstream in(options.gt, std::ios::binary);
  if (!in) throw_input_error(options.gt, "", "cannot open the ground-truth file");
  DenseMapFormat format;
  format.index_base = options.gt_base;
  format.expected_rows = m1.num_vertices();
  format.target_vertices = m2.num_vertices();
  return read_dense_map(in, options.gt, format);
}

std::vector<std::pair<Index, Index>> gt_landmark_pairs(const Mesh& m1, const Mesh& m2,
                                                       const std::vector<Index>& target_of,
                                                       Index count) {
  const Index n1 = m1.num_vertices();
  const Index n2 = m2.num_vertices();
  if (static_cast<Index>(target_of.size()) != n1) {
    throw_input_error("ground truth", "",
                      "has " + std::to_string(target_of.size()) + " entries for " +
                          std::to_string(n1) + " vertices of M1");
  }
  const std::vector<bool> used1 = referenced_vertices(m1);
  const std::vector<bool> used2 = referenced_vertices(m2);
  std::vector<bool> allowed(static_cast<std::size_t>(n1), false);
  for (Index v = 0; v < n1; ++v) {
    const Index t = target_of[static_cast<std::size_t>(v)];
    if (t >= n2) {
      throw_input_error("ground truth", "vertex " + std::to_string(v),
                        "image " + std::to_string(t) + " is not a vertex of M2 (" +
                            std::to_string(n2) + " vertices)");
    }
    allowed[static_cast<std::size_t>(v)] =
        used1[static_cast<std::size_t>(v)] && t >= 0 && used2[static_cast<std::size_t>(t)];
  }
  // Resample until no two sampled vertices share an image; each round excludes
  // at least one candidate, so this ends.
  for (;;) {
    const std::vector<Index> sample = farthest_point_sample(m1, count, allowed);
    std::unordered_map<Index, Index> owner;  // M2 vertex -> first M1 vertex mapped to it
    bool clash = false;
    std::vector<std::pair<Index, Index>> pairs;
    for (Index v : sample) {
      const Index t = target_of[static_cast<std::size_t>(v)];
      if (!owner.emplace(t, v).second) {
        allowed[static_cast<std::size_t>(v)] = false;
        clash = true;
      }
      pairs.emplace_back(v, t);
    }
    if (!clash) return pairs;
  }
}

void generate_gt_landmarks(const GtLandmarkOptions& options) {
  if (options.count < 1) throw UsageError("--count must be at least 1");
  if (options.gt_base != 0 && options.gt_base != 1) throw UsageError("--gt-base must be 0 or 1");
  const Mesh m1 = read_mesh(options.m1);
  const Mesh m2 = read_mesh(options.m2);
  const std::vector<Index> target_of = read_ground_truth(options, m1, m2);
  const auto pairs = gt_landmark_pairs(m1, m2, target_of, options.count);
  if (pairs.empty()) throw_input_error(options.m1, "", "no vertex with a ground-truth image");
  write_file_atomically(options.out, [&](std::ostream& os) {
    os << "# gt-landmarks: " << pairs.size() << " pairs, farthest-point sampling on M1\n"
       << "# M1: " << options.m1 << " (" << m1.num_vertices() << " v)\n"
       << "# M2: " << options.m2 << " (" << m2.num_vertices() << " v)\n"
       << "# ground truth: " << options.gt
       << (options.gt == "identity" ? "" : " (base " + std::to_string(options.gt_base) + ")")
       << "\n# 0-based vertex indices: m1,m2\n";
    for (const auto& [i, j] : pairs) os << i << "," << j << "\n";
  });
  if (options.verbose) {
    std::cout << "gt-landmarks: " << pairs.size() << " of " << options.count << " pairs -> "
              << options.out << "\n";
  }
}

}  // namespace lsmap::experiments
