// CholeskySolver's memory cap (SolverOptions::memory_limit_bytes): an estimate
// from the symbolic analysis, checked before the numeric factorization and
// before the conversion for updates; past the cap a ResourceError (exit code 3).

#include <gtest/gtest.h>

#include <string>

#include "lsmap/solve/cholesky.h"
#include "systems.h"

namespace lsmap {
namespace {

using test::make_mesh_system;
using test::make_torus;
using test::spread_vertices;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class MemoryKinds : public ::testing::TestWithParam<FactorKind> {};

TEST_P(MemoryKinds, EstimateIsAvailableAfterAnalyzeAndBoundsTheFactor) {
  const auto mesh = make_torus(40, 30);
  const auto sys = make_mesh_system(mesh, spread_vertices(1200, 12));
  SolverOptions options;
  options.kind = GetParam();
  CholeskySolver solver(options);
  EXPECT_EQ(solver.estimated_factor_bytes(), 0u);
  solver.analyze(sys.K);
  const std::size_t estimate = solver.estimated_factor_bytes();
  const double nnz = static_cast<double>(solver.factor_nnz());
  // At least one double per stored entry; not wildly more than a value, an
  // index and the growth slack per entry (plus the O(n) arrays).
  EXPECT_GE(static_cast<double>(estimate), 8.0 * nnz);
  EXPECT_LE(static_cast<double>(estimate), 40.0 * nnz + 200.0 * 1200);
  solver.factorize(sys.K);
  EXPECT_EQ(solver.estimated_factor_bytes(), estimate);  // from the analysis, unchanged
}

TEST_P(MemoryKinds, TinyCapRefusesBeforeFactorizingWithTheEstimate) {
  const auto mesh = make_torus(40, 30);
  const auto sys = make_mesh_system(mesh, spread_vertices(1200, 12));
  SolverOptions options;
  options.kind = GetParam();
  options.memory_limit_bytes = 1024;  // 1 KiB: far below any factor of 1200 rows
  CholeskySolver solver(options);
  std::string what;
  try {
    solver.compute(sys.K);
    ADD_FAILURE() << "no exception";
  } catch (const ResourceError& e) {
    what = e.what();
    EXPECT_EQ(e.exit_code(), ExitCode::bad_input);
  }
  EXPECT_TRUE(contains(what, "CholeskySolver::factorize")) << what;
  EXPECT_TRUE(contains(what, "the Cholesky factor needs an estimated")) << what;
  EXPECT_TRUE(contains(what, "iB (factor nnz")) << what;
  EXPECT_TRUE(contains(what, "above the memory cap of 1 KiB")) << what;
  // Refused before anything numeric happened: the analysis stays, no factor.
  EXPECT_TRUE(solver.analyzed());
  EXPECT_FALSE(solver.factorized());
  EXPECT_GT(solver.estimated_factor_bytes(), 1024u);
}

TEST_P(MemoryKinds, GenerousCapFactorizesAndSolves) {
  const auto mesh = make_torus(40, 30);
  const auto sys = make_mesh_system(mesh, spread_vertices(1200, 12));
  SolverOptions options;
  options.kind = GetParam();
  options.memory_limit_bytes = std::size_t{1} << 30;  // 1 GiB
  CholeskySolver solver(options);
  solver.compute(sys.K);
  ASSERT_TRUE(solver.factorized());
  const Matrix X = solver.solve(sys.rhs);
  EXPECT_LT(test::relative_residual(sys.K, X, sys.rhs), 1e-8);
}

TEST_P(MemoryKinds, CapIsExactlyTheEstimate) {
  const auto mesh = make_torus(20, 15);
  const auto sys = make_mesh_system(mesh, spread_vertices(300, 6));
  SolverOptions options;
  options.kind = GetParam();
  CholeskySolver measure(options);
  measure.analyze(sys.K);
  const std::size_t estimate = measure.estimated_factor_bytes();
  options.memory_limit_bytes = estimate;  // at the cap: allowed
  CholeskySolver at(options);
  EXPECT_NO_THROW(at.compute(sys.K));
  options.memory_limit_bytes = estimate - 1;  // one byte below: refused
  CholeskySolver below(options);
  EXPECT_THROW(below.compute(sys.K), ResourceError);
}

INSTANTIATE_TEST_SUITE_P(Solve, MemoryKinds,
                         ::testing::Values(FactorKind::supernodal, FactorKind::simplicial),
                         [](const auto& info) { return to_string(info.param); });

TEST(MemoryLimit, ConversionForUpdatesIsCheckedToo) {
  // A supernodal factor that fits, but not together with the simplicial copy
  // the first update() converts it to.
  const auto mesh = make_torus(40, 30);
  const auto sys = make_mesh_system(mesh, spread_vertices(1200, 12));
  CholeskySolver measure;
  measure.analyze(sys.K);
  SolverOptions options;
  options.memory_limit_bytes = measure.estimated_factor_bytes() + 16;
  CholeskySolver solver(options);
  solver.compute(sys.K);
  SparseMatrix C(1200, 1);
  C.insert(5, 0) = 1e6;
  C.makeCompressed();
  std::string what;
  try {
    solver.update(C);
    ADD_FAILURE() << "no exception";
  } catch (const ResourceError& e) {
    what = e.what();
  }
  EXPECT_TRUE(contains(what, "converting the Cholesky factor for updates")) << what;
  EXPECT_TRUE(solver.factorized());  // the factor is untouched and still usable
  EXPECT_NO_THROW(solver.solve(sys.rhs));
}

TEST(MemoryLimit, ZeroMeansNoCap) {
  const auto mesh = make_torus(20, 15);
  const auto sys = make_mesh_system(mesh, spread_vertices(300, 6));
  SolverOptions options;
  options.memory_limit_bytes = 0;
  CholeskySolver solver(options);
  EXPECT_NO_THROW(solver.compute(sys.K));
}

TEST(FormatBytes, BinaryUnits) {
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(1024), "1 KiB");
  EXPECT_EQ(format_bytes(1.5 * 1024 * 1024 * 1024), "1.5 GiB");
  EXPECT_EQ(format_bytes(31.2 * 1024.0 * 1024 * 1024), "31.2 GiB");
}

}  // namespace
}  // namespace lsmap
