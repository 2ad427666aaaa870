// Laplace Voronoi diagram from a few multi-site solves instead of one solve per
// site (fast mode).
//
// The hat function h_i of constraint i is ~1 at its site, ~0 at every other
// site (they are constrained, with weight α) and decays over a few cells. Sites
// that are far apart can therefore share one solve: with g a set of sites at
// least R apart, H_g = Σ_{i∈g} h_i equals h_i near site i up to the tails of
// the others, which are tiny at distance R. A face then goes to the group whose
// H_g is largest at its barycentre (the same max as over the individual hats
// wherever the tails are negligible) and, inside the group, to its nearest
// site: the other sites of the group are at least R − (cell radius) away.
// Groups come from a greedy colouring of the sites' R-neighbourhood graph in
// Euclidean distance, which is never longer than the geodesic one, so sites
// near each other along the surface are never grouped.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "for_each_block.h"
#include "lsmap/enrich/voronoi.h"
#include "lsmap/spatial/point_index.h"

namespace lsmap {
namespace {

// Greedy colouring: sites closer than `radius` never share a group.
std::vector<std::vector<Index>> separated_groups(const Points& sites, Scalar radius) {
  const PointIndex index(sites);
  const Index k = static_cast<Index>(sites.rows());
  std::vector<Index> group(static_cast<size_t>(k), -1);
  std::vector<std::vector<Index>> groups;
  std::vector<char> used;
  for (Index i = 0; i < k; ++i) {
    used.assign(groups.size() + 1, 0);
    for (Index j : index.within(sites.row(i).transpose(), radius)) {
      const Index g = group[static_cast<size_t>(j)];
      if (g >= 0) used[static_cast<size_t>(g)] = 1;
    }
    size_t g = 0;
    while (used[g]) ++g;
    if (g == groups.size()) groups.emplace_back();
    groups[g].push_back(i);
    group[static_cast<size_t>(i)] = static_cast<Index>(g);
  }
  return groups;
}

}  // namespace

VoronoiDiagram grouped_laplace_voronoi(const LeastSquaresMesh& system,
                                       const VoronoiOptions& options) {
  const Mesh& mesh = system.mesh();
  const auto& F = mesh.faces();
  const auto& constraints = system.constraints();
  const Index k = system.num_constraints();
  const Index m = mesh.num_faces();
  VoronoiDiagram out;
  out.face_cell.assign(static_cast<size_t>(m), -1);
  if (k == 0) return out;

  Points sites(k, 3);
  for (Index i = 0; i < k; ++i) {
    sites.row(i) = constraints[static_cast<size_t>(i)].position(mesh.vertices()).transpose();
  }
  const Scalar spacing = std::sqrt(mesh.area() / static_cast<Scalar>(k));
  const auto groups = separated_groups(sites, options.group_separation * spacing);
  const Index num_groups = static_cast<Index>(groups.size());

  // Largest summed field per face (ties: lower group), one block of groups per solve.
  const Index block = std::max<Index>(1, options.block_columns);
  const Index blocks = (num_groups + block - 1) / block;
  std::vector<Scalar> best(static_cast<size_t>(m), -std::numeric_limits<Scalar>::infinity());
  std::vector<Index> best_group(static_cast<size_t>(m), -1);
  std::vector<Matrix> fields(static_cast<size_t>(blocks));
  auto run_block = [&](Index b) {
    const Index first = b * block, count = std::min(block, num_groups - first);
    Matrix indicator = Matrix::Zero(k, count);  // targets: 1 at the group's sites
    for (Index j = 0; j < count; ++j) {
      for (Index i : groups[static_cast<size_t>(first + j)]) indicator(i, j) = 1;
    }
    fields[static_cast<size_t>(b)] = system.solve(indicator);
  };
  detail::for_each_block(blocks, options.parallel, run_block);
  auto classify = [&](Index f) {
    const size_t i = static_cast<size_t>(f);
    for (Index b = 0; b < blocks; ++b) {
      const Matrix& H = fields[static_cast<size_t>(b)];
      for (Index j = 0; j < H.cols(); ++j) {
        const Scalar value = (H(F(f, 0), j) + H(F(f, 1), j) + H(F(f, 2), j)) / 3;
        if (value > best[i]) {
          best[i] = value;
          best_group[i] = b * block + j;
        }
      }
    }
  };
  tbb::parallel_for(tbb::blocked_range<Index>(0, m, 4096), [&](const tbb::blocked_range<Index>& r) {
    for (Index f = r.begin(); f < r.end(); ++f) classify(f);
  });
  fields.clear();

  // Inside its group, a face goes to the nearest site (to its barycentre).
  std::vector<std::vector<Index>> faces_of(static_cast<size_t>(num_groups));
  for (Index f = 0; f < m; ++f) {
    const Index g = best_group[static_cast<size_t>(f)];
    if (g >= 0) faces_of[static_cast<size_t>(g)].push_back(f);
  }
  const auto& V = mesh.vertices();
  for (Index g = 0; g < num_groups; ++g) {
    const auto& members = groups[static_cast<size_t>(g)];
    const auto& faces = faces_of[static_cast<size_t>(g)];
    if (faces.empty()) continue;
    Points member_sites(static_cast<Index>(members.size()), 3);
    for (size_t j = 0; j < members.size(); ++j) {
      member_sites.row(static_cast<Index>(j)) = sites.row(members[j]);
    }
    Points centroids(static_cast<Index>(faces.size()), 3);
    for (size_t j = 0; j < faces.size(); ++j) {
      const Index f = faces[j];
      centroids.row(static_cast<Index>(j)) = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3;
    }
    const auto nearest = PointIndex(member_sites).nearest_all(centroids);
    for (size_t j = 0; j < faces.size(); ++j) {
      out.face_cell[static_cast<size_t>(faces[j])] = members[static_cast<size_t>(nearest[j].index)];
    }
  }
  out.nodes = voronoi_nodes(mesh, out.face_cell);
  out.field_columns = num_groups;
  return out;
}

}  // namespace lsmap
