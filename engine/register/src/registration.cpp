#include "lsmap/register/registration.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "lsmap/core/error.h"
#include "lsmap/core/timer.h"
#include "lsmap/laplacian/laplacian.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/solve/cholesky.h"

namespace lsmap {

RegistrationOptions RegistrationOptions::resolved() const { return resolved(0); }

RegistrationOptions RegistrationOptions::resolved(Index vertices) const {
  RegistrationOptions o = *this;
  const bool large = vertices > kRegistrationFullBudgetVertices;
  if (o.iterations <= 0) {
    o.iterations = kDefaultRegistrationIterations;
    if (large)  // the time budget: fewer iterations on large meshes (see registration.h)
      o.iterations = std::max(
          12, static_cast<int>(std::lround(
                  kDefaultRegistrationIterations *
                  std::pow(static_cast<double>(kRegistrationFullBudgetVertices) / vertices, 0.6))));
  }
  if (o.stages <= 0) o.stages = large ? 2 : kDefaultRegistrationStages;
  o.stages = std::min(o.stages, o.iterations);
  if (o.data_weight_start <= 0) o.data_weight_start = kDefaultDataWeightStart;
  if (o.data_weight_end <= 0) o.data_weight_end = kDefaultDataWeightEnd;
  if (o.constraint_weight <= 0) o.constraint_weight = 1e12;
  if (o.stop_displacement < 0) o.stop_displacement = kDefaultRegistrationStopDisplacement;
  if (o.coarse_stages < 0) o.coarse_stages = kDefaultCoarseStages;
  o.coarse_stages = std::min(o.coarse_stages, o.stages - 1);
  if (o.coarse_rings <= 0) o.coarse_rings = kDefaultCoarseRings;
  if (o.freeze_iterations < 0) o.freeze_iterations = kDefaultFreezeIterations;
  if (o.warmup_stop_displacement < 0) o.warmup_stop_displacement = kDefaultWarmupStopDisplacement;
  if (o.freeze_displacement <= 0) o.freeze_displacement = kDefaultFreezeDisplacement;
  o.fold_repair.parallel = o.parallel;
  return o;
}

namespace {

void check_faces(const Mesh& source, const Mesh& target) {
  const std::string where = "register_surface";
  if (source.num_faces() == 0)
    throw_input_error(source.source(), "", where + ": the source mesh has no faces");
  if (target.num_faces() == 0)
    throw_input_error(target.source(), "", where + ": the target mesh has no faces");
}

void check_positions(const Mesh& source, const Points& positions) {
  const std::string where = "register_surface";
  if (positions.rows() != source.num_vertices())
    throw_input_error(where, "",
                      "expected one position per source vertex (" +
                          std::to_string(source.num_vertices()) + "), got " +
                          std::to_string(positions.rows()));
  if (!positions.allFinite()) throw_input_error(where, "", "expected finite positions");
}

void check_fixed(const Mesh& source, const std::vector<MeshPoint>& fixed,
                 const Points& fixed_targets) {
  const std::string where = "register_surface";
  if (static_cast<Index>(fixed.size()) != fixed_targets.rows())
    throw_input_error(where, "",
                      "expected one target per fixed point (" + std::to_string(fixed.size()) +
                          "), got " + std::to_string(fixed_targets.rows()));
  if (!fixed_targets.allFinite()) throw_input_error(where, "", "expected finite fixed targets");
  for (std::size_t k = 0; k < fixed.size(); ++k)
    for (int c = 0; c < (fixed[k].is_vertex() ? 1 : 3); ++c) {
      const Index v = fixed[k].vertices[static_cast<std::size_t>(c)];
      if (v < 0 || v >= source.num_vertices())
        throw_input_error(where, "fixed point " + std::to_string(k),
                          "vertex " + std::to_string(v) + " out of range (expected 0.." +
                              std::to_string(source.num_vertices() - 1) + ")");
    }
}

// A greedy independent set of the k-ring graph of W among the `candidates` (index order): each
// taken vertex excludes every vertex within k edges of it. Every connected component keeps at
// least one candidate, and the taken ones are spread evenly over the surface.
std::vector<std::uint8_t> independent_set(const SparseMatrix& W,
                                          const std::vector<std::uint8_t>& candidates, int k) {
  const Index n = static_cast<Index>(W.rows());
  std::vector<std::uint8_t> taken(static_cast<std::size_t>(n), 0);
  std::vector<std::uint8_t> excluded(static_cast<std::size_t>(n), 0);
  std::vector<Index> front, next;
  for (Index i = 0; i < n; ++i) {
    if (!candidates[static_cast<std::size_t>(i)] || excluded[static_cast<std::size_t>(i)]) continue;
    taken[static_cast<std::size_t>(i)] = 1;
    excluded[static_cast<std::size_t>(i)] = 1;
    front.assign(1, i);
    for (int r = 0; r < k; ++r) {
      next.clear();
      for (Index v : front)
        for (SparseMatrix::InnerIterator it(W, v); it; ++it)
          if (!excluded[static_cast<std::size_t>(it.row())]) {
            excluded[static_cast<std::size_t>(it.row())] = 1;
            next.push_back(it.row());
          }
      front.swap(next);
    }
  }
  return taken;
}

Index count_of(const std::vector<std::uint8_t>& mask) {
  Index count = 0;
  for (std::uint8_t m : mask) count += m;
  return count;
}

// The data vertices: the referenced ones, or, when there are more than `limit` (> 0), the
// independent set of the k-ring graph for k = 1, 2, ... until at most `limit` are taken. `rings`
// is set to that k (0: all referenced vertices).
std::vector<std::uint8_t> data_vertices(const SparseMatrix& W,
                                        const std::vector<std::uint8_t>& referenced, Index limit,
                                        int& rings) {
  std::vector<std::uint8_t> taken(referenced);
  rings = 0;
  while (limit > 0 && count_of(taken) > limit) taken = independent_set(W, referenced, ++rings);
  return taken;
}

// The data weights of a stage: the source's vertex areas on the stage's data vertices, as
// shares of their total.
Vector stage_shares(const Vector& areas, const std::vector<std::uint8_t>& data) {
  Vector share = areas;
  for (Index i = 0; i < share.size(); ++i)
    if (!data[static_cast<std::size_t>(i)]) share[i] = 0;
  return share / std::max(share.sum(), 1e-300);
}

}  // namespace

std::vector<std::uint8_t> frozen_vertices(const SparseMatrix& graph,
                                          const std::vector<std::uint8_t>& flags,
                                          const std::vector<SurfacePoint>& last_hits,
                                          const std::vector<int>& steady, const Points& positions,
                                          const Points& anchors, Scalar length,
                                          int steady_queries) {
  const Index n = static_cast<Index>(graph.rows());
  const std::size_t un = static_cast<std::size_t>(n);
  if (graph.cols() != n || flags.size() != un || last_hits.size() != un || steady.size() != un ||
      positions.rows() != n || anchors.rows() != n || positions.cols() != 3 || anchors.cols() != 3)
    throw_input_error("frozen_vertices", "",
                      "expected one flag, hit, steady count, position and anchor per vertex (" +
                          std::to_string(n) + ")");
  std::vector<std::uint8_t> moved(un, 0), frozen(un, 0);
  for (Index i = 0; i < n; ++i)
    moved[static_cast<std::size_t>(i)] =
        !((positions.row(i) - anchors.row(i)).squaredNorm() < length * length);
  for (Index i = 0; i < n; ++i) {
    const std::size_t si = static_cast<std::size_t>(i);
    if ((flags[si] & kSkipVertex) || steady[si] < steady_queries || moved[si] ||
        !last_hits[si].found())
      continue;
    bool still = true;
    for (SparseMatrix::InnerIterator it(graph, i); it && still; ++it)
      still = !moved[static_cast<std::size_t>(it.row())];
    frozen[si] = still;
  }
  return frozen;
}

// What every start of a RegistrationSystem shares: the model, the hard rows, the data weights,
// the flags and the solver with its analysis (one numeric factor at a time).
struct RegistrationSystem::Impl {
  Impl(const Mesh& source_, const Mesh& target_, const SurfaceIndex& target_index,
       const std::vector<MeshPoint>& fixed_, const Points& fixed_targets_,
       const RegistrationOptions& given)
      : source(source_),
        fixed(fixed_),
        fixed_targets(fixed_targets_),
        o(given.resolved(source_.num_vertices())),
        n(source_.num_vertices()),
        scale(o.rest_scale > 0 ? o.rest_scale
                               : std::sqrt(target_.area() / std::max(source_.area(), 1e-300))),
        model(make_arap_model(source_, std::isfinite(scale) && scale > 0 ? scale : 1, o.weights)),
        surface(target_, target_index,
                signed_volume6(source_.vertices(), source_.faces()) *
                        signed_volume6(target_.vertices(), target_.faces()) <
                    0),
        topo(edges(source_)),
        solver(solver_options(o)) {
    const Triangles& F = source.faces();
    // Data weights: the source's vertex areas as shares of the total.
    share = vertex_areas(source);
    share /= std::max(share.sum(), 1e-300);

    // Hard rows: the fixed points (alpha^2 S^T S) and the unreferenced vertices (pinned at
    // their start positions: their right-hand side is added per start).
    Scalar mean_diag = 0;
    for (Index i = 0; i < n; ++i) mean_diag += model.W.coeff(i, i);
    mean_diag = std::max(mean_diag / n, 1e-300);
    alpha2 = o.constraint_weight * mean_diag;
    std::vector<Triplet> t;
    t.reserve(static_cast<std::size_t>(n + 9 * fixed.size()));
    fixed_rhs = Points::Zero(n, 3);
    locked.assign(static_cast<std::size_t>(n), 0);
    for (std::size_t k = 0; k < fixed.size(); ++k) {
      const MeshPoint& p = fixed[k];
      const int corners = p.is_vertex() ? 1 : 3;
      for (int a = 0; a < corners; ++a) {
        const Index va = p.vertices[static_cast<std::size_t>(a)];
        locked[static_cast<std::size_t>(va)] = 1;
        fixed_rhs.row(va) += alpha2 * p.weights[a] * fixed_targets.row(static_cast<Index>(k));
        for (int b = 0; b < corners; ++b)
          t.emplace_back(va, p.vertices[static_cast<std::size_t>(b)],
                         alpha2 * p.weights[a] * p.weights[b]);
      }
    }
    referenced.assign(static_cast<std::size_t>(n), 0);
    for (Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) referenced[static_cast<std::size_t>(F(f, c))] = 1;
    for (Index i = 0; i < n; ++i) {
      t.emplace_back(i, i, 0.0);  // every diagonal entry in the pattern
      if (!referenced[static_cast<std::size_t>(i)]) {
        t.emplace_back(i, i, alpha2);
        locked[static_cast<std::size_t>(i)] = 1;
        share[i] = 0;
      }
    }
    // Data vertices: all of them, or a spatially even subsample on large meshes (closest points
    // are most of an iteration's cost, and 50k points describe a surface well enough).
    int data_rings = 0;
    data = data_vertices(model.W, referenced, o.max_data_vertices, data_rings);
    for (Index i = 0; i < n; ++i) {
      if (!data[static_cast<std::size_t>(i)]) share[i] = 0;
      data_count += data[static_cast<std::size_t>(i)];
    }
    share /= std::max(share.sum(), 1e-300);
    // Coarse-to-fine: the first coarse_stages stages on a sparser independent set of the data
    // vertices (their closest points are most of a stiff stage's cost, and a stiff stage moves
    // the mesh as a whole), with their shares renormalised.
    coarse =
        o.coarse_stages > 0 ? independent_set(model.W, data, data_rings + o.coarse_rings) : data;
    coarse_share = o.coarse_stages > 0 ? stage_shares(share, coarse) : share;

    SparseMatrix hard(n, n);
    hard.setFromTriplets(t.begin(), t.end());
    base = model.W + hard;
    base.makeCompressed();
    // Where each diagonal entry sits in base's value array, to add the stage's data weights.
    diag_at.assign(static_cast<std::size_t>(n), -1);
    for (Index j = 0; j < n; ++j)
      for (Index k = base.outerIndexPtr()[j]; k < base.outerIndexPtr()[j + 1]; ++k)
        if (base.innerIndexPtr()[k] == j) diag_at[static_cast<std::size_t>(j)] = k;

    // Correspondence flags: the hard vertices have no data term; source boundary vertices may
    // land on the target's boundary.
    std::vector<std::uint8_t> flags(static_cast<std::size_t>(n), 0);
    for (Index e = 0; e < topo.num_edges(); ++e)
      if (topo.face_count[e] != 2)
        for (int c = 0; c < 2; ++c)
          flags[static_cast<std::size_t>(topo.endpoints(e, c))] |= kMayHitBoundary;
    // ... and per stage, the vertices without a data term in it are skipped.
    auto stage_flags = [&](const std::vector<std::uint8_t>& members) {
      std::vector<std::uint8_t> f = flags;
      for (Index i = 0; i < n; ++i)
        if (locked[static_cast<std::size_t>(i)] || !members[static_cast<std::size_t>(i)])
          f[static_cast<std::size_t>(i)] |= kSkipVertex;
      return f;
    };
    fine_flags = stage_flags(data);
    coarse_flags = o.coarse_stages > 0 ? stage_flags(coarse) : fine_flags;

    // Coverage term: target vertices, every k-th one above max_data_vertices.
    if (o.coverage_weight > 0) {
      const Index nt = target_.num_vertices();
      const Index stride =
          o.max_data_vertices > 0
              ? std::max<Index>(1, (nt + o.max_data_vertices - 1) / o.max_data_vertices)
              : 1;
      for (Index v = 0; v < nt; v += stride) target_samples.push_back(v);
    }
    solver.analyze(base);
    ++analyses;
  }

