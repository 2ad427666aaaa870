// register_surface: recovering an isometric bend from a smooth least-squares start, hard
// landmarks, fold repair inside the registration, and input errors.
#include "lsmap/register/registration.h"

#include <gtest/gtest.h>

#include "lsmap/core/error.h"
#include "lsmap/lsmesh/least_squares_mesh.h"
#include "procedural.h"

namespace lsmap {
namespace {

struct BentStrip {
  // Source: a flat 4 x 1 strip (spacing 0.1). Target: the strip bent through 180 degrees, on a
  // finer, different grid (spacing 0.067). Truth: vertex i of the source belongs at bend(x_i).
  Mesh source = test::grid(41, 11, 4, 1);
  Mesh target_flat = test::grid(61, 16, 4, 1);
  Scalar rho = 4 / M_PI;
  Mesh target = target_flat.with_vertices(test::bend(target_flat.vertices(), rho));
  Points truth = test::bend(source.vertices(), rho);
  std::vector<MeshPoint> fixed;
  Points fixed_targets;

  BentStrip() {
    // Landmarks: both long edges at x = 0, 1, 2, 3, 4.
    for (int i = 0; i <= 40; i += 10)
      for (int j : {0, 10}) fixed.push_back(MeshPoint::at_vertex(j * 41 + i));
    fixed_targets.resize(static_cast<Index>(fixed.size()), 3);
    for (std::size_t k = 0; k < fixed.size(); ++k)
      fixed_targets.row(static_cast<Index>(k)) = truth.row(fixed[k].vertices[0]);
  }
  // The smooth start a least-squares mesh gives from the landmarks alone (as the pipeline's M').
  Points ls_start() const { return least_squares_mesh(source, fixed, fixed_targets); }
  Scalar mean_error(const Points& P) const { return (P - truth).rowwise().norm().mean(); }
  Scalar max_error(const Points& P) const { return (P - truth).rowwise().norm().maxCoeff(); }
};

TEST(Registration, RecoversAnIsometricBendFromASmoothStart) {
  const BentStrip s;
  const SurfaceIndex index(s.target);
  Points P = s.ls_start();
  const Scalar start_mean = s.mean_error(P);
  const RegistrationStats stats =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, P);
  const Scalar mean = s.mean_error(P), max = s.max_error(P);
  std::cout << "bent strip: start mean " << start_mean << ", registered mean " << mean << " max "
            << max << ", folds " << stats.folds_before << " -> " << stats.folds_after << ", "
            << stats.seconds << " s\n";
  EXPECT_GT(start_mean, 0.03);  // the start is far off (a third of a grid spacing)
  EXPECT_LT(mean, 0.002);       // 2 % of the grid spacing (measured 0.00085)
  EXPECT_LT(mean, start_mean / 10);
  EXPECT_LT(max, 0.01);  // measured 0.0022
  EXPECT_EQ(stats.iterations, kDefaultRegistrationIterations);
  EXPECT_EQ(static_cast<int>(stats.iteration_seconds.size()), stats.iterations);
  EXPECT_EQ(stats.folds_after, 0);
  EXPECT_GT(stats.accepted_share, 0.9);
}

TEST(Registration, ReproducesHardLandmarksExactlyIncludingPointsOnFaces) {
  BentStrip s;
  // Add a landmark inside a face, with its true image as target.
  const Index f = 123;
  const Vec3 w(0.2, 0.3, 0.5);
  const MeshPoint on = MeshPoint::on_face(s.source, f, w);
  s.fixed.push_back(on);
  s.fixed_targets.conservativeResize(s.fixed_targets.rows() + 1, 3);
  s.fixed_targets.row(s.fixed_targets.rows() - 1) = on.position(s.truth).transpose();
  const SurfaceIndex index(s.target);
  Points P = s.ls_start();
  RegistrationOptions o;
  o.iterations = 8;
  register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, P, o);
  for (std::size_t k = 0; k < s.fixed.size(); ++k)
    EXPECT_LT(
        (s.fixed[k].position(P) - s.fixed_targets.row(static_cast<Index>(k)).transpose()).norm(),
        1e-13)
        << "landmark " << k;
}

TEST(Registration, WarmupBendsTheSourceOntoTheLandmarksAsRigidlyAsPossible) {
  // From the flat strip itself (the pipeline's `aligned` start) and a data term too weak to
  // matter, the ARAP warm-up alone has to bend it most of the way onto the bent truth: the
  // landmarks pin both long edges at five places, and the bend is an isometry.
  const BentStrip s;
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.iterations = 1;
  o.stages = 1;
  o.data_weight_start = o.data_weight_end = 1e-9;
  o.repair_folds = false;
  Points cold = s.source.vertices(), warm = cold;
  const Scalar start_mean = s.mean_error(cold);
  register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, cold, o);
  o.warmup_iterations = 60;
  const RegistrationStats st =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, warm, o);
  std::cout << "warm-up: start mean " << start_mean << ", one Laplacian step " << s.mean_error(cold)
            << ", 60 ARAP iterations " << s.mean_error(warm) << " (max " << s.max_error(warm)
            << "), " << st.warmup_seconds << " s\n";
  EXPECT_GT(start_mean, 0.5);
  EXPECT_LT(s.mean_error(warm), s.mean_error(cold) / 3);
  EXPECT_LT(s.mean_error(warm), 0.03);  // under a third of the grid spacing (measured 0.019)
  EXPECT_GT(st.warmup_seconds, 0);
  for (std::size_t k = 0; k < s.fixed.size(); ++k)
    EXPECT_LT(
        (s.fixed[k].position(warm) - s.fixed_targets.row(static_cast<Index>(k)).transpose()).norm(),
        1e-13);
}

