#include "lsmap/pipeline/surface_mapper.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>

#include "lsmap/core/error.h"
#include "lsmap/core/parallel.h"
#include "lsmap/core/threads.h"
#include "lsmap/core/timer.h"
#include "lsmap/enrich/voronoi.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/metrics/approximation.h"
#include "lsmap/metrics/map_metrics.h"
#include "lsmap/metrics/quality.h"
#include "lsmap/pairing/mapping_side.h"
#include "lsmap/pairing/pair_guard.h"
#include "lsmap/pairing/symmetric_sorting.h"
#include "lsmap/pipeline/mapped_metrics.h"
#include "lsmap/pipeline/normalization.h"
#include "lsmap/register/consistency.h"
#include "lsmap/register/registration.h"
#include "lsmap/register/similarity.h"

namespace lsmap {

MapMode parse_map_mode(const std::string& name) {
  if (name == "paper") return MapMode::paper;
  if (name == "fast") return MapMode::fast;
  throw UsageError("unknown mode '" + name + "'; expected paper or fast");
}

std::string to_string(MapMode mode) { return mode == MapMode::paper ? "paper" : "fast"; }

RegisterMode parse_register_mode(const std::string& name) {
  if (name == "none") return RegisterMode::none;
  if (name == "arap") return RegisterMode::arap;
  throw UsageError("unknown registration '" + name + "'; expected none or arap");
}

std::string to_string(RegisterMode mode) {
  switch (mode) {
    case RegisterMode::none:
      return "none";
    case RegisterMode::arap:
      return "arap";
    default:
      return "by_mode";
  }
}

RegisterStart parse_register_start(const std::string& name) {
  if (name == "landmarks") return RegisterStart::landmarks;
  if (name == "enriched") return RegisterStart::enriched;
  if (name == "aligned") return RegisterStart::aligned;
  if (name == "best") return RegisterStart::best;
  throw UsageError("unknown registration start '" + name +
                   "'; expected landmarks, enriched, aligned or best");
}

std::string to_string(RegisterStart start) {
  switch (start) {
    case RegisterStart::landmarks:
      return "landmarks";
    case RegisterStart::enriched:
      return "enriched";
    case RegisterStart::aligned:
      return "aligned";
    case RegisterStart::best:
      return "best";
    default:
      return "by_mode";
  }
}

MapOptions MapOptions::resolved() const {
  MapOptions o = *this;
  const bool paper = mode == MapMode::paper;
  if (o.batch <= 0) o.batch = paper ? 1 : 256;
  if (o.block_columns <= 0) o.block_columns = paper ? 1 : 32;
  if (o.refine_steps < 0) o.refine_steps = paper ? 0 : 1;
  if (o.group_separation < 0) o.group_separation = paper ? 0 : 4;
  if (o.distance_ratio < 0) o.distance_ratio = paper ? 0 : 2;
  if (o.register_mode == RegisterMode::by_mode) {
    o.register_mode = paper ? RegisterMode::none : RegisterMode::arap;
  }
  if (o.register_start == RegisterStart::by_mode) o.register_start = kDefaultRegisterStart;
  if (o.guard_tolerance < 0) o.guard_tolerance = paper ? 0 : kDefaultGuardTolerance;
  if (o.iterations < 0) throw UsageError("iterations must be >= 0");
  return o;
}

namespace {

// Fast mode runs both meshes' CHOLMOD calls side by side: each gets half the
// cores for its BLAS, so the two never oversubscribe the machine (on 2 cores,
// 1 BLAS thread each). Paper mode runs in sequence with all of them.
int blas_share(bool parallel) {
  const int cores = tbb::this_task_arena::max_concurrency();
  return parallel ? std::max(1, cores / 2) : cores;
}

// The fixed points' positions on `mesh` (rows in the order of `fixed`).
Points fixed_positions(const Mesh& mesh, const std::vector<MeshPoint>& fixed) {
  Points p(static_cast<Index>(fixed.size()), 3);
  for (std::size_t k = 0; k < fixed.size(); ++k)
    p.row(static_cast<Index>(k)) = fixed[k].position(mesh.vertices()).transpose();
  return p;
}

// The similarity that takes the fixed points of `mesh` closest to their targets, the `aligned`
// start's (RegisterStart); none when they do not determine one (fewer than 3, or collinear).
std::optional<Similarity> fixed_points_similarity(const Mesh& mesh,
                                                  const std::vector<MeshPoint>& fixed,
                                                  const Points& targets) {
  try {
    return fit_similarity(fixed_positions(mesh, fixed), targets);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

// for_both_sides that adds each side's elapsed seconds to busy[side].
template <class F>
void timed_both_sides(bool parallel, std::array<double, 2>& busy, F&& work) {
  for_both_sides(parallel, [&](Side i) {
    Timer t;
    work(i);
    busy[side_index(i)] += t.seconds();
  });
}

// The landmark's point on side `s`'s mesh (src on M1, dst on M2).
const MeshPoint& point_on(const LandmarkPair& p, Side s) { return s == Side::m1 ? p.src : p.dst; }

// The similarity taking M1's landmark positions to M2's (issue 12: the
// pre-alignment), or nothing when the landmarks do not determine one (fewer
// than 3, or collinear: fit_similarity says so with an InputError).
bool fit_alignment(const Mesh& m1, const Mesh& m2, const Landmarks& landmarks, Similarity& out) {
  if (landmarks.size() < 3) return false;
  Points from(static_cast<Index>(landmarks.size()), 3), to(from.rows(), 3);
  for (size_t i = 0; i < landmarks.size(); ++i) {
    from.row(static_cast<Index>(i)) = landmarks[i].src.position(m1.vertices()).transpose();
    to.row(static_cast<Index>(i)) = landmarks[i].dst.position(m2.vertices()).transpose();
  }
  try {
    out = fit_similarity(from, to);
  } catch (const InputError&) {
    return false;  // collinear or coincident landmarks: no alignment, not a failed map
  }
  return true;
}

}  // namespace

struct SurfaceMapper::Impl {
  MapOptions options;
  std::unique_ptr<UnitMeshes> unit;  // the meshes everything below computes on
  MappingSides sides;
  Landmarks landmarks;
  std::vector<VertexPair> added;
  std::vector<Index> per_iteration;
  std::vector<SortingStats> sorting;
  Sides<Index> last_candidates{{0, 0}};
  Similarity alignment;
  bool aligned = false;
  std::unique_ptr<PairGuard> guard;  // null when options.guard_tolerance is 0
  // Per side: the constraints that stay hard in the registration (the
  // landmarks, then the pinned vertices: the first rows of the system).
  Sides<Index> hard_constraints{{0, 0}};
  bool registered = false;
  Sides<SideRegistration> registration;
  // Per side: the landmarks-only M' (the first solve), a registration start.
  Sides<Points> landmarks_only;
  // Per side, after register_sides() and until the next iterate(): the final M''s closest
  // points on the other mesh and its flipped share, as the registration measured them (so
  // result() does not query them again); empty / negative: not known.
  Sides<std::vector<SurfacePoint>> mapped_hits;
  Sides<Scalar> mapped_flipped{{-1, -1}};
  PhaseTimes times;
  Timer lifetime;
  int iterations = 0;

  bool parallel() const { return options.mode == MapMode::fast; }
};

SurfaceMapper::SurfaceMapper(const Mesh& m1, const Mesh& m2, const Landmarks& landmarks,
                             const MapOptions& options,
                             const std::array<std::vector<Index>, 2>& pin_vertices)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = options.resolved();
  s.landmarks = landmarks;
  if (landmarks.empty()) throw InputError("landmarks: none given; expected at least one pair");
  for (const Mesh* m : {&m1, &m2}) {
    if (m->num_faces() == 0) {
      throw_input_error(m->source(), "", "mesh has no faces; expected a triangle mesh");
    }
  }
  // Computed in unit frames (issue 15: any finite scale), scaled back in result().
  s.unit = std::make_unique<UnitMeshes>(m1, m2);
  const Sides<const Mesh*> meshes{{&s.unit->mesh(Side::m1), &s.unit->mesh(Side::m2)}};
  s.aligned = fit_alignment(*meshes[Side::m1], *meshes[Side::m2], landmarks, s.alignment);
  const ScopedBlasThreads blas(blas_share(s.parallel()));
  LsMeshOptions ls;
  ls.laplacian = s.options.laplacian;
  ls.alpha = s.options.alpha;
  ls.solver.memory_limit_bytes = s.options.memory_limit_bytes;

  Timer t;
  report_progress(s.options.progress, "setup", 0, 2);
  timed_both_sides(s.parallel(), s.times.side.setup,
                   [&](Side i) { s.sides[i] = make_mapping_side(*meshes[i], ls); });
  s.times.setup += t.seconds();
  if (s.options.guard_tolerance > 0 && s.options.iterations > 0) {
    Timer tg;
    PairGuardOptions guard;
    guard.tolerance = s.options.guard_tolerance;
    guard.parallel = s.parallel();
    s.guard = std::make_unique<PairGuard>(*meshes[Side::m1], *meshes[Side::m2], landmarks, guard);
    s.times.guard = tg.seconds();
  }

  // Meshes with one face array (poses of one mesh) have one matrix pattern:
  // the second side copies the first side's METIS analysis (issue 16, item 3).
  const bool same_connectivity = m1.num_vertices() == m2.num_vertices() &&
                                 m1.num_faces() == m2.num_faces() && m1.faces() == m2.faces();
  SharedAnalysis shared_analysis;
  // Landmark constraints: M1 at src, aimed at dst on M2; M2 the reverse.
  auto constrain = [&](Side i) {
    MappingSide& x = s.sides[i];
    const Mesh& there = *meshes[other(i)];
    std::vector<MeshPoint> points;
    std::vector<Vec3> targets;
    for (const LandmarkPair& p : landmarks) {
      const MeshPoint& here = point_on(p, i);
      points.push_back(here);
      targets.push_back(point_on(p, other(i)).position(there.vertices()));
      x.mark_constrained(here);
    }
    // Pinned vertices (unreferenced ones, and components the caller keeps in place).
    std::vector<Index> pins = unreferenced_vertices(*x.mesh);
    const std::vector<Index>& kept = pin_vertices[side_index(i)];
    pins.insert(pins.end(), kept.begin(), kept.end());
    std::sort(pins.begin(), pins.end());
    pins.erase(std::unique(pins.begin(), pins.end()), pins.end());
    for (Index v : pins) {
      if (x.constrained[static_cast<size_t>(v)]) continue;
      points.push_back(MeshPoint::at_vertex(v));
      targets.push_back(x.mesh->vertex(v));
      x.constrained[static_cast<size_t>(v)] = 1;
      ++x.pinned;
    }
    s.hard_constraints[i] = static_cast<Index>(points.size());
    x.targets.resize(static_cast<Index>(targets.size()), 3);
    for (size_t j = 0; j < targets.size(); ++j)
      x.targets.row(static_cast<Index>(j)) = targets[j].transpose();
    Timer tf;
    x.system->set_constraints(std::move(points), same_connectivity ? &shared_analysis : nullptr);
    s.times.factorize[side_index(i)] = tf.seconds();
  };
  report_progress(s.options.progress, "factorize", 0, 2);
  t.reset();
  timed_both_sides(s.parallel(), s.times.side.constrain, constrain);
  s.times.constrain = t.seconds();

  t.reset();
  timed_both_sides(s.parallel(), s.times.side.solve, [&](Side i) {
    MappingSide& x = s.sides[i];
    x.mapped = x.system->solve(x.targets);
    s.landmarks_only[i] = x.mapped;
  });
  s.times.solve += t.seconds();
  s.per_iteration.push_back(static_cast<Index>(landmarks.size()));
}

SurfaceMapper::~SurfaceMapper() = default;

void SurfaceMapper::iterate() {
  Impl& s = *impl_;
  for (Side i : kSides) {  // the registration's measures are of the M' before this iteration
    s.mapped_hits[i].clear();
    s.mapped_flipped[i] = -1;
  }
  VoronoiOptions vo;
  vo.distance = s.options.distance;
  vo.block_columns = s.options.block_columns;
  vo.parallel = s.parallel();
  vo.group_separation = s.options.group_separation;
  const ScopedBlasThreads blas(blas_share(s.parallel()));

  Timer t;
  if (s.parallel() && s.iterations > 0) {
    // The updates of the last iteration left simplicial factors; the field
    // solves below are much faster on fresh supernodal ones.
    timed_both_sides(true, s.times.side.refactorize,
                     [&](Side i) { s.sides[i].system->refactorize(); });
    s.times.refactorize += t.seconds();
    t.reset();
  }
  report_progress(s.options.progress, "enrich", s.iterations, s.options.iterations);
  Sides<std::vector<Index>> candidates;
  timed_both_sides(s.parallel(), s.times.side.enrich, [&](Side i) {
    const MappingSide& x = s.sides[i];
    const VoronoiDiagram d = voronoi_diagram(*x.system, vo);
    candidates[i] = enrichment_candidates(d, x.system->constraints(), x.mesh->num_vertices());
  });
  s.times.enrich += t.seconds();
  for (Side i : kSides) s.last_candidates[i] = static_cast<Index>(candidates[i].size());

  t.reset();
  SortingOptions so;
  so.batch = s.options.batch;
  so.parallel = s.parallel();
  so.separation = s.options.separation;
  so.distance_ratio = s.options.distance_ratio;
  so.guard = s.guard.get();
  so.progress = s.options.progress;
  s.sorting.push_back(symmetric_sorting(s.sides, candidates, s.added, so));
  s.times.pair += t.seconds();
  for (std::size_t k = 0; k < 2; ++k)
    s.times.side.pair[k] += s.sorting.back().side_solve_seconds[k];

  // Final solve of the iteration, refined against the true matrices (updates drift).
  if (s.options.refine_steps > 0) {
    t.reset();
    timed_both_sides(s.parallel(), s.times.side.solve, [&](Side i) {
      MappingSide& x = s.sides[i];
      x.mapped = x.system->solve(x.targets, s.options.refine_steps);
    });
    s.times.solve += t.seconds();
  }
  ++s.iterations;
  s.per_iteration.push_back(static_cast<Index>(s.landmarks.size() + s.added.size()));
}

void SurfaceMapper::register_sides() {
  Impl& s = *impl_;
  report_progress(s.options.progress, "register", 0, 2);
  RegistrationOptions ro = s.options.registration;
  ro.parallel = s.parallel();
  ro.memory_limit_bytes = s.options.memory_limit_bytes;
  ro.progress = s.options.progress;
  const ScopedBlasThreads blas(blas_share(s.parallel()));
  const RegisterStart start = s.options.register_start;
  Timer t;

  // One registration of one side from one start, as the keep rule judged it.
  struct Outcome {
    RegisterStart start = RegisterStart::landmarks;
    RegistrationStats stats;
    Points moved;
    Scalar error = 0, flipped = 0;
    bool accepted = false;
    std::vector<SurfacePoint> hits;  ///< moved's closest points on the other mesh (measure)
    std::vector<Index> faces;        ///< its faces' centroids' closest faces there (measure)
  };
  // Per side: what a try needs, and the tries so far. The tries of a side share one
  // RegistrationSystem (model, hard rows, analysis and a factorization per stage: none of
  // them depends on the start), made by the first try and kept for the retry.
  struct SideWork {
    std::vector<MeshPoint> fixed;
    Points fixed_targets;
    Scalar flipped_bound = 0, error_bound = 0;
    /// The keep rule's error limit: the better least-squares map's error, or
    /// kMaxRegisteredApproximationError where that is larger.
    Scalar error_limit() const { return std::max(error_bound, kMaxRegisteredApproximationError); }
    /// The keep rule (SideRegistration): folds no more than either least-squares map, and lies
    /// on the other surface.
    bool keeps(Scalar flipped, Scalar error) const {
      return flipped <= flipped_bound && error <= error_limit();
    }
    std::optional<Similarity> alignment;  ///< of the aligned start; none: it cannot be made
    RegisterStart first = RegisterStart::landmarks;
    std::vector<Outcome> tries;
    std::unique_ptr<RegistrationSystem> system;
    std::vector<SurfacePoint> enriched_hits;  ///< the enriched M''s closest points (measure)
    std::vector<Index> enriched_faces;        ///< its faces' centroids' closest faces (measure)
    std::vector<Index> faces;  ///< the side's M' as it is now (after the choice): measure's faces
  };
  Sides<SideWork> work;
  // The keep rule's figures of one M' (p); its vertices' closest points on the other mesh go
  // to `hits`, for the pair rule's and result()'s dense maps (the same query, made once), its
  // faces' centroids' closest faces to `faces` (flipped_share()'s queries), for remeasure.
  auto measure = [&](Side i, const Points& p, Scalar& error, Scalar& flipped,
                     std::vector<SurfacePoint>& hits, std::vector<Index>& faces) {
    const MappingSide& x = s.sides[i];
    const MappingSide& there = s.sides[other(i)];
    const Mesh m = x.mesh->with_vertices(p);
    hits = there.surface->closest_points(p);
    error = approximation_error(m, *there.mesh, hits).mean;
    centroid_closest_faces(m, *there.surface, faces);
    flipped = flipped_share(m, *there.mesh, faces);
  };
  // measure() of p, given `hits` and `faces` measured at `was`: only the vertices p moved
  // (any bit of a coordinate) and the faces around them are queried again, so the figures are
  // measure()'s own (each query depends on its point alone). The post-passes move a few regions.
  auto remeasure = [&](Side i, const Points& p, const Points& was, Scalar& error, Scalar& flipped,
                       std::vector<SurfacePoint>& hits, std::vector<Index>& faces) {
    const MappingSide& x = s.sides[i];
    const MappingSide& there = s.sides[other(i)];
    const Mesh m = x.mesh->with_vertices(p);
    const Index n = p.rows();
    std::vector<Index> moved;
    for (Index v = 0; v < n; ++v)
      if (std::memcmp(p.row(v).data(), was.row(v).data(), 3 * sizeof(Scalar)) != 0)
        moved.push_back(v);
    if (!moved.empty()) {
      Points q(static_cast<Index>(moved.size()), 3);
      for (std::size_t k = 0; k < moved.size(); ++k) q.row(static_cast<Index>(k)) = p.row(moved[k]);
      const std::vector<SurfacePoint> h = there.surface->closest_points(q);
      for (std::size_t k = 0; k < moved.size(); ++k)
        hits[static_cast<std::size_t>(moved[k])] = h[k];
      std::vector<std::uint8_t> is_moved(static_cast<std::size_t>(n), 0);
      for (Index v : moved) is_moved[static_cast<std::size_t>(v)] = 1;
      const Triangles& F = m.faces();
      std::vector<Index> around;
      for (Index f = 0; f < F.rows(); ++f)
        if (is_moved[static_cast<std::size_t>(F(f, 0))] ||
            is_moved[static_cast<std::size_t>(F(f, 1))] ||
            is_moved[static_cast<std::size_t>(F(f, 2))])
          around.push_back(f);
      centroid_closest_faces(m, *there.surface, faces, &around);
    }
    error = approximation_error(m, *there.mesh, hits).mean;
    flipped = flipped_share(m, *there.mesh, faces);
  };
  // Tries of one side from these starts, registered together (stage by stage on one factor);
  // `defer`: stopped after the stages (RegistrationStart::defer_finish), measured there.
  auto attempt = [&](Side i, const std::vector<RegisterStart>& froms, bool defer) {
    MappingSide& x = s.sides[i];
    const MappingSide& there = s.sides[other(i)];
    SideWork& w = work[i];
    std::vector<Outcome> rs(froms.size());
    std::vector<RegistrationStart> starts;
    for (std::size_t k = 0; k < froms.size(); ++k) {
      Outcome& r = rs[k];
      r.start = froms[k];
      int warmup = -1;  // the options'
      if (r.start == RegisterStart::aligned) {
        // The mesh itself, similarity-fitted; register_surface's warm-up bends it onto the points.
        r.moved = w.alignment->apply(x.mesh->vertices());
        warmup = kAlignedStartWarmup;
      } else {
        r.moved = r.start == RegisterStart::landmarks ? s.landmarks_only[i] : x.mapped;
      }
      RegistrationStart st{&r.moved, warmup};
      st.defer_finish = defer;
      starts.push_back(st);
    }
    std::vector<RegistrationStats> stats = naming_numerical_errors(x.mesh->source(), [&] {
      if (!w.system)
        w.system = std::make_unique<RegistrationSystem>(*x.mesh, *there.mesh, *there.surface,
                                                        w.fixed, w.fixed_targets, ro);
      return w.system->register_starts(starts);
    });
    for (std::size_t k = 0; k < froms.size(); ++k) {
      Outcome& r = rs[k];
      r.stats = std::move(stats[k]);
      measure(i, r.moved, r.error, r.flipped, r.hits, r.faces);
      r.accepted = w.keeps(r.flipped, r.error);
      s.registration[i].tries.push_back(
          {r.start, r.accepted, r.error, r.flipped, r.stats.seconds, 0});
      w.tries.push_back(std::move(r));
    }
  };

  // The planned tries: the start, and for `best` the aligned start too.
  timed_both_sides(s.parallel(), s.times.side.registration, [&](Side i) {
    MappingSide& x = s.sides[i];
    SideWork& w = work[i];
    const Index hard = s.hard_constraints[i];
    const std::vector<MeshPoint>& all = x.system->constraints();
    w.fixed.assign(all.begin(), all.begin() + hard);
    w.fixed_targets = x.targets.topRows(hard);
    SideRegistration& out = s.registration[i];
    out.start = start;
    // Both least-squares maps are measured: the keep rule compares the
    // registered M' with the better of the two, whichever it started from.
    measure(i, x.mapped, out.error_before, out.flipped_before, w.enriched_hits, w.enriched_faces);
    // Early-out: nothing to unfold and already on the surface (kSkipRegistrationError).
    if (out.error_before <= kSkipRegistrationError &&
        out.flipped_before <= kSkipRegistrationFlippedShare) {
      out.skipped = true;
      out.error_landmarks_only = out.error_after = out.error_before;
      out.flipped_landmarks_only = out.flipped_after = out.flipped_before;
      return;
    }
    if (s.iterations > 0) {
      std::vector<SurfacePoint> unused;
      std::vector<Index> unused_faces;
      measure(i, s.landmarks_only[i], out.error_landmarks_only, out.flipped_landmarks_only, unused,
              unused_faces);
    } else {  // no enrichment ran: the two are the same map
      out.error_landmarks_only = out.error_before;
      out.flipped_landmarks_only = out.flipped_before;
    }
    // Keep the registered M' only if it still lies on the other surface and
    // folds no more than either least-squares map (SideRegistration).
    w.flipped_bound = std::min(out.flipped_before, out.flipped_landmarks_only);
    w.error_bound = std::min(out.error_before, out.error_landmarks_only);
    // The aligned start needs a similarity from the landmarks (3 or more, not collinear).
    w.alignment = fixed_points_similarity(*x.mesh, w.fixed, w.fixed_targets);
    w.first = start;
    if (start == RegisterStart::best || (start == RegisterStart::aligned && !w.alignment))
      w.first = RegisterStart::landmarks;
    if (start == RegisterStart::best && w.alignment)
      attempt(i, {w.first, RegisterStart::aligned}, s.options.register_decide_before_finish);
    else
      attempt(i, {w.first}, false);
  });

  // `best`: one start for the pair. Registered from the mesh itself, a pair of different
  // shapes can slide into a map that is unfolded, on the surface and wrong (SHREC'19), so the
  // aligned start is taken only if both sides together fold less *and* agree better with each
  // other (round trip) than from the landmarks-only maps; else the landmarks start.
  Sides<int> chosen{{0, 0}};
  const bool compared = start == RegisterStart::best &&
                        work[Side::m1].tries.size() + work[Side::m2].tries.size() > 0 &&
                        (s.registration[Side::m1].skipped || work[Side::m1].tries.size() == 2) &&
                        (s.registration[Side::m2].skipped || work[Side::m2].tries.size() == 2);
  if (compared) {
    // The M' each side ends with from try k: the registered one if kept (the try), else the
    // enriched one (nullptr).
    auto kept_try = [&](Side i, int k) -> const Outcome* {
      const SideWork& w = work[i];
      if (w.tries.empty() || !w.tries[static_cast<size_t>(k)].accepted) return nullptr;
      return &w.tries[static_cast<size_t>(k)];
    };
    auto kept = [&](Side i, int k) -> const Points& {
      const Outcome* t = kept_try(i, k);
      return t ? t->moved : s.sides[i].mapped;
    };
    auto flipped = [&](Side i, int k) {
      const Outcome* t = kept_try(i, k);
      return t ? t->flipped : s.registration[i].flipped_before;
    };
    auto kept_hits = [&](Side i, int k) -> const std::vector<SurfacePoint>& {
      const Outcome* t = kept_try(i, k);
      return t ? t->hits : work[i].enriched_hits;
    };
    Scalar round_trip[2] = {0, 0}, folds[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      Sides<Scalar> rt{{0, 0}};
      timed_both_sides(s.parallel(), s.times.side.registration, [&](Side i) {
        const MappingSide& x = s.sides[i];
        const MappingSide& there = s.sides[other(i)];
        if (x.mesh->area() <= 0) return;
        rt[i] = round_trip_error(*x.mesh, *there.mesh, dense_map(kept_hits(i, k), *there.mesh),
                                 kept(other(i), k));
      });
      round_trip[k] = 0.5 * (rt[Side::m1] + rt[Side::m2]);
      folds[k] = flipped(Side::m1, k) + flipped(Side::m2, k);
      for (Side i : kSides)
        if (!work[i].tries.empty())
          s.registration[i].tries[static_cast<size_t>(k)].round_trip = round_trip[k];
    }
    if (round_trip[1] < round_trip[0] && folds[1] < folds[0]) chosen = {{1, 1}};
  }

  // The choice, and a retry where it was rejected: the other least-squares map may register
  // well where these did not (cow -> bull's M1' from the landmarks-only start is held 1.4 %
  // off the bull, from the enriched one 1.1 %), so it gets one try.
  timed_both_sides(s.parallel(), s.times.side.registration, [&](Side i) {
    SideWork& w = work[i];
    SideRegistration& out = s.registration[i];
    if (out.skipped) {
      s.mapped_hits[i] = std::move(w.enriched_hits);
      s.mapped_flipped[i] = out.flipped_before;
      w.faces = std::move(w.enriched_faces);
      return;
    }
    int k = compared ? chosen[i] : 0;
    if (w.system && w.system->deferred() > 0) {  // decided before the finish: finish the choice
      Outcome& c = w.tries[static_cast<size_t>(k)];
      RegistrationTry& shown = out.tries[static_cast<size_t>(k)];
      c.stats = naming_numerical_errors(s.sides[i].mesh->source(),
                                        [&] { return w.system->finish_deferred(k, c.moved); });
      w.system->discard_deferred();
      measure(i, c.moved, c.error, c.flipped, c.hits, c.faces);
      c.accepted = w.keeps(c.flipped, c.error);
      shown.accepted = c.accepted;
      shown.error_after = c.error;
      shown.flipped_after = c.flipped;
      shown.seconds = c.stats.seconds;
    }
    if (!w.tries[static_cast<size_t>(k)].accepted) {
      const bool from_aligned = w.first == RegisterStart::aligned;
      if (s.iterations > 0 || from_aligned) {
        out.retried = true;
        attempt(i,
                {w.first == RegisterStart::landmarks ? RegisterStart::enriched
                                                     : RegisterStart::landmarks},
                false);
        if (w.tries.back().accepted) k = static_cast<int>(w.tries.size()) - 1;
      }
    }
    Outcome& c = w.tries[static_cast<size_t>(k)];
    out.start = c.start;
    out.error_after = c.error;
    out.flipped_after = c.flipped;
    out.accepted = c.accepted;
    out.stats = std::move(c.stats);
    if (out.accepted) {
      s.sides[i].mapped = std::move(c.moved);
      s.mapped_hits[i] = std::move(c.hits);
      s.mapped_flipped[i] = c.flipped;
      w.faces = std::move(c.faces);
    } else {
      s.mapped_hits[i] = std::move(w.enriched_hits);
      s.mapped_flipped[i] = out.flipped_before;
      w.faces = std::move(w.enriched_faces);
    }
  });
  // The sides the post-passes below work on: registered, kept, with a registration system.
  auto refined = [&](Side i) {
    const SideRegistration& out = s.registration[i];
    return !out.skipped && out.accepted && work[i].system != nullptr;
  };
  // Side i's M' becomes `p` if p flips less (or, with `allow_equal_flips`, no more) and the keep
  // rule's error bound still holds; result()'s dense map and flipped share follow it.
  // `measured` (optional): p's measure, already made (UntangleMeasure), so nothing is queried.
  auto adopt_if_better = [&](Side i, Points& p, bool allow_equal_flips,
                             UntangleMeasure* measured = nullptr) {
    SideRegistration& out = s.registration[i];
    Scalar error = 0, flipped = 0;
    std::vector<SurfacePoint> hits;
    std::vector<Index> faces;
    if (measured != nullptr) {
      hits = std::move(measured->hits);
      faces = std::move(measured->centroid_faces);
      const Mesh m = s.sides[i].mesh->with_vertices(p);
      const Mesh& there = *s.sides[other(i)].mesh;
      error = approximation_error(m, there, hits).mean;
      flipped = flipped_share(m, there, faces);
    } else {
      hits = s.mapped_hits[i];  // of the M' that p started from
      faces = work[i].faces;
      remeasure(i, p, s.sides[i].mapped, error, flipped, hits, faces);
    }
    const bool fewer =
        allow_equal_flips ? flipped <= out.flipped_after : flipped < out.flipped_after;
    if (!fewer || error > work[i].error_limit()) return false;
    s.sides[i].mapped = std::move(p);
    s.mapped_hits[i] = std::move(hits);
    s.mapped_flipped[i] = flipped;
    work[i].faces = std::move(faces);
    out.error_after = error;
    out.flipped_after = flipped;
    return true;
  };
  // The region untangle (RegistrationOptions::untangle_regions) of each kept M', kept itself
  // only where it flips less and the keep rule still holds.
  if (ro.untangle_regions)
    timed_both_sides(s.parallel(), s.times.side.registration, [&](Side i) {
      if (!refined(i)) return;
      Timer ut;
      Points p = s.sides[i].mapped;
      UntangleMeasure measured{s.mapped_hits[i], work[i].faces};  // updated by the untangle
      const UntangleResult u = work[i].system->untangle(p, nullptr, &measured);
      if (adopt_if_better(i, p, false, &measured)) s.registration[i].untangled = true;
      s.registration[i].stats.untangle = u;
      s.registration[i].stats.untangle_seconds = ut.seconds();
    });
  // The two-sided consistency step (RegistrationOptions::consistency_pass): each kept M' against
  // the inverse estimate from the other side's M' (both as they are here), kept itself only
  // where it flips no more and the keep rule's error bound still holds.
  // Then the averaging pass (RegistrationOptions::average_pass), from new estimates: each kept M'
  // re-solved as a whole towards the midpoint of itself and the other side's inverse, under the
  // same guard and keep rule; only when both sides are kept registrations (a least-squares M'
  // on the other side is no estimate to meet halfway).
  // The inverse estimates of the last pass, and whether each side's M' changed since: an
  // estimate for side i depends only on the other side's M', so one whose source did not change
  // is the same query's answer and is kept.
  Sides<std::vector<SurfacePoint>> inverse;
  Sides<bool> changed{{false, false}};
  for (const bool averaging : {false, true}) {
    if (!(averaging ? ro.average_pass : ro.consistency_pass)) continue;
    auto works_on = [&](Side i) { return refined(i) && (!averaging || refined(other(i))); };
    // Both estimates from the M' as they are before either side changes (only for the sides
    // the step works on).
    timed_both_sides(s.parallel(), s.times.side.registration, [&](Side i) {
      if (!works_on(i) || (!inverse[i].empty() && !changed[other(i)])) return;
      const MappingSide& x = s.sides[i];
      const MappingSide& there = s.sides[other(i)];
      const Mesh reverse = there.mesh->with_vertices(there.mapped);
      const SurfaceIndex reverse_index(reverse);
      inverse[i] = inverse_estimate(*x.mesh, *there.mesh, reverse, reverse_index);
    });
    timed_both_sides(s.parallel(), s.times.side.registration, [&](Side i) {
      if (!works_on(i)) return;
      Timer ct;
      Points p = s.sides[i].mapped;
      const ConsistencyResult c =
          averaging ? work[i].system->average_with(p, inverse[i], &work[i].faces)
                    : work[i].system->make_consistent(p, inverse[i], &work[i].faces);
      const bool kept = c.parts_kept > 0 && adopt_if_better(i, p, true);
      changed[i] = kept;
      if (averaging) {
        s.registration[i].averaged = kept;
        s.registration[i].stats.average = c;
        s.registration[i].stats.average_seconds = ct.seconds();
      } else {
        s.registration[i].consistent = kept;
        s.registration[i].stats.consistency = c;
        s.registration[i].stats.consistency_seconds = ct.seconds();
      }
    });
  }
  // The surface relaxation (RegistrationOptions::relax_flips) of what is still flipped, kept
  // only where it flips less and the keep rule's error bound still holds.
  if (ro.relax_flips)
    timed_both_sides(s.parallel(), s.times.side.registration, [&](Side i) {
      if (!refined(i)) return;
      Timer rt;
      Points p = s.sides[i].mapped;
      const RelaxResult r = work[i].system->relax(p, &work[i].faces);
      if (r.parts_kept > 0 && adopt_if_better(i, p, false)) s.registration[i].relaxed = true;
      s.registration[i].stats.relax = r;
      s.registration[i].stats.relax_seconds = rt.seconds();
    });
  // The local re-embedding (RegistrationOptions::reembed_flips) of what the relaxation left,
  // under the same rule.
  if (ro.reembed_flips)
    timed_both_sides(s.parallel(), s.times.side.registration, [&](Side i) {
      if (!refined(i)) return;
      Timer et;
      Points p = s.sides[i].mapped;
      const ReembedResult r = work[i].system->reembed(p, &work[i].faces);
      if (r.parts_kept > 0 && adopt_if_better(i, p, false)) s.registration[i].reembedded = true;
      s.registration[i].stats.reembed = r;
      s.registration[i].stats.reembed_seconds = et.seconds();
    });
  // The vertex polish (RegistrationOptions::polish_flips) of what is still flipped or folded:
  // its moves never add a flipped face, so the side's M' is kept at no more flips.
  if (ro.polish_flips)
    timed_both_sides(s.parallel(), s.times.side.registration, [&](Side i) {
      if (!refined(i)) return;
      Timer pt;
      Points p = s.sides[i].mapped;
      const PolishResult r = work[i].system->polish(p, &work[i].faces);
      if (r.moves_kept > 0 && adopt_if_better(i, p, true)) s.registration[i].polished = true;
      s.registration[i].stats.polish = r;
      s.registration[i].stats.polish_seconds = pt.seconds();
    });
  s.times.registration += t.seconds();
  s.registered = true;
}

int SurfaceMapper::iterations() const { return impl_->iterations; }
std::size_t SurfaceMapper::pair_count() const {
  return impl_->landmarks.size() + impl_->added.size();
}
Points SurfaceMapper::m1_as_m2() const {
  return impl_->unit->to_input_units(Side::m2, impl_->sides[Side::m1].mapped, "M1'");
}
Points SurfaceMapper::m2_as_m1() const {
  return impl_->unit->to_input_units(Side::m1, impl_->sides[Side::m2].mapped, "M2'");
}

MapResult SurfaceMapper::result(bool with_metrics) const {
  const Impl& s = *impl_;
  MapResult r;
  r.m1_as_m2 = s.sides[Side::m1].mapped;
  r.m2_as_m1 = s.sides[Side::m2].mapped;
  r.correspondences = s.landmarks;
  for (const VertexPair& p : s.added) {
    r.correspondences.push_back({"", MeshPoint::at_vertex(p.v1), MeshPoint::at_vertex(p.v2)});
  }
  r.initial_constraints = static_cast<Index>(s.landmarks.size());
  r.constraints_per_iteration = s.per_iteration;
  r.pinned = {s.sides[Side::m1].pinned, s.sides[Side::m2].pinned};
  r.candidates_per_side = s.last_candidates.items;
  r.sorting = s.sorting;
  r.timings = s.times;
  r.alignment = s.alignment;
  r.aligned = s.aligned;
  r.registered = s.registered;
  r.registration = s.registration.items;
  if (with_metrics || s.options.dense_maps) {
    Timer t;
    Sides<std::vector<MeshPoint>> dense;
    Sides<MappedMetrics> m;
    timed_both_sides(s.parallel(), r.timings.side.metrics, [&](Side i) {
      // The registration's last measure of this M' holds its closest points and flipped share.
      const bool measured = !s.mapped_hits[i].empty();
      dense[i] = measured ? dense_map(s.mapped_hits[i], *s.sides[other(i)].mesh)
                          : side_dense_map(s.sides, i);
      if (with_metrics)
        m[i] =
            mapped_metrics(s.sides, i, dense[i],
                           measured && s.mapped_flipped[i] >= 0 ? &s.mapped_flipped[i] : nullptr);
    });
    if (s.options.dense_maps) {
      r.m1_to_m2 = std::move(dense[Side::m1]);
      r.m2_to_m1 = std::move(dense[Side::m2]);
    }
    r.m1_as_m2_metrics = m[Side::m1];
    r.m2_as_m1_metrics = m[Side::m2];
    r.timings.metrics = t.seconds();
  }
  r.timings.total = s.lifetime.seconds();
  return s.unit->to_input_units(std::move(r));
}

MapResult map_surfaces(const Mesh& m1, const Mesh& m2, const Landmarks& landmarks,
                       const MapOptions& options,
                       const std::array<std::vector<Index>, 2>& pin_vertices) {
  SurfaceMapper mapper(m1, m2, landmarks, options, pin_vertices);
  for (int i = 0; i < options.iterations; ++i) {
    const std::size_t before = mapper.pair_count();
    mapper.iterate();
    // Converged: no pair was added, so the systems, their Voronoi diagrams and
    // the candidates of a next iteration are the same, and it would add none either.
    if (mapper.pair_count() == before) break;
  }
  if (options.resolved().register_mode == RegisterMode::arap) mapper.register_sides();
  return mapper.result(options.compute_metrics);
}

Points morph_frame(const Points& a, const Points& b, Scalar t) { return (1 - t) * a + t * b; }

}  // namespace lsmap