  static SolverOptions solver_options(const RegistrationOptions& o) {
    SolverOptions so;
    so.memory_limit_bytes = o.memory_limit_bytes;
    return so;
  }

  // The local step, by the options' method.
  std::vector<Eigen::Matrix3d> rotations(const Points& positions) const {
    return o.closed_form_rotations ? closed_form_rotations(model, positions, o.parallel)
                                   : fit_rotations(model, positions, o.parallel);
  }

  void factorize(const SparseMatrix& A) {
    solver.factorize(A);
    ++factorizations;
  }

  // One start's state through the stages.
  struct Run {
    Points* P = nullptr;
    int warmup = 0;
    RegistrationStats stats;
    Points hard_rhs;
    Scalar stop_length = 0, freeze_length = 0;
    Points anchor;
    std::vector<int> steady;
    std::vector<std::uint8_t> frozen;
    Correspondences corr;
    int done = 0;
    Matrix rhs, x;  // scratch of an iteration (each start its own: the starts of a stage may run
                    // side by side)
  };

  void factorize_stage(int stage);
  void warm_up(Run& r, bool proximal);
  void iterate(Run& r, const std::vector<std::uint8_t>& members, int count, bool report);
  void finish(Run& r);
  std::vector<RegistrationStats> run(const std::vector<RegistrationStart>& starts,
                                     double shared_seconds);

