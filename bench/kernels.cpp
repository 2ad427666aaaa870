// Kernel benchmarks on real meshes: Laplacian assembly, analyze, factorize,
// multi-RHS solves, low-rank updates, field blocks, nearest-vertex queries,
// Laplace Voronoi diagrams (one solve per site, blocked, grouped), and the parts of one
// registration iteration (closest points on triangles, ARAP rotations, one iteration whole).
// Mesh argument: 0 = CGAL armadillo (26k vertices), 1 = the thesis' horse (48k).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "lsmap/core/threads.h"
#include "lsmap/enrich/voronoi.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/lsmesh/least_squares_mesh.h"
#include "lsmap/lsmesh/sampling.h"
#include "lsmap/register/registration.h"
#include "lsmap/spatial/point_index.h"

namespace {

const lsmap::Mesh& bench_mesh(int which) {
  static std::map<int, std::unique_ptr<lsmap::Mesh>> cache;
  auto& slot = cache[which];
  if (!slot) {
    const std::string path = which == 0 ? std::string(LSMAP_BENCH_CGAL_DIR) + "/armadillo.off"
                                        : std::string(LSMAP_BENCH_SHARED_DIR) + "/paper/horse.ply";
    slot = std::make_unique<lsmap::Mesh>(lsmap::read_mesh(path));
  }
  return *slot;
}

std::vector<lsmap::MeshPoint> constraints(const lsmap::Mesh& m, lsmap::Index k) {
  std::vector<lsmap::MeshPoint> p;
  for (lsmap::Index v : lsmap::farthest_point_sampling(m, k))
    p.push_back(lsmap::MeshPoint::at_vertex(v));
  return p;
}

// One factorized system per mesh, 100 constraints, shared by the solve benchmarks.
lsmap::LeastSquaresMesh& bench_system(int which) {
  static std::map<int, std::unique_ptr<lsmap::LeastSquaresMesh>> cache;
  auto& slot = cache[which];
  if (!slot) {
    slot = std::make_unique<lsmap::LeastSquaresMesh>(bench_mesh(which));
    slot->set_constraints(constraints(bench_mesh(which), 100));
  }
  return *slot;
}

void label(benchmark::State& state, const lsmap::Mesh& m) {
  state.SetLabel(std::to_string(m.num_vertices()) + " vertices, " +
                 std::to_string(lsmap::hardware_threads()) + " hw threads");
}

void BM_Laplacian(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(lsmap::combinatorial_laplacian(m));
  label(state, m);
}

void BM_AnalyzeFactorize(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  const auto pts = constraints(m, 100);
  for (auto _ : state) {
    lsmap::LeastSquaresMesh sys(m);
    sys.set_constraints(pts);
    benchmark::DoNotOptimize(sys.solver().factor_nnz());
  }
  label(state, m);
}

// Both sides of a map whose meshes have one connectivity (a pose pair): the
// matrices K of two systems on the same mesh with other constraints, analyzed
// and factorized one after the other, with separate analyses (arg 1 = 0) or the
// second copying the first's (1). Counters: the second side's analyze seconds.
void BM_AnalyzeFactorizePair(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  const bool share = state.range(1) != 0;
  const auto pts = constraints(m, 200);
  lsmap::LeastSquaresMesh a(m), b(m);
  a.set_constraints({pts.begin(), pts.begin() + 100});
  b.set_constraints({pts.begin() + 100, pts.end()});
  const lsmap::SparseMatrix Ka = a.solver().matrix(), Kb = b.solver().matrix();
  double second_analyze = 0;
  for (auto _ : state) {
    lsmap::SharedAnalysis shared;
    lsmap::CholeskySolver sa, sb;
    if (share) {
      sa.compute(Ka, shared);
      sb.compute(Kb, shared);
    } else {
      sa.compute(Ka);
      sb.compute(Kb);
    }
    second_analyze += sb.analyze_seconds();
    benchmark::DoNotOptimize(sb.factor_nnz());
  }
  state.counters["shared"] = share ? 1 : 0;
  state.counters["analyze2_ms"] =
      1e3 * second_analyze /
      static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  label(state, m);
}

void BM_Refactorize(benchmark::State& state) {
  auto& sys = bench_system(static_cast<int>(state.range(0)));
  for (auto _ : state) sys.refactorize();
  label(state, sys.mesh());
}

void BM_Solve(benchmark::State& state) {
  auto& sys = bench_system(static_cast<int>(state.range(0)));
  const lsmap::Matrix targets = lsmap::Matrix::Random(sys.num_constraints(), state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(sys.solve(targets));
  state.counters["rhs"] = static_cast<double>(state.range(1));
  label(state, sys.mesh());
}

// Arg 2 = 1: on a simplicial factor (the system after one update), as the
// field solves of an iteration run without the refactorization at its start.
void BM_HatBlock(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  static std::map<int, std::unique_ptr<lsmap::LeastSquaresMesh>> simplicial;
  auto& slot = simplicial[which];
  if (state.range(2) != 0 && !slot) {
    slot = std::make_unique<lsmap::LeastSquaresMesh>(bench_mesh(which));
    const auto pts = constraints(bench_mesh(which), 101);
    slot->set_constraints({pts.begin(), pts.begin() + 100});
    slot->add_constraints({pts.begin() + 100, pts.end()});  // supernodal -> simplicial
  }
  auto& sys = state.range(2) != 0 ? *slot : bench_system(which);
  for (auto _ : state) benchmark::DoNotOptimize(sys.hat_functions(0, state.range(1)));
  state.counters["columns"] = static_cast<double>(state.range(1));
  state.counters["simplicial"] = static_cast<double>(state.range(2));
  label(state, sys.mesh());
}

void BM_UpdateRank(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  const lsmap::Index rank = static_cast<lsmap::Index>(state.range(1));
  const auto extra = constraints(m, 100 + 64 * rank);
  for (auto _ : state) {
    state.PauseTiming();
    lsmap::LeastSquaresMesh sys(m);
    sys.set_constraints({extra.begin(), extra.begin() + 100});
    sys.add_constraints({extra.begin() + 100, extra.begin() + 101});  // supernodal -> simplicial
    state.ResumeTiming();
    for (int b = 0; b < 32; ++b) {
      const auto first = extra.begin() + 101 + b * rank;
      sys.add_constraints({first, first + rank});
    }
  }
  state.counters["rank"] = static_cast<double>(rank);
  state.counters["updates"] = 32;
  label(state, m);
}

// One iteration's pairing rounds as fast mode runs them (issue 16, item 1): a
// system with 1000 vertex constraints, already simplicial, then 8 rounds of 64
// new vertex constraints each (one rank-64 update). Arg 1 = 0: today's round,
// the update plus a 3-column solve of the whole system, unrefined
// (SortingOptions::refine_steps is 0 in every mode); 1: the update plus the sparse
// correction at `candidates` rows only (CholeskySolver::solve_rows, 3 Bset
// solves with b = alpha^2 (target - x_old) at the 64 new vertices). Arg 2: the
// number of candidate rows evaluated per round. Arg 1 = 2: the updates alone
// (what all variants share); 3: the update plus a full solve refined once.
void BM_PairingRound(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  const bool sparse = state.range(1) == 1;  // 0 and 3: full solves
  const bool update_only = state.range(1) == 2;
  const auto candidates_count = static_cast<lsmap::Index>(state.range(2));
  constexpr int kRounds = 8, kBatch = 64, kBase = 1000;
  static std::map<int, std::vector<lsmap::MeshPoint>> sampled;
  auto& pts = sampled[static_cast<int>(state.range(0))];
  if (pts.empty()) pts = constraints(m, kBase + 1 + kRounds * kBatch);
  const lsmap::Index n = m.num_vertices();
  std::vector<lsmap::Index> candidates;
  for (lsmap::Index i = 0; i < candidates_count; ++i) candidates.push_back((i * 7919) % n);
  for (auto _ : state) {
    state.PauseTiming();
    lsmap::LeastSquaresMesh sys(m);
    sys.set_constraints({pts.begin(), pts.begin() + kBase});
    sys.add_constraints({pts.begin() + kBase, pts.begin() + kBase + 1});  // -> simplicial
    lsmap::Matrix targets(sys.num_constraints(), 3);
    for (lsmap::Index j = 0; j < targets.rows(); ++j)
      targets.row(j) = m.vertex(sys.constraints()[static_cast<size_t>(j)].vertices[0]).transpose();
    const lsmap::Matrix x_old = sys.solve(targets, 1);
    const lsmap::Scalar a2 = sys.options().alpha * sys.options().alpha;
    state.ResumeTiming();
    for (int r = 0; r < kRounds; ++r) {
      const auto first = pts.begin() + kBase + 1 + r * kBatch;
      const std::vector<lsmap::MeshPoint> batch(first, first + kBatch);
      sys.add_constraints(batch);
      lsmap::Matrix added(kBatch, 3);
      std::vector<lsmap::Index> rows;
      for (int i = 0; i < kBatch; ++i) {
        rows.push_back(batch[static_cast<size_t>(i)].vertices[0]);
        // A target 1 % of the diagonal away: the correction moves the mesh.
        added.row(i) = m.vertex(rows.back()).transpose() +
                       lsmap::Vec3(0.01, 0, 0).transpose() * m.bbox_diagonal();
      }
      if (update_only) continue;
      if (sparse) {
        lsmap::Matrix residual(kBatch, 3);
        for (int i = 0; i < kBatch; ++i) residual.row(i) = a2 * (added.row(i) - x_old.row(rows[i]));
        benchmark::DoNotOptimize(sys.solver().solve_rows(rows, residual, candidates));
      } else {
        lsmap::Matrix grown(targets.rows() + kBatch, 3);
        grown << targets, added;
        targets.swap(grown);
        benchmark::DoNotOptimize(sys.solve(targets, state.range(1) == 3 ? 1 : 0));
      }
    }
  }
  state.counters["rounds"] = kRounds;
  state.counters["batch"] = kBatch;
  state.counters["candidates"] = static_cast<double>(candidates_count);
  state.counters["variant"] = static_cast<double>(state.range(1));
  label(state, m);
}

// Whether the refactorization at an iteration start pays (issue 16, item 3):
// one fast-mode iteration's field solves (voronoi_diagram, blocks of 32,
// group separation 4) on the horse with `constraints` constraints, on the
// simplicial factor the last iteration's updates left (arg 1 = 0), or
// refactorized first (1, the refactorization timed with them, plus the
// conversion back to simplicial that the next update pays).
void BM_IterationStart(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  const bool refactorize = state.range(1) != 0;
  const auto count = static_cast<lsmap::Index>(state.range(2));
  const auto pts = constraints(m, count + 1);
  lsmap::VoronoiOptions opt;
  opt.block_columns = 32;
  opt.parallel = true;
  opt.group_separation = 4;
  lsmap::Index columns = 0;
  for (auto _ : state) {
    state.PauseTiming();
    lsmap::LeastSquaresMesh sys(m);
    sys.set_constraints({pts.begin(), pts.begin() + count - 1});
    sys.add_constraints({pts.begin() + count - 1, pts.begin() + count});  // simplicial
    state.ResumeTiming();
    if (refactorize) sys.refactorize();
    const auto d = lsmap::voronoi_diagram(sys, opt);
    columns = d.field_columns;
    if (refactorize) sys.add_constraints({pts.begin() + count, pts.end()});  // converts again
    benchmark::DoNotOptimize(d.nodes.data());
  }
  state.counters["constraints"] = static_cast<double>(count);
  state.counters["field_columns"] = static_cast<double>(columns);
  state.counters["refactorize"] = refactorize ? 1 : 0;
  label(state, m);
}

void BM_NearestVertex(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  const lsmap::PointIndex index(m.vertices());
  const lsmap::Points q = m.vertices().array() + 1e-3;
  for (auto _ : state) benchmark::DoNotOptimize(index.nearest_all(q));
  state.SetItemsProcessed(state.iterations() * q.rows());
  label(state, m);
}

void BM_LaplaceVoronoi(benchmark::State& state) {
  auto& sys = bench_system(static_cast<int>(state.range(0)));
  lsmap::VoronoiOptions opt;
  opt.block_columns = state.range(1);
  opt.parallel = state.range(1) > 1;
  opt.group_separation = static_cast<double>(state.range(2));  // 0: one solve per site (paper)
  lsmap::Index columns = 0;
  for (auto _ : state) {
    const auto d = lsmap::laplace_voronoi(sys, opt);
    columns = d.field_columns;
    benchmark::DoNotOptimize(d.nodes.data());
  }
  state.counters["block"] = static_cast<double>(state.range(1));
  state.counters["group_separation"] = static_cast<double>(state.range(2));
  state.counters["field_columns"] = static_cast<double>(columns);
  label(state, sys.mesh());
}

// Registration: M' = the mesh with every vertex moved off the surface by 0.2 % of the diagonal
// along a smooth wave (so closest points are not the vertices themselves).
lsmap::Points registration_start(const lsmap::Mesh& m) {
  const lsmap::Points N = lsmap::vertex_normals(m.vertices(), m.faces());
  const double d = 2e-3 * m.bbox_diagonal();
  lsmap::Points P = m.vertices();
  for (lsmap::Index i = 0; i < P.rows(); ++i)
    P.row(i) += d * std::sin(40 * P(i, 0) / m.bbox_diagonal()) * N.row(i);
  return P;
}

// Closest points of every vertex of M' on the mesh: Arg(1) 0 = unbounded Embree queries (the
// first iteration), 1 = bounded by the distance to the previous iteration's closest points (the
// later ones; here the previous points are those of the same positions).
void BM_RegisterClosestPoints(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  const lsmap::SurfaceIndex index(m);
  const lsmap::TargetSurface target(m, index, false);
  const lsmap::Points P = registration_start(m);
  const lsmap::Points N = lsmap::vertex_normals(P, m.faces());
  const lsmap::CorrespondenceOptions opt;
  const lsmap::Correspondences previous = lsmap::find_correspondences(target, P, N, opt);
  for (auto _ : state)
    benchmark::DoNotOptimize(lsmap::find_correspondences(target, P, N, opt, {}, true,
                                                         state.range(1) ? &previous : nullptr));
  state.SetItemsProcessed(state.iterations() * P.rows());
  state.counters["bounded"] = static_cast<double>(state.range(1));
  label(state, m);
}

void BM_RegisterRotations(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  const lsmap::ArapModel model = lsmap::make_arap_model(m);
  const lsmap::Points P = registration_start(m);
  for (auto _ : state) benchmark::DoNotOptimize(lsmap::fit_rotations(model, P));
  state.SetItemsProcessed(state.iterations() * P.rows());
  label(state, m);
}

// One registration iteration as register_surface() runs it (normals, closest points, rotations,
// right-hand side, one 3-column solve), timed from RegistrationStats::iteration_seconds; setup
// (operators, analyze, factorize) is reported as a counter, not timed.
void BM_RegisterIteration(benchmark::State& state) {
  const auto& m = bench_mesh(static_cast<int>(state.range(0)));
  const lsmap::SurfaceIndex index(m);
  const lsmap::Points start = registration_start(m);
  const std::vector<lsmap::MeshPoint> fixed = constraints(m, 30);
  lsmap::Points targets(static_cast<lsmap::Index>(fixed.size()), 3);
  for (std::size_t k = 0; k < fixed.size(); ++k)
    targets.row(static_cast<lsmap::Index>(k)) = m.vertices().row(fixed[k].vertices[0]);
  lsmap::RegistrationOptions opt;
  opt.iterations = 2;
  opt.stages = 1;
  opt.repair_folds = false;
  double setup = 0;
  for (auto _ : state) {
    lsmap::Points P = start;
    const lsmap::RegistrationStats s = lsmap::register_surface(m, m, index, fixed, targets, P, opt);
    state.SetIterationTime(s.iteration_seconds.back());  // the second: bounded closest points
    setup = s.setup_seconds;
  }
  state.counters["setup_s"] = setup;
  label(state, m);
}

const lsmap::ThreadLimit kThreads(2);  // CI and this machine: 2 cores

}  // namespace

BENCHMARK(BM_Laplacian)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeFactorize)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeFactorizePair)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Refactorize)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Solve)->ArgsProduct({{0, 1}, {1, 3, 32}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HatBlock)->ArgsProduct({{0, 1}, {1, 32}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UpdateRank)
    ->ArgsProduct({{0}, {1, 8, 32}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_PairingRound)
    ->Args({1, 2, 0})
    ->Args({1, 0, 0})
    ->Args({1, 3, 0})
    ->Args({1, 1, 64})
    ->Args({1, 1, 256})
    ->Args({1, 1, 2048})
    ->Args({0, 2, 0})
    ->Args({0, 0, 0})
    ->Args({0, 3, 0})
    ->Args({0, 1, 64})
    ->Args({0, 1, 256})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK(BM_IterationStart)
    ->ArgsProduct({{1}, {0, 1}, {400, 1600}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK(BM_NearestVertex)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LaplaceVoronoi)
    ->ArgsProduct({{0}, {1, 32}, {0, 4}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

BENCHMARK(BM_RegisterClosestPoints)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RegisterRotations)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RegisterIteration)
    ->Arg(0)
    ->Arg(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

BENCHMARK_MAIN();
