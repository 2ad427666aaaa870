// Issue 16, item 4: does a task graph over the two meshes' stages pay?
//
// Runs fast mode's map (the defaults of `lsmap map --mode fast`: 3 iterations,
// the guard, the registration stage, metrics) of a real pair at a given thread
// count and records, per run, the wall time, each phase's wall time and each
// side's elapsed time in each phase (PhaseTimes::side). From those it derives
// what any scheduler over these stages could reach:
//
//  - `barrier_s` = the sum over the side-by-side phases of the slower side's
//    time: the schedule of `for_both_sides` (parallel_invoke, a barrier after
//    every phase), plus the serial parts below;
//  - `cp_s` = a lower bound of the critical path of the stage graph: each side's
//    stages form a chain (setup -> constrain -> solve -> [refactorize -> enrich
//    -> pair -> solve]* -> register -> metrics) and the pairing rounds couple the
//    two chains (a round's pairs come from both sides' solutions), so no schedule
//    ends before serial + pair + max over sides of that side's other stages;
//  - `gap_s` = barrier_s - cp_s: the most that removing the barriers (a flow
//    graph with these stages as nodes) could save at these stage durations.
//    Together with the work at 1 thread (the 1-thread wall: `work/threads` is
//    the other bound), bench/task_graph.py turns the runs into the report.
//
// Args: pair (0 = CGAL cow -> bull, 1 = E1: the thesis' cow -> horse, skipped
// when ../shared/data is absent), threads. One iteration per run; repeat and
// alternate from the outside (bench/task_graph.sh), the machine is shared.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "lsmap/core/threads.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/landmarks/landmark_files.h"
#include "lsmap/landmarks/validate.h"
#include "lsmap/pipeline/surface_mapper.h"