  const Mesh& source;
  const std::vector<MeshPoint> fixed;
  const Points fixed_targets;
  const RegistrationOptions o;
  const Index n;
  const Scalar scale;
  const ArapModel model;
  const TargetSurface surface;
  const EdgeTopology topo;
  Vector share, coarse_share, d;
  Scalar alpha2 = 0;
  Points fixed_rhs;  ///< alpha^2 S^T f of the fixed points
  std::vector<std::uint8_t> locked, referenced, data, coarse, fine_flags, coarse_flags;
  Index data_count = 0;
  SparseMatrix base;
  std::vector<Index> diag_at;
  std::vector<Index> target_samples;
  CholeskySolver solver;
  std::vector<Run> deferred;  // starts after their stages, waiting for finish_deferred()
  // The on-sheet pass's stiff stage, the same for every start, and the ordering of its free
  // vertices (all the unlocked ones); the averaging pass's solves reuse both (ConsistencyReuse).
  mutable OnSheetCache on_sheet_cache;
  mutable SharedAnalysis unlocked_analysis;
  int analyses = 0, factorizations = 0;
};

// `count` iterations of one start in the current stage (whose factor the solver holds).
void RegistrationSystem::Impl::iterate(Run& r, const std::vector<std::uint8_t>& members, int count,
                                       bool report) {
  Matrix& rhs = r.rhs;
  Matrix& x = r.x;
  const Triangles& F = source.faces();
  RegistrationStats& stats = r.stats;
  Points& positions = *r.P;
  const bool freezing = o.freeze_iterations > 0 && o.coverage_weight <= 0;
  for (int k = 0; k < count; ++k) {
    Timer it, part;
    const Points normals = vertex_normals(positions, F);
    // Frozen: steady, and neither it nor a neighbour has moved since its pair was computed.
    const bool freeze_now = freezing && r.done > 0;
    if (freeze_now)
      r.frozen = frozen_vertices(model.W, members, r.corr.hits, r.steady, positions, r.anchor,
                                 r.freeze_length, o.freeze_iterations);
    std::vector<std::uint8_t> query_flags = members;
    if (freeze_now)
      for (Index i = 0; i < n; ++i)
        if (r.frozen[static_cast<std::size_t>(i)])
          query_flags[static_cast<std::size_t>(i)] |= kSkipVertex;
    Correspondences next =
        find_correspondences(surface, positions, normals, o.correspondences, query_flags,
                             o.parallel, r.done > 0 ? &r.corr : nullptr);
    for (Index i = 0; i < n; ++i) {
      const std::size_t si = static_cast<std::size_t>(i);
      if (freeze_now && r.frozen[si]) {  // the last pair, as it was
        next.hits[si] = r.corr.hits[si];
        next.accepted[si] = r.corr.accepted[si];
        next.targets.row(i) = r.corr.targets.row(i);
        ++stats.frozen_pairs;
        continue;
      }
      if (members[si] & kSkipVertex) {
        if (freezing) r.anchor.row(i) = positions.row(i);
        continue;
      }
      ++stats.queries;
      if (freezing) {
        const bool same =
            r.done > 0 && r.corr.hits[si].found() && next.hits[si].found() &&
            r.corr.hits[si].face == next.hits[si].face &&
            (positions.row(i) - r.anchor.row(i)).squaredNorm() < r.freeze_length * r.freeze_length;
        r.steady[si] = same ? r.steady[si] + 1 : 0;
        r.anchor.row(i) = positions.row(i);
      }
    }
    r.corr = std::move(next);
    if (o.coverage_weight > 0) {
      const Mesh current = source.with_vertices(positions);
      const SurfaceIndex current_index(current);
      const CoveragePulls pulls = coverage_pulls(surface, target_samples, current_index, normals,
                                                 o.correspondences, o.parallel);
      const Scalar beta = std::min<Scalar>(o.coverage_weight, 1);
      for (Index i = 0; i < n; ++i) {
        const std::size_t si = static_cast<std::size_t>(i);
        if (pulls.count[si] == 0 || (members[si] & kSkipVertex)) continue;
        const Vec3 pulled = (positions.row(i) + pulls.displacement.row(i)).transpose();
        const Vec3 c = r.corr.targets.row(i).transpose();
        const Vec3 goal = r.corr.accepted[si] ? Vec3((1 - beta) * c + beta * pulled) : pulled;
        r.corr.targets.row(i) = goal.transpose();
      }
    }
    stats.closest_seconds += part.seconds();
    part.reset();
    const std::vector<Eigen::Matrix3d> R = rotations(positions);
    stats.rotation_seconds += part.seconds();
    part.reset();
    rhs = arap_rhs(model, R, o.parallel);
    rhs += r.hard_rhs;
    rhs += d.asDiagonal() * r.corr.targets;
    stats.rhs_seconds += part.seconds();
    part.reset();
    solver.solve(rhs, x);
    Scalar moved = 0;  // the largest displacement of this iteration
    for (Index i = 0; i < n; ++i)
      moved = std::max(moved, (x.row(i) - positions.row(i)).squaredNorm());
    moved = std::sqrt(moved);
    positions = x;
    stats.solve_seconds += part.seconds();
    stats.iteration_seconds.push_back(it.seconds());
    ++r.done;
    if (report) report_progress(o.progress, "register", r.done, o.iterations);
    // Converged within this stage: the remaining iterations would move nothing that matters.
    if (o.stop_displacement > 0 && moved <= r.stop_length) {
      stats.stopped_early += count - 1 - k;
      break;
    }
  }
}

// The numeric factorization of stage `stage`'s matrix W + hard + lambda_stage diag(share), its
// data weights in d.
void RegistrationSystem::Impl::factorize_stage(int stage) {
  const int stages = o.stages;
  const bool coarse_stage = stage < o.coarse_stages;
  const Scalar ratio = stages > 1 ? static_cast<Scalar>(stage) / (stages - 1) : 1;
  const Scalar lambda =
      o.data_weight_start * std::pow(o.data_weight_end / o.data_weight_start, ratio);
  d = lambda * (coarse_stage ? coarse_share : share);
  SparseMatrix A = base;
  for (Index i = 0; i < n; ++i) A.valuePtr()[diag_at[static_cast<std::size_t>(i)]] += d[i];
  factorize(A);
}

// One start's warm-up: pure ARAP iterations with the landmarks hard on the solver's factor
// (W + hard; with `proximal`, the first stage's, its data targets the current positions),
// until warmup_stop_displacement or r.warmup iterations.
void RegistrationSystem::Impl::warm_up(Run& r, bool proximal) {
  Points& positions = *r.P;
  Matrix& rhs = r.rhs;
  Matrix& x = r.x;
  Scalar mean_edge = 0;  // of the start: the stop rule's unit
  for (Index e = 0; e < topo.num_edges(); ++e)
    mean_edge += (positions.row(topo.endpoints(e, 0)) - positions.row(topo.endpoints(e, 1))).norm();
  mean_edge = std::max(mean_edge / std::max<Index>(1, topo.num_edges()), 1e-300);
  const Scalar stop = o.warmup_stop_displacement * mean_edge;
  for (int k = 0; k < r.warmup; ++k) {
    const std::vector<Eigen::Matrix3d> R = rotations(positions);
    rhs = arap_rhs(model, R, o.parallel);
    rhs += r.hard_rhs;
    if (proximal) rhs += d.asDiagonal() * positions;
    solver.solve(rhs, x);
    Scalar moved = 0;
    for (Index i = 0; i < n; ++i)
      moved = std::max(moved, (x.row(i) - positions.row(i)).squaredNorm());
    moved = std::sqrt(moved);
    positions = x;
    ++r.stats.warmup_done;
    r.stats.warmup_last_displacement = moved / mean_edge;
    if (stop > 0 && moved <= stop) break;
  }
}

// After the stages: the last pairs' figures, the fold repair, the on-sheet pass and the exact
// fixed points of one start.
void RegistrationSystem::Impl::finish(Run& r) {
  RegistrationStats& stats = r.stats;
  Points& positions = *r.P;
  const bool freezing = o.freeze_iterations > 0 && o.coverage_weight <= 0;
  stats.iterations = r.done;
  // Over the last iteration's pairs, frozen ones included.
  Index accepted = 0;
  Scalar accepted_distance = 0;
  for (std::size_t i = 0; i < r.corr.accepted.size(); ++i)
    if (r.corr.accepted[i]) ++accepted, accepted_distance += r.corr.hits[i].distance;
  stats.mean_distance =
      freezing && accepted > 0 ? accepted_distance / accepted : r.corr.mean_accepted_distance;
  stats.accepted_share = static_cast<Scalar>(accepted) / std::max<Index>(1, data_count);
  stats.rejected_normal = r.corr.rejected_normal;
  stats.rejected_distance = r.corr.rejected_distance;
  stats.rejected_boundary = r.corr.rejected_boundary;

  if (o.repair_folds) {
    Timer fr;
    const FoldRepairResult f = repair_folds(source, topo, model, positions, locked, o.fold_repair);
    stats.folds_before = f.folds_before;
    stats.folds_after = f.folds_after;
    stats.fold_repair_rounds = f.rounds;
    stats.fold_repair_vertices = f.vertices_moved;
    stats.fold_repair_seconds = fr.seconds();
  } else {
    stats.folds_before = stats.folds_after =
        static_cast<Index>(find_folds(source, topo, positions).folded_faces.size());
  }

  if (o.on_sheet_pass) {
    Timer os;
    const OnSheetResult s =
        move_onto_own_sheet(source, topo, surface, positions, &model, locked, o.correspondences,
                            o.on_sheet, o.parallel, &on_sheet_cache, &unlocked_analysis);
    stats.on_sheet_candidates = s.candidates;
    stats.on_sheet_moved = s.moved;
    stats.on_sheet_undone = s.undone;
    stats.on_sheet_mean_move = s.mean_move;
    stats.on_sheet_max_move = s.max_move;
    stats.on_sheet_folds =
        static_cast<Index>(find_folds(source, topo, positions).folded_faces.size());
    stats.on_sheet_seconds = os.seconds();
  }

  // The penalty leaves the fixed points off their targets by ~1e-12 of the mesh size; shift the
  // corners of each by its residual so that it is reproduced to round-off (weights sum to 1).
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const Vec3 residual =
        fixed_targets.row(static_cast<Index>(k)).transpose() - fixed[k].position(positions);
    for (int c = 0; c < (fixed[k].is_vertex() ? 1 : 3); ++c)
      positions.row(fixed[k].vertices[static_cast<std::size_t>(c)]) += residual.transpose();
  }
  if (!positions.allFinite())
    throw NumericalError("register_surface: the registered positions are not finite");
}

