#include "lsmap/register/registration.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lsmap/core/error.h"
#include "lsmap/core/timer.h"
#include "lsmap/laplacian/laplacian.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/solve/cholesky.h"

namespace lsmap {

RegistrationOptions RegistrationOptions::resolved() const {
  RegistrationOptions o = *this;
  if (o.iterations <= 0) o.iterations = kDefaultRegistrationIterations;
  if (o.stages <= 0) o.stages = kDefaultRegistrationStages;
  o.stages = std::min(o.stages, o.iterations);
  if (o.data_weight_start <= 0) o.data_weight_start = kDefaultDataWeightStart;
  if (o.data_weight_end <= 0) o.data_weight_end = kDefaultDataWeightEnd;
  if (o.constraint_weight <= 0) o.constraint_weight = 1e12;
  o.fold_repair.parallel = o.parallel;
  return o;
}

namespace {

void validate(const Mesh& source, const Mesh& target, const std::vector<MeshPoint>& fixed,
              const Points& fixed_targets, const Points& positions) {
  const std::string where = "register_surface";
  if (source.num_faces() == 0)
    throw_input_error(source.source(), "", where + ": the source mesh has no faces");
  if (target.num_faces() == 0)
    throw_input_error(target.source(), "", where + ": the target mesh has no faces");
  if (positions.rows() != source.num_vertices())
    throw_input_error(where, "",
                      "expected one position per source vertex (" +
                          std::to_string(source.num_vertices()) + "), got " +
                          std::to_string(positions.rows()));
  if (!positions.allFinite()) throw_input_error(where, "", "expected finite positions");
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

}  // namespace

RegistrationStats register_surface(const Mesh& source, const Mesh& target,
                                   const SurfaceIndex& target_index,
                                   const std::vector<MeshPoint>& fixed, const Points& fixed_targets,
                                   Points& positions, const RegistrationOptions& given) {
  Timer total;
  validate(source, target, fixed, fixed_targets, positions);
  const RegistrationOptions o = given.resolved();
  RegistrationStats stats;
  stats.stages = o.stages;
  Timer setup;
  const Index n = source.num_vertices();
  const Triangles& F = source.faces();

  const Scalar scale =
      o.rest_scale > 0 ? o.rest_scale : std::sqrt(target.area() / std::max(source.area(), 1e-300));
  const ArapModel model =
      make_arap_model(source, std::isfinite(scale) && scale > 0 ? scale : 1, o.weights);
  const bool flip =
      signed_volume6(source.vertices(), F) * signed_volume6(target.vertices(), target.faces()) < 0;
  const TargetSurface surface(target, target_index, flip);

  // Data weights: the source's vertex areas as shares of the total.
  Vector share = vertex_areas(source);
  share /= std::max(share.sum(), 1e-300);

  // Hard rows: the fixed points (alpha^2 S^T S) and the unreferenced vertices (pinned).
  Scalar mean_diag = 0;
  for (Index i = 0; i < n; ++i) mean_diag += model.W.coeff(i, i);
  mean_diag = std::max(mean_diag / n, 1e-300);
  const Scalar alpha2 = o.constraint_weight * mean_diag;
  std::vector<Triplet> t;
  t.reserve(static_cast<std::size_t>(n + 9 * fixed.size()));
  Points hard_rhs = Points::Zero(n, 3);
  std::vector<std::uint8_t> locked(static_cast<std::size_t>(n), 0);
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const MeshPoint& p = fixed[k];
    const int corners = p.is_vertex() ? 1 : 3;
    for (int a = 0; a < corners; ++a) {
      const Index va = p.vertices[static_cast<std::size_t>(a)];
      locked[static_cast<std::size_t>(va)] = 1;
      hard_rhs.row(va) += alpha2 * p.weights[a] * fixed_targets.row(static_cast<Index>(k));
      for (int b = 0; b < corners; ++b)
        t.emplace_back(va, p.vertices[static_cast<std::size_t>(b)],
                       alpha2 * p.weights[a] * p.weights[b]);
    }
  }
  std::vector<std::uint8_t> referenced(static_cast<std::size_t>(n), 0);
  for (Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) referenced[static_cast<std::size_t>(F(f, c))] = 1;
  for (Index i = 0; i < n; ++i) {
    t.emplace_back(i, i, 0.0);  // every diagonal entry in the pattern
    if (!referenced[static_cast<std::size_t>(i)]) {
      t.emplace_back(i, i, alpha2);
      hard_rhs.row(i) += alpha2 * positions.row(i);
      locked[static_cast<std::size_t>(i)] = 1;
      share[i] = 0;
    }
  }
  SparseMatrix hard(n, n);
  hard.setFromTriplets(t.begin(), t.end());
  SparseMatrix base = model.W + hard;
  base.makeCompressed();
  // Where each diagonal entry sits in base's value array, to add the stage's data weights.
  std::vector<Index> diag_at(static_cast<std::size_t>(n), -1);
  for (Index j = 0; j < n; ++j)
    for (Index k = base.outerIndexPtr()[j]; k < base.outerIndexPtr()[j + 1]; ++k)
      if (base.innerIndexPtr()[k] == j) diag_at[static_cast<std::size_t>(j)] = k;

