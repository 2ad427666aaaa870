#include "lsmap/pipeline/surface_mapper.h"

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/core/timer.h"
#include "lsmap/mesh/topology.h"

namespace lsmap {

MapMode parse_map_mode(const std::string& name) {
  if (name == "paper") return MapMode::paper;
  if (name == "fast") return MapMode::fast;
  throw UsageError("unknown mode '" + name + "'; expected paper or fast");
}

std::string to_string(MapMode mode) { return mode == MapMode::paper ? "paper" : "fast"; }

MapOptions MapOptions::resolved() const {
  MapOptions o = *this;
  const bool paper = mode == MapMode::paper;
  if (o.batch <= 0) o.batch = paper ? 1 : 256;
  if (o.block_columns <= 0) o.block_columns = paper ? 1 : 32;
  if (o.refine_steps < 0) o.refine_steps = paper ? 0 : 1;
  if (o.group_separation < 0) o.group_separation = paper ? 0 : 4;
  if (o.distance_ratio < 0) o.distance_ratio = paper ? 0 : 2;
  if (o.iterations < 0) throw UsageError("iterations must be >= 0");
  return o;
}

namespace {

// Runs two independent tasks in parallel (fast mode) or in sequence (paper mode).
template <class A, class B>
void both(bool parallel, A&& a, B&& b) {
  if (parallel) {
    tbb::parallel_invoke(a, b);
  } else {
    a();
    b();
  }
}

// Fast mode runs both meshes' CHOLMOD calls side by side: each gets half the
// cores for its BLAS, so the two never oversubscribe the machine (on 2 cores,
// 1 BLAS thread each). Paper mode runs in sequence with all of them.
int blas_share(bool parallel) {
  const int cores = tbb::this_task_arena::max_concurrency();
  return parallel ? std::max(1, cores / 2) : cores;
}

}  // namespace

struct SurfaceMapper::Impl {
  struct Side {
    const Mesh* mesh = nullptr;
    std::unique_ptr<LeastSquaresMesh> system;
    std::unique_ptr<PointIndex> vertex_index;
    Points mapped;
    Points targets;
    std::vector<char> constrained;
    Index pinned = 0;
  };

  MapOptions options;
  Side side[2];
  Landmarks landmarks;
  std::vector<VertexPair> added;
  std::vector<Index> per_iteration;
  std::vector<SortingStats> sorting;
  std::array<Index, 2> last_candidates{0, 0};
  PhaseTimes times;
  Timer lifetime;
  int iterations = 0;

  bool parallel() const { return options.mode == MapMode::fast; }

  MappingSide view(int s) {
    Side& x = side[s];
    return MappingSide{x.mesh, x.system.get(), &x.mapped, x.vertex_index.get(), &x.constrained};
  }

  void mark(Side& x, const MeshPoint& p) {
    for (int c = 0; c < (p.is_vertex() ? 1 : 3); ++c) {
      if (p.weights[c] != 0) x.constrained[static_cast<size_t>(p.vertices[c])] = 1;
    }
  }
};

SurfaceMapper::SurfaceMapper(const Mesh& m1, const Mesh& m2, const Landmarks& landmarks,
                             const MapOptions& options,
                             const std::array<std::vector<Index>, 2>& pin_vertices)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = options.resolved();
  s.landmarks = landmarks;
  if (landmarks.empty()) throw InputError("landmarks: none given; expected at least one pair");
  const Mesh* meshes[2] = {&m1, &m2};
  for (const Mesh* m : meshes) {
    if (m->num_faces() == 0) {
      throw_input_error(m->source(), "", "mesh has no faces; expected a triangle mesh");
    }
    if (!(m->bbox_diagonal() > 0)) {
      throw_input_error(m->source(), "",
                        "all vertices coincide (zero bounding box); expected a surface");
    }
  }
  const ScopedBlasThreads blas(blas_share(s.parallel()));
  LsMeshOptions ls;
  ls.laplacian = s.options.laplacian;
  ls.alpha = s.options.alpha;
  ls.solver.memory_limit_bytes = s.options.memory_limit_bytes;

  Timer t;
  report_progress(s.options.progress, "setup", 0, 2);
  auto setup = [&](int i) {
    Impl::Side& x = s.side[i];
    x.mesh = meshes[i];
    x.system = std::make_unique<LeastSquaresMesh>(*x.mesh, ls);
    x.vertex_index = std::make_unique<PointIndex>(x.mesh->vertices());
    x.constrained.assign(static_cast<size_t>(x.mesh->num_vertices()), 0);
  };
  both(
      s.parallel(), [&] { setup(0); }, [&] { setup(1); });
  s.times.setup += t.seconds();

  // Landmark constraints: side 0 at src, aimed at dst on M2; side 1 the reverse.
  auto constrain = [&](int i) {
    Impl::Side& x = s.side[i];
    const Mesh& other = *meshes[1 - i];
    std::vector<MeshPoint> points;
    std::vector<Vec3> targets;
    for (const LandmarkPair& p : landmarks) {
      const MeshPoint& here = i == 0 ? p.src : p.dst;
      const MeshPoint& there = i == 0 ? p.dst : p.src;
      points.push_back(here);
      targets.push_back(there.position(other.vertices()));
      s.mark(x, here);
    }
    // Pinned vertices (unreferenced ones, and components the caller keeps in place).
    std::vector<Index> pins = unreferenced_vertices(*x.mesh);
    pins.insert(pins.end(), pin_vertices[static_cast<size_t>(i)].begin(),
                pin_vertices[static_cast<size_t>(i)].end());
    std::sort(pins.begin(), pins.end());
    pins.erase(std::unique(pins.begin(), pins.end()), pins.end());
    for (Index v : pins) {
      if (x.constrained[static_cast<size_t>(v)]) continue;
      points.push_back(MeshPoint::at_vertex(v));
      targets.push_back(x.mesh->vertex(v));
      x.constrained[static_cast<size_t>(v)] = 1;
      ++x.pinned;
    }
    x.targets.resize(static_cast<Index>(targets.size()), 3);
    for (size_t j = 0; j < targets.size(); ++j)
      x.targets.row(static_cast<Index>(j)) = targets[j].transpose();
    Timer tf;
    x.system->set_constraints(std::move(points));
    s.times.factorize[static_cast<size_t>(i)] = tf.seconds();
  };
  report_progress(s.options.progress, "factorize", 0, 2);
  both(
      s.parallel(), [&] { constrain(0); }, [&] { constrain(1); });