namespace {

struct BenchPair {
  std::unique_ptr<lsmap::Mesh> m1, m2;
  lsmap::Landmarks landmarks;
  std::array<std::vector<lsmap::Index>, 2> pins;
};

bool exists(const std::string& path) { return std::ifstream(path).good(); }

// The pair's meshes and landmarks, read as `lsmap map` reads them (component
// policy `require`, its default). Null when the files are not there.
const BenchPair* bench_pair(int which) {
  static std::map<int, std::unique_ptr<BenchPair>> cache;
  auto& slot = cache[which];
  if (slot) return slot.get();
  const std::string cgal = LSMAP_BENCH_CGAL_DIR, shared = LSMAP_BENCH_SHARED_DIR,
                    data = LSMAP_BENCH_DATA_DIR;
  const std::array<std::string, 3> files =
      which == 0
          ? std::array<std::string, 3>{cgal + "/cow.off", cgal + "/bull.off",
                                       data + "/demo/cow_bull_landmarks.csv"}
          : std::array<std::string, 3>{shared + "/paper/cow.obj", shared + "/paper/horse.ply",
                                       data + "/e1/cow_horse_landmarks.csv"};
  for (const std::string& f : files) {
    if (!exists(f)) return nullptr;
  }
  slot = std::make_unique<BenchPair>();
  slot->m1 = std::make_unique<lsmap::Mesh>(lsmap::read_mesh(files[0]));
  slot->m2 = std::make_unique<lsmap::Mesh>(lsmap::read_mesh(files[1]));
  std::string source;
  const lsmap::RawLandmarks raw = lsmap::read_landmark_files({files[2]}, 0, &source);
  lsmap::ResolveReport resolved;
  const lsmap::Landmarks l =
      lsmap::resolve_landmarks(raw, *slot->m1, *slot->m2, source, {}, &resolved);
  const lsmap::LandmarkReport report = lsmap::validate_landmarks(
      l, *slot->m1, *slot->m2, source, lsmap::ComponentPolicy::require, resolved.elements);
  slot->landmarks = report.landmarks;
  slot->pins = lsmap::pinned_vertices(report);
  return slot.get();
}

void BM_FastMapStages(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const BenchPair* p = bench_pair(which);
  if (p == nullptr) {
    state.SkipWithError("pair files not found (../shared/data or .cache/cgal-data)");
    return;
  }
  const lsmap::ThreadLimit limit(threads);
  lsmap::MapOptions o;
  o.mode = lsmap::MapMode::fast;  // the CLI's defaults otherwise (iterations 3, metrics)
  for (auto _ : state) {
    const lsmap::MapResult r = lsmap::map_surfaces(*p->m1, *p->m2, p->landmarks, o, p->pins);
    const lsmap::PhaseTimes& t = r.timings;
    const lsmap::SideTimes& s = t.side;
    double pair_solve = 0, pair_query = 0, rounds = 0;
    for (const lsmap::SortingStats& st : r.sorting) {
      pair_solve += st.solve_seconds;
      pair_query += st.query_seconds;
      rounds += static_cast<double>(st.rounds);
    }
    // The side-by-side phases: (per-side times, the phase's wall time).
    const std::vector<std::pair<std::string, std::pair<std::array<double, 2>, double>>> phases{
        {"setup", {s.setup, t.setup}},
        {"constrain", {s.constrain, t.constrain}},
        {"solve", {s.solve, t.solve}},
        {"refactorize", {s.refactorize, t.refactorize}},
        {"enrich", {s.enrich, t.enrich}},
        {"pairsolve", {s.pair, pair_solve}},
        {"register", {s.registration, t.registration}},
        {"metrics", {s.metrics, t.metrics}}};
    // The guard runs alone, in sequence (see perf-reports/issue-16-task-graph.md
    // for the overlap that was measured and not kept).
    const double guard_alone = t.guard;
    double walls = guard_alone + (t.pair - pair_solve), slower_sum = 0;
    std::array<double, 2> chain{0, 0};  // per side: its stages outside the pairing rounds
    for (const auto& [name, v] : phases) {
      const auto& [side, wall] = v;
      state.counters["m1_" + name] = side[0];
      state.counters["m2_" + name] = side[1];
      state.counters["w_" + name] = wall;
      walls += wall;
      slower_sum += std::max(side[0], side[1]);
      if (name != "pairsolve") {
        chain[0] += side[0];
        chain[1] += side[1];
      }
    }
    // Serial: the guard (main thread, its own parallel loop), the rounds'
    // queries and selection, and what no phase timer covers (unit frames,
    // alignment, result assembly).
    const double rest = t.total - walls;
    const double serial = guard_alone + pair_query + rest;
    const double barrier = serial + slower_sum;
    const double cp = serial + pair_solve + std::max(chain[0], chain[1]);
    state.SetIterationTime(t.total);
    state.counters["wall_s"] = t.total;
    state.counters["w_guard"] = t.guard;
    state.counters["w_guardalone"] = guard_alone;
    state.counters["w_pairquery"] = pair_query;
    state.counters["w_rest"] = rest;
    state.counters["barrier_s"] = barrier;
    state.counters["cp_s"] = cp;
    state.counters["gap_s"] = barrier - cp;
    state.counters["rounds"] = rounds;
    state.counters["map_iterations"] = static_cast<double>(r.sorting.size());
    state.counters["pairs"] = static_cast<double>(r.correspondences.size());
    state.counters["err_m1"] = r.m1_as_m2_metrics.error.mean;
    state.counters["err_m2"] = r.m2_as_m1_metrics.error.mean;
  }
  state.counters["nthreads"] = threads;
  state.counters["v1"] = static_cast<double>(p->m1->num_vertices());
  state.counters["v2"] = static_cast<double>(p->m2->num_vertices());
  state.SetLabel(which == 0 ? "cow->bull" : "E1 cow->horse");
}

}  // namespace

BENCHMARK(BM_FastMapStages)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

BENCHMARK_MAIN();