  // Correspondence flags: the hard vertices have no data term; source boundary vertices may
  // land on the target's boundary.
  const EdgeTopology topo = edges(source);
  std::vector<std::uint8_t> flags(static_cast<std::size_t>(n), 0);
  for (Index i = 0; i < n; ++i)
    if (locked[static_cast<std::size_t>(i)]) flags[static_cast<std::size_t>(i)] = kSkipVertex;
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.face_count[e] != 2)
      for (int c = 0; c < 2; ++c) flags[static_cast<std::size_t>(topo.endpoints(e, c))] |= kMayHitBoundary;

  SolverOptions so;
  so.memory_limit_bytes = o.memory_limit_bytes;
  CholeskySolver solver(so);
  solver.analyze(base);
  stats.setup_seconds += setup.seconds();

  const int per_stage = o.iterations / o.stages, extra = o.iterations % o.stages;
  Matrix rhs(n, 3), x(n, 3);
  Vector d(n);
  int done = 0;
  Correspondences corr;
  for (int stage = 0; stage < o.stages; ++stage) {
    Timer ft;
    const Scalar ratio = o.stages > 1 ? static_cast<Scalar>(stage) / (o.stages - 1) : 1;
    const Scalar lambda =
        o.data_weight_start * std::pow(o.data_weight_end / o.data_weight_start, ratio);
    d = lambda * share;
    SparseMatrix A = base;
    for (Index i = 0; i < n; ++i) A.valuePtr()[diag_at[static_cast<std::size_t>(i)]] += d[i];
    solver.factorize(A);
    stats.factorize_seconds += ft.seconds();
    stats.setup_seconds += ft.seconds();
    const int count = per_stage + (stage < extra ? 1 : 0);
    for (int k = 0; k < count; ++k) {
      Timer it;
      const Points normals = vertex_normals(positions, F);
      corr =
          find_correspondences(surface, positions, normals, o.correspondences, flags, o.parallel);
      const std::vector<Eigen::Matrix3d> R = fit_rotations(model, positions, o.parallel);
      rhs = arap_rhs(model, R, o.parallel);
      rhs += hard_rhs;
      rhs += d.asDiagonal() * corr.targets;
      solver.solve(rhs, x);
      positions = x;
      stats.iteration_seconds.push_back(it.seconds());
      ++done;
      report_progress(o.progress, "register", done, o.iterations);
    }
  }
  stats.iterations = done;
  stats.mean_distance = corr.mean_accepted_distance;
  Index accepted = 0;
  for (std::uint8_t a : corr.accepted) accepted += a;
  stats.accepted_share = static_cast<Scalar>(accepted) / n;
  stats.rejected_normal = corr.rejected_normal;
  stats.rejected_distance = corr.rejected_distance;
  stats.rejected_boundary = corr.rejected_boundary;

  if (o.repair_folds) {
    Timer fr;
    const FoldRepairResult r = repair_folds(source, topo, model, positions, locked, o.fold_repair);
    stats.folds_before = r.folds_before;
    stats.folds_after = r.folds_after;
    stats.fold_repair_rounds = r.rounds;
    stats.fold_repair_vertices = r.vertices_moved;
    stats.fold_repair_seconds = fr.seconds();
  } else {
    stats.folds_before = stats.folds_after =
        static_cast<Index>(find_folds(source, topo, positions).folded_faces.size());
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
  stats.seconds = total.seconds();
  return stats;
}

}  // namespace lsmap