  t.reset();
  both(
      s.parallel(), [&] { s.side[0].mapped = s.side[0].system->solve(s.side[0].targets); },
      [&] { s.side[1].mapped = s.side[1].system->solve(s.side[1].targets); });
  s.times.solve += t.seconds();
  s.per_iteration.push_back(static_cast<Index>(landmarks.size()));
}

SurfaceMapper::~SurfaceMapper() = default;

void SurfaceMapper::iterate() {
  Impl& s = *impl_;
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
    both(
        true, [&] { s.side[0].system->refactorize(); }, [&] { s.side[1].system->refactorize(); });
    s.times.refactorize += t.seconds();
    t.reset();
  }
  report_progress(s.options.progress, "enrich", s.iterations, s.options.iterations);
  std::vector<Index> candidates[2];
  auto enrich = [&](int i) {
    const Impl::Side& x = s.side[i];
    const VoronoiDiagram d = voronoi_diagram(*x.system, vo);
    candidates[i] = enrichment_candidates(d, x.system->constraints(), x.mesh->num_vertices());
  };
  both(
      s.parallel(), [&] { enrich(0); }, [&] { enrich(1); });
  s.times.enrich += t.seconds();
  s.last_candidates = {static_cast<Index>(candidates[0].size()),
                       static_cast<Index>(candidates[1].size())};

  t.reset();
  SortingOptions so;
  so.batch = s.options.batch;
  so.parallel = s.parallel();
  so.separation = s.options.separation;
  so.distance_ratio = s.options.distance_ratio;
  so.progress = s.options.progress;
  s.sorting.push_back(symmetric_sorting(s.view(0), s.view(1), candidates[0], candidates[1],
                                        s.side[0].targets, s.side[1].targets, s.added, so));
  s.times.pair += t.seconds();

  // Final solve of the iteration, refined against the true matrices (updates drift).
  if (s.options.refine_steps > 0) {
    t.reset();
    both(
        s.parallel(),
        [&] {
          s.side[0].mapped = s.side[0].system->solve(s.side[0].targets, s.options.refine_steps);
        },
        [&] {
          s.side[1].mapped = s.side[1].system->solve(s.side[1].targets, s.options.refine_steps);
        });
    s.times.solve += t.seconds();
  }
  ++s.iterations;
  s.per_iteration.push_back(static_cast<Index>(s.landmarks.size() + s.added.size()));
}

int SurfaceMapper::iterations() const { return impl_->iterations; }
const Points& SurfaceMapper::m1_as_m2() const { return impl_->side[0].mapped; }
const Points& SurfaceMapper::m2_as_m1() const { return impl_->side[1].mapped; }

MapResult SurfaceMapper::result(bool with_metrics) const {
  const Impl& s = *impl_;
  MapResult r;
  r.m1_as_m2 = s.side[0].mapped;
  r.m2_as_m1 = s.side[1].mapped;
  r.correspondences = s.landmarks;
  for (const VertexPair& p : s.added) {
    r.correspondences.push_back({"", MeshPoint::at_vertex(p.v1), MeshPoint::at_vertex(p.v2)});
  }
  r.initial_constraints = static_cast<Index>(s.landmarks.size());
  r.constraints_per_iteration = s.per_iteration;
  r.pinned = {s.side[0].pinned, s.side[1].pinned};
  r.candidates_per_side = s.last_candidates;
  r.sorting = s.sorting;
  r.timings = s.times;
  if (with_metrics) {
    Timer t;
    const Mesh& m1 = *s.side[0].mesh;
    const Mesh& m2 = *s.side[1].mesh;
    const Mesh m1p = m1.with_vertices(r.m1_as_m2), m2p = m2.with_vertices(r.m2_as_m1);
    auto measure = [](const Mesh& mapped, const Mesh& target, MappedMetrics& out) {
      out.error = approximation_error(mapped, target);
      out.quality = triangle_quality(mapped);
      out.flipped_share = flipped_share(mapped, target);
    };
    both(
        s.parallel(), [&] { measure(m1p, m2, r.m1_as_m2_metrics); },
        [&] { measure(m2p, m1, r.m2_as_m1_metrics); });
    r.timings.metrics = t.seconds();
  }
  r.timings.total = s.lifetime.seconds();
  return r;
}

MapResult map_surfaces(const Mesh& m1, const Mesh& m2, const Landmarks& landmarks,
                       const MapOptions& options,
                       const std::array<std::vector<Index>, 2>& pin_vertices) {
  SurfaceMapper mapper(m1, m2, landmarks, options, pin_vertices);
  for (int i = 0; i < options.iterations; ++i) mapper.iterate();
  return mapper.result(options.compute_metrics);
}

Points morph_frame(const Points& a, const Points& b, Scalar t) { return (1 - t) * a + t * b; }

}  // namespace lsmap