std::vector<RegistrationStats> RegistrationSystem::Impl::run(
    const std::vector<RegistrationStart>& starts, double shared_seconds) {
  for (const RegistrationStart& s : starts) {
    if (s.positions == nullptr)
      throw_input_error("RegistrationSystem::register_starts", "", "a start without positions");
    check_positions(source, *s.positions);
  }
  std::vector<Run> runs(starts.size());
  // Shared work (setup, factorizations) is counted in the first start's stats, each start's own
  // work in its own; `own[s]` is start s's wall time outside the shared parts.
  std::vector<double> own(starts.size(), 0);
  const int stages = o.stages;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    Timer own_t;
    Run& r = runs[s];
    r.P = starts[s].positions;
    r.warmup = starts[s].warmup_iterations >= 0 ? starts[s].warmup_iterations : o.warmup_iterations;
    r.stats.stages = stages;
    r.stats.data_vertices = data_count;
    r.stats.coarse_data_vertices = count_of(coarse);
    r.stats.coarse_stages = o.coarse_stages;
    Points& positions = *r.P;
    // The unreferenced vertices stay at their start positions.
    r.hard_rhs = fixed_rhs;
    for (Index i = 0; i < n; ++i)
      if (!referenced[static_cast<std::size_t>(i)]) r.hard_rhs.row(i) += alpha2 * positions.row(i);
    if (o.presmooth_iterations > 0) {
      Points next = positions;
      for (int sweep = 0; sweep < o.presmooth_iterations; ++sweep) {
        for (Index i = 0; i < n; ++i) {
          if (locked[static_cast<std::size_t>(i)]) continue;
          Vec3 sum = Vec3::Zero();
          int count = 0;
          for (SparseMatrix::InnerIterator it(model.W, i); it; ++it)
            if (it.row() != i) sum += positions.row(it.row()).transpose(), ++count;
          if (count > 0) next.row(i) = 0.5 * positions.row(i) + 0.5 * (sum / count).transpose();
        }
        positions.swap(next);
      }
    }
    own[s] += own_t.seconds();
  }
  for (Run& r : runs) {
    r.rhs.resize(n, 3);
    r.x.resize(n, 3);
  }

  // The warm-ups (ARAP with the landmarks alone), all on one factor: W + hard, or, with
  // warmup_shares_stage_factor, the first stage's (made here and kept for the first stage).
  bool warm_on_stage = false;
  for (const Run& r : runs) warm_on_stage = warm_on_stage || r.warmup > 0;
  warm_on_stage = warm_on_stage && o.warmup_shares_stage_factor;
  d.resize(n);
  double factorize_seconds = 0;
  bool warm_factor = false;
  for (std::size_t s = 0; s < runs.size(); ++s) {
    Run& r = runs[s];
    if (r.warmup <= 0) continue;
    Timer wt;
    if (!warm_factor) {
      if (warm_on_stage) {
        factorize_stage(0);
        factorize_seconds += wt.seconds();  // the first stage's: shared, as the others
      } else {
        factorize(base);
        r.stats.factorize_seconds += wt.seconds();
      }
      warm_factor = true;
    }
    Timer own_t;
    warm_up(r, warm_on_stage);
    r.stats.warmup_seconds = wt.seconds();
    own[s] += warm_on_stage ? own_t.seconds() : r.stats.warmup_seconds;
  }

  for (std::size_t s = 0; s < runs.size(); ++s) {
    Timer own_t;
    Run& r = runs[s];
    const Points& positions = *r.P;
    // The stop rule's length: the mean edge length of the start.
    Scalar mean_edge = 0;
    for (Index e = 0; e < topo.num_edges(); ++e)
      mean_edge +=
          (positions.row(topo.endpoints(e, 0)) - positions.row(topo.endpoints(e, 1))).norm();
    mean_edge /= std::max<Index>(1, topo.num_edges());
    r.stop_length = o.stop_displacement * mean_edge;
    // The freeze (off with the coverage term, whose goals are not a pair to reuse): anchor_i is
    // where vertex i was when its pair was last computed (every iteration for a vertex without a
    // data term), steady_i the queries in a row that found the same face within freeze_length.
    r.freeze_length = o.freeze_displacement * mean_edge;
    r.anchor = positions;
    r.steady.assign(static_cast<std::size_t>(n), 0);
    own[s] += own_t.seconds();
  }

  // Stage by stage: one numeric factorization, then every start's iterations of that stage.
  const int per_stage = o.iterations / stages, extra = o.iterations % stages;
  for (int stage = 0; stage < stages; ++stage) {
    if (stage > 0 || !warm_on_stage) {  // else the warm-ups' factor is this stage's
      Timer ft;
      factorize_stage(stage);
      factorize_seconds += ft.seconds();
    }
    const std::vector<std::uint8_t>& members = stage < o.coarse_stages ? coarse_flags : fine_flags;
    const int count = per_stage + (stage < extra ? 1 : 0);
    // The starts' iterations of a stage are independent (each its own state and scratch, the
    // factor only read): with `parallel` they run side by side, so that one start's serial parts
    // (the solve, the normals) overlap the other's parallel ones; the same results either way.
    const bool side_by_side = o.parallel && runs.size() > 1;
    auto one = [&](std::size_t s) {
      Timer own_t;
      iterate(runs[s], members, count, !side_by_side || s == 0);
      own[s] += own_t.seconds();
    };
    if (side_by_side) {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, runs.size(), 1),
          [&](const tbb::blocked_range<std::size_t>& b) {
            for (std::size_t s = b.begin(); s < b.end(); ++s) one(s);
          },
          tbb::simple_partitioner());
    } else {
      for (std::size_t s = 0; s < runs.size(); ++s) one(s);
    }
  }
  for (std::size_t s = 0; s < runs.size(); ++s) {
    if (starts[s].defer_finish) continue;
    Timer own_t;
    finish(runs[s]);
    own[s] += own_t.seconds();
  }

  std::vector<RegistrationStats> stats;
  stats.reserve(runs.size());
  for (std::size_t s = 0; s < runs.size(); ++s) {
    RegistrationStats& st = runs[s].stats;
    if (s == 0) {
      st.setup_seconds = shared_seconds + factorize_seconds;
      st.factorize_seconds += factorize_seconds;
    }
    st.seconds = own[s] + (s == 0 ? shared_seconds + factorize_seconds : 0);
    stats.push_back(st);
    if (starts[s].defer_finish) {
      runs[s].P = nullptr;  // the caller's object may move; finish_deferred() is told where
      runs[s].rhs.resize(0, 3);
      runs[s].x.resize(0, 3);
      deferred.push_back(std::move(runs[s]));
    }
  }
  return stats;
}