TEST(Registration, OnSheetPassPutsTheFreeVerticesOnTheTargetAndKeepsTheLandmarksExact) {
  BentStrip s;
  const Index f = 123;  // a landmark inside a face too
  const MeshPoint on = MeshPoint::on_face(s.source, f, Vec3(0.2, 0.3, 0.5));
  s.fixed.push_back(on);
  s.fixed_targets.conservativeResize(s.fixed_targets.rows() + 1, 3);
  s.fixed_targets.row(s.fixed_targets.rows() - 1) = on.position(s.truth).transpose();
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.iterations = 4;  // stopped early, so the vertices are still off the surface
  o.on_sheet_pass = false;
  Points off = s.ls_start(), snapped = off;
  const RegistrationStats a =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, off, o);
  o.on_sheet_pass = true;
  const RegistrationStats b =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, snapped, o);
  auto distances = [&](const Points& P) {
    Vector d(P.rows());
    for (Index i = 0; i < P.rows(); ++i) d[i] = index.closest_point(P.row(i).transpose()).distance;
    return d;
  };
  const Vector da = distances(off), db = distances(snapped);
  std::cout << "on-sheet pass: mean distance to the target " << da.mean() << " -> " << db.mean()
            << ", moved " << b.on_sheet_moved << " of " << b.on_sheet_candidates << ", undone "
            << b.on_sheet_undone << ", " << b.on_sheet_seconds << " s\n";
  EXPECT_EQ(a.on_sheet_moved, 0);
  EXPECT_EQ(a.on_sheet_candidates, 0);
  EXPECT_GT(da.mean(), 1e-4);  // measured 3.8e-4 (a 200th of an edge)
  EXPECT_LT(db.mean(), da.mean() / 10);
  EXPECT_GT(b.on_sheet_moved, s.source.num_vertices() / 2);
  EXPECT_LE(b.on_sheet_moved, b.on_sheet_candidates);
  EXPECT_GT(b.on_sheet_mean_move, 0);
  EXPECT_LE(b.on_sheet_folds, b.folds_after);
  for (std::size_t k = 0; k < s.fixed.size(); ++k)
    EXPECT_LT(
        (s.fixed[k].position(snapped) - s.fixed_targets.row(static_cast<Index>(k)).transpose())
            .norm(),
        1e-13)
        << "landmark " << k;
}

TEST(Registration, SerialAndParallelGiveTheSameResult) {
  const BentStrip s;
  const SurfaceIndex index(s.target);
  Points a = s.ls_start(), b = a;
  RegistrationOptions o;
  o.iterations = 6;
  register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, a, o);
  o.parallel = false;
  register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, b, o);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Registration, StopRuleEndsAConvergedStageEarlyWithTheFullBudgetsResult) {
  // The default four stages with 50 iterations each converge on the bent strip: with the stop
  // rule at 1e-3 mean edge lengths each stage ends once an iteration moves no vertex farther
  // (measured: 97 of 200 iterations), and the result is the full budget's to 1 % of an edge
  // (measured 0.3 %).
  const BentStrip s;
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.iterations = 200;
  o.stop_displacement = 0;
  Points full = s.ls_start(), stopped = full;
  const RegistrationStats a =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, full, o);
  o.stop_displacement = 1e-3;
  const RegistrationStats b =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, stopped, o);
  const Scalar edge = 0.1;  // the source's grid spacing (the start is near that size)
  const Scalar diff = (full - stopped).rowwise().norm().maxCoeff();
  std::cout << "stop rule: " << b.iterations << " of " << a.iterations
            << " iterations, max difference " << diff / edge << " edges, errors "
            << s.mean_error(full) << " / " << s.mean_error(stopped) << "\n";
  EXPECT_EQ(a.iterations, 200);
  EXPECT_EQ(a.stopped_early, 0);
  EXPECT_LT(b.iterations, 150);
  EXPECT_EQ(b.iterations + b.stopped_early, 200);
  EXPECT_EQ(static_cast<int>(b.iteration_seconds.size()), b.iterations);
  EXPECT_LT(diff, 1e-2 * edge);
  EXPECT_LT(std::abs(s.mean_error(stopped) - s.mean_error(full)),
            2e-3 * edge);  // measured 1.1e-3
}

TEST(Registration, RejectsBadInput) {
  const BentStrip s;
  const SurfaceIndex index(s.target);
  Points P = s.ls_start();
  Points wrong = P.topRows(10);
  EXPECT_THROW(register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, wrong),
               InputError);
  Points two = s.fixed_targets.topRows(2);
  EXPECT_THROW(register_surface(s.source, s.target, index, s.fixed, two, P), InputError);
  std::vector<MeshPoint> out_of_range{MeshPoint::at_vertex(100000)};
  EXPECT_THROW(register_surface(s.source, s.target, index, out_of_range, Points::Zero(1, 3), P),
               InputError);
  Points nan = P;
  nan(3, 1) = std::numeric_limits<Scalar>::quiet_NaN();
  EXPECT_THROW(register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, nan),
               InputError);
}

}  // namespace
}  // namespace lsmap
