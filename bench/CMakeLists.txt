# Google Benchmark executables. Run from the build folder, e.g.
#   bench/bench_kernels --benchmark_filter=Factorize
# Meshes come from CGAL's data set (scripts/setup.sh) and ../shared/data.
set(LSMAP_BENCH_CGAL_DIR "${PROJECT_SOURCE_DIR}/.cache/cgal-data/data/meshes")
set(LSMAP_BENCH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared/data")
add_executable(bench_kernels kernels.cpp)
target_link_libraries(bench_kernels PRIVATE lsmap::engine benchmark::benchmark lsmap_build_flags)
target_compile_definitions(bench_kernels PRIVATE
  LSMAP_BENCH_CGAL_DIR="${LSMAP_BENCH_CGAL_DIR}" LSMAP_BENCH_SHARED_DIR="${LSMAP_BENCH_SHARED_DIR}")

# Issue 16 item 4: fast mode's map of a real pair with per-side stage times
# (bench/task_graph.sh runs it at 1 and 2 threads, alternating).
add_executable(bench_stages stages.cpp)
target_link_libraries(bench_stages PRIVATE lsmap::engine benchmark::benchmark lsmap_build_flags)
target_compile_definitions(bench_stages PRIVATE
  LSMAP_BENCH_CGAL_DIR="${LSMAP_BENCH_CGAL_DIR}" LSMAP_BENCH_SHARED_DIR="${LSMAP_BENCH_SHARED_DIR}"
  LSMAP_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