RegistrationSystem::RegistrationSystem(const Mesh& source, const Mesh& target,
                                       const SurfaceIndex& target_index,
                                       const std::vector<MeshPoint>& fixed,
                                       const Points& fixed_targets,
                                       const RegistrationOptions& options) {
  Timer setup;
  check_faces(source, target);
  check_fixed(source, fixed, fixed_targets);
  impl_ = std::make_unique<Impl>(source, target, target_index, fixed, fixed_targets, options);
  setup_seconds_ = setup.seconds();
}

RegistrationSystem::~RegistrationSystem() = default;
RegistrationSystem::RegistrationSystem(RegistrationSystem&&) noexcept = default;
RegistrationSystem& RegistrationSystem::operator=(RegistrationSystem&&) noexcept = default;

std::vector<RegistrationStats> RegistrationSystem::register_starts(
    const std::vector<RegistrationStart>& starts) {
  if (!impl_) throw UsageError("RegistrationSystem: used after a move");
  std::vector<RegistrationStats> stats = impl_->run(starts, setup_seconds_);
  if (!starts.empty()) setup_seconds_ = 0;  // counted once, in the first start's stats
  return stats;
}

RegistrationStats RegistrationSystem::register_start(Points& positions) {
  return std::move(register_starts({{&positions, -1}}).front());
}

