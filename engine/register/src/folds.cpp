#include "lsmap/register/folds.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/register/similarity.h"
#include "lsmap/solve/cholesky.h"

namespace lsmap {

namespace {

Vec3 face_normal(const Points& V, const Triangles& F, Index f) {
  const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

}  // namespace

bool is_fold(const Triangles& F, const Points& X, const Points& P, Index f, Index g) {
  return face_normal(P, F, f).dot(face_normal(P, F, g)) < 0 &&
         face_normal(X, F, f).dot(face_normal(X, F, g)) > 0;
}

FoldReport find_folds(const Mesh& source, const EdgeTopology& topo, const Points& P) {
  if (P.rows() != source.num_vertices())
    throw_input_error(source.source(), "",
                      "find_folds: expected one position per vertex (" +
                          std::to_string(source.num_vertices()) + "), got " +
                          std::to_string(P.rows()));
  const Triangles& F = source.faces();
  const Points& X = source.vertices();
  FoldReport out;
  std::vector<std::uint8_t> folded(static_cast<std::size_t>(F.rows()), 0);
  for (Index e = 0; e < topo.num_edges(); ++e) {
    if (topo.face_count[e] != 2) continue;
    const IndexRange fs = topo.edge_faces.row(e);
    const Index f = fs[0], g = fs[1];
    if (f == g) continue;
    if (is_fold(F, X, P, f, g)) {
      out.fold_edges.push_back(e);
      folded[static_cast<std::size_t>(f)] = folded[static_cast<std::size_t>(g)] = 1;
    }
  }
  for (Index f = 0; f < F.rows(); ++f)
    if (folded[static_cast<std::size_t>(f)]) out.folded_faces.push_back(f);
  return out;
}

FoldRepairResult repair_folds(const Mesh& source, const EdgeTopology& topo, const ArapModel& model,
                              Points& P, const std::vector<std::uint8_t>& locked,
                              const FoldRepairOptions& options) {
  const Index n = source.num_vertices();
  if (P.rows() != n || model.rest.rows() != n ||
      (!locked.empty() && static_cast<Index>(locked.size()) != n))
    throw_input_error(source.source(), "",
                      "repair_folds: expected positions, rest shape and locks for " +
                          std::to_string(n) + " vertices");
  FoldRepairResult result;
  FoldReport folds = find_folds(source, topo, P);
  result.folds_before = result.folds_after = static_cast<Index>(folds.folded_faces.size());
  if (folds.folded_faces.empty()) return result;

  const SparseMatrix& W = model.W;
  const Triangles& F = source.faces();
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
  std::vector<Index> local(static_cast<std::size_t>(n), -1);  // vertex -> region row, or -1
  std::vector<std::uint8_t> moved(static_cast<std::size_t>(n), 0);

  for (int round = 0; round < options.max_rounds && !folds.folded_faces.empty(); ++round) {
    const Points before = P;  // a round that leaves more folds is undone
    // The region: folded faces' vertices, grown ring by ring through the edges.
    std::vector<std::uint8_t> in(static_cast<std::size_t>(n), 0);
    std::vector<Index> front;
    for (Index f : folds.folded_faces)
      for (int c = 0; c < 3; ++c)
        if (!in[static_cast<std::size_t>(F(f, c))])
          in[static_cast<std::size_t>(F(f, c))] = 1, front.push_back(F(f, c));
    const std::vector<Index> region =
        grow_by_rings(W, std::move(front), options.rings + round * options.ring_growth, in);
    std::vector<Index> free;
    for (Index i : region)
      if (locked.empty() || !locked[static_cast<std::size_t>(i)]) free.push_back(i);
    if (free.empty()) break;
    if (static_cast<Scalar>(free.size()) > options.max_region_share * n) break;
    std::sort(free.begin(), free.end());
    const Index m = static_cast<Index>(free.size());
    for (Index k = 0; k < m; ++k)
      local[static_cast<std::size_t>(free[static_cast<std::size_t>(k)])] = k;
    // The ring just outside the free vertices: fixed, but their rotations enter the rhs.
    std::vector<Index> rim;
    for (Index i : free)
      for (SparseMatrix::InnerIterator it(W, i); it; ++it) {
        const Index j = it.row();
        if (local[static_cast<std::size_t>(j)] < 0 && in[static_cast<std::size_t>(j)] != 2) {
          in[static_cast<std::size_t>(j)] = 2;
          rim.push_back(j);
        }
      }

    // W restricted to the free vertices: symmetric positive definite as long as every free
    // component touches the rim (a whole free component would be singular: add a tiny tie).
    const Scalar tie = 1e-8 * model.mean_weight;
    CholeskySolver solver;
    solver.compute(arap_free_matrix(model, free, local, Vector::Constant(m, tie)));

    if (round > 0) {
      // Restart each connected part of the region from its rest shape, rigidly fitted to its rim.
      std::vector<Index> part(static_cast<std::size_t>(m), -1);
      for (Index s = 0; s < m; ++s) {
        if (part[static_cast<std::size_t>(s)] >= 0) continue;
        std::vector<Index> members{s}, rim_of;
        part[static_cast<std::size_t>(s)] = s;
        for (std::size_t q = 0; q < members.size(); ++q) {
          const Index gi = free[static_cast<std::size_t>(members[q])];
          for (SparseMatrix::InnerIterator it(W, gi); it; ++it) {
            const Index lj = local[static_cast<std::size_t>(it.row())];
            if (lj >= 0 && part[static_cast<std::size_t>(lj)] < 0) {
              part[static_cast<std::size_t>(lj)] = s;
              members.push_back(lj);
            } else if (lj < 0 && it.row() != gi) {
              rim_of.push_back(it.row());
            }
          }
        }
        std::sort(rim_of.begin(), rim_of.end());
        rim_of.erase(std::unique(rim_of.begin(), rim_of.end()), rim_of.end());
        // Fewer than 3 or collinear rim vertices: the part keeps its current positions.
        restart_part_from_rest(model, rim_of, free, members, P);
      }
    }

    std::vector<Index> active = free;  // vertices whose rotations change
    active.insert(active.end(), rim.begin(), rim.end());
    Matrix rhs(m, 3), x(m, 3);
    for (int it = 0; it < options.iterations; ++it) {
      fit_rotations_at(model, P, active, false, options.parallel, R);
      for_each_row(m, options.parallel, [&](Index k) {
        const Index i = free[static_cast<std::size_t>(k)];
        const Vec3 b = arap_rhs_at(model, R, i) + tie * P.row(i).transpose();
        rhs.row(k) = minus_held_neighbours(model, P, local, i, b).transpose();
      });
      solver.solve(rhs, x);
      for (Index k = 0; k < m; ++k) P.row(free[static_cast<std::size_t>(k)]) = x.row(k);
    }
    for (Index i : free) local[static_cast<std::size_t>(i)] = -1;
    ++result.rounds;
    FoldReport now = find_folds(source, topo, P);
    if (now.folded_faces.size() > folds.folded_faces.size()) {
      P = before;  // worse: keep the previous state and try a larger region next round
      continue;
    }
    for (Index i : free) moved[static_cast<std::size_t>(i)] = 1;
    folds = std::move(now);
    result.folds_after = static_cast<Index>(folds.folded_faces.size());
  }
  for (std::uint8_t m : moved) result.vertices_moved += m;
  return result;
}

std::vector<Index> grow_by_rings(const SparseMatrix& W, std::vector<Index> front, int rings,
                                 std::vector<std::uint8_t>& in) {
  std::vector<Index> all = front;
  for (int r = 0; r < rings; ++r) {
    std::vector<Index> next;
    for (Index i : front)
      for (SparseMatrix::InnerIterator it(W, i); it; ++it)
        if (!in[static_cast<std::size_t>(it.row())])
          in[static_cast<std::size_t>(it.row())] = 1, next.push_back(it.row());
    all.insert(all.end(), next.begin(), next.end());
    front.swap(next);
  }
  return all;
}

bool restart_part_from_rest(const ArapModel& model, const std::vector<Index>& fit_to,
                            const std::vector<Index>& free, const std::vector<Index>& members,
                            Points& positions) {
  Points from(static_cast<Index>(fit_to.size()), 3), to(static_cast<Index>(fit_to.size()), 3);
  for (std::size_t k = 0; k < fit_to.size(); ++k) {
    from.row(static_cast<Index>(k)) = model.rest.row(fit_to[k]);
    to.row(static_cast<Index>(k)) = positions.row(fit_to[k]);
  }
  Similarity T;
  try {
    T = fit_similarity(from, to, /*with_scale=*/false);
  } catch (const InputError&) {
    return false;
  }
  for (Index lk : members) {
    const Index gk = free[static_cast<std::size_t>(lk)];
    positions.row(gk) = T.apply(Vec3(model.rest.row(gk).transpose())).transpose();
  }
  return true;
}

std::vector<std::vector<Index>> connected_parts(const SparseMatrix& W,
                                                const std::vector<Index>& seeds,
                                                const std::vector<std::uint8_t>& in,
                                                const std::vector<std::uint8_t>& locked,
                                                Scalar max_size) {
  auto is_locked = [&](Index i) { return !locked.empty() && locked[static_cast<std::size_t>(i)]; };
  std::vector<std::uint8_t> seen(in.size(), 0);
  std::vector<std::vector<Index>> parts;
  for (Index s0 : seeds) {
    if (is_locked(s0) || seen[static_cast<std::size_t>(s0)]) continue;
    std::vector<Index> members{s0};
    seen[static_cast<std::size_t>(s0)] = 1;
    for (std::size_t q = 0; q < members.size(); ++q)
      for (SparseMatrix::InnerIterator it(W, members[q]); it; ++it) {
        const Index j = it.row();
        if (in[static_cast<std::size_t>(j)] && !is_locked(j) &&
            !seen[static_cast<std::size_t>(j)]) {
          seen[static_cast<std::size_t>(j)] = 1;
          members.push_back(j);
        }
      }
    if (static_cast<Scalar>(members.size()) <= max_size) parts.push_back(std::move(members));
  }
  return parts;
}

std::vector<std::uint8_t> folded_face_flags(const Mesh& source, const EdgeTopology& topo,
                                            const Points& P) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(source.num_faces()), 0);
  for (Index f : find_folds(source, topo, P).folded_faces) out[static_cast<std::size_t>(f)] = 1;
  return out;
}

}  // namespace lsmap