RegistrationStats RegistrationSystem::finish_deferred(int index, Points& positions) {
  if (!impl_) throw UsageError("RegistrationSystem: used after a move");
  std::vector<Impl::Run>& waiting = impl_->deferred;
  if (index < 0 || index >= static_cast<int>(waiting.size()))
    throw UsageError("RegistrationSystem::finish_deferred: no deferred start " +
                     std::to_string(index) + " (" + std::to_string(waiting.size()) + " waiting)");
  check_positions(impl_->source, positions);
  const auto it = waiting.begin() + index;
  Impl::Run r = std::move(*it);
  waiting.erase(it);
  r.P = &positions;
  Timer t;
  impl_->finish(r);
  r.stats.seconds += t.seconds();
  return std::move(r.stats);
}

void RegistrationSystem::discard_deferred() {
  if (impl_) impl_->deferred.clear();
}

int RegistrationSystem::deferred() const {
  return impl_ ? static_cast<int>(impl_->deferred.size()) : 0;
}

UntangleResult RegistrationSystem::untangle(Points& positions,
                                            const std::vector<Index>* centroid_faces,
                                            UntangleMeasure* measure) const {
  if (!impl_) throw UsageError("RegistrationSystem: used after a move");
  const Impl& m = *impl_;
  check_positions(m.source, positions);
  UntangleOptions uo = m.o.untangle;
  uo.parallel = m.o.parallel;
  uo.on_sheet_pass = m.o.on_sheet_pass;
  uo.on_sheet = m.o.on_sheet;
  uo.repair_folds = m.o.repair_folds;
  uo.fold_repair = m.o.fold_repair;
  return untangle_flipped_regions(m.source, m.topo, m.surface, m.model, positions, m.locked,
                                  m.o.correspondences, uo, centroid_faces, measure);
}

RelaxResult RegistrationSystem::relax(Points& positions,
                                      const std::vector<Index>* centroid_faces) const {
  if (!impl_) throw UsageError("RegistrationSystem: used after a move");
  const Impl& m = *impl_;
  check_positions(m.source, positions);
  return relax_flipped_faces(m.source, m.topo, m.surface, m.model, positions, m.locked, m.o.relax,
                             centroid_faces);
}

ReembedResult RegistrationSystem::reembed(Points& positions,
                                          const std::vector<Index>* centroid_faces) const {
  if (!impl_) throw UsageError("RegistrationSystem: used after a move");
  const Impl& m = *impl_;
  check_positions(m.source, positions);
  ReembedOptions eo = m.o.reembed;
  eo.parallel = m.o.parallel;
  return reembed_flipped_regions(m.source, m.topo, m.surface, m.model, positions, m.locked, eo,
                                 centroid_faces);
}

PolishResult RegistrationSystem::polish(Points& positions,
                                        const std::vector<Index>* centroid_faces) const {
  if (!impl_) throw UsageError("RegistrationSystem: used after a move");
  const Impl& m = *impl_;
  check_positions(m.source, positions);
  return polish_flips_and_folds(m.source, m.topo, m.surface, positions, m.locked, m.o.polish,
                                centroid_faces);
}

ConsistencyResult RegistrationSystem::make_consistent(
    Points& positions, const std::vector<SurfacePoint>& inverse,
    const std::vector<Index>* centroid_faces) const {
  return consistent(positions, inverse, 0, centroid_faces);
}

ConsistencyResult RegistrationSystem::average_with(Points& positions,
                                                   const std::vector<SurfacePoint>& inverse,
                                                   const std::vector<Index>* centroid_faces) const {
  if (!impl_) throw UsageError("RegistrationSystem: used after a move");
  return consistent(positions, inverse, impl_->o.average_weight, centroid_faces);
}

ConsistencyResult RegistrationSystem::consistent(Points& positions,
                                                 const std::vector<SurfacePoint>& inverse,
                                                 Scalar average,
                                                 const std::vector<Index>* centroid_faces) const {
  if (!impl_) throw UsageError("RegistrationSystem: used after a move");
  const Impl& m = *impl_;
  check_positions(m.source, positions);
  ConsistencyOptions co = m.o.consistency;
  co.parallel = m.o.parallel;
  co.repair_folds = co.repair_folds && m.o.repair_folds;
  co.fold_repair = m.o.fold_repair;
  co.on_sheet_pass = co.on_sheet_pass && m.o.on_sheet_pass;
  co.on_sheet = m.o.on_sheet;
  co.average = average;
  const ConsistencyReuse reuse{&m.unlocked_analysis, &m.on_sheet_cache};
  return lsmap::make_consistent(m.source, m.topo, m.surface, m.model, positions, m.locked, inverse,
                                m.o.correspondences, co, centroid_faces, &reuse);
}

int RegistrationSystem::analyses() const { return impl_ ? impl_->analyses : 0; }
int RegistrationSystem::factorizations() const { return impl_ ? impl_->factorizations : 0; }
int RegistrationSystem::on_sheet_factorizations() const {
  return impl_ ? impl_->on_sheet_cache.factorizations : 0;
}
const RegistrationOptions& RegistrationSystem::options() const {
  if (!impl_) throw UsageError("RegistrationSystem: used after a move");
  return impl_->o;
}

RegistrationStats register_surface(const Mesh& source, const Mesh& target,
                                   const SurfaceIndex& target_index,
                                   const std::vector<MeshPoint>& fixed, const Points& fixed_targets,
                                   Points& positions, const RegistrationOptions& options) {
  Timer total;
  check_faces(source, target);
  check_positions(source, positions);
  check_fixed(source, fixed, fixed_targets);
  RegistrationSystem system(source, target, target_index, fixed, fixed_targets, options);
  RegistrationStats stats = system.register_start(positions);
  if (system.options().untangle_regions) {
    Timer ut;
    const UntangleResult u = system.untangle(positions);
    stats.untangle = u;
    stats.untangle_seconds = ut.seconds();
  }
  stats.seconds = total.seconds();
  return stats;
}

}  // namespace lsmap
