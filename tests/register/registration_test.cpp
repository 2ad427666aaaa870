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
  // The defaults, and the coarse stages with the freeze (a landmark's corners have no data term
  // in either, and the final shift is the same).
  for (const bool cheap : {false, true}) {
    Points P = s.ls_start();
    RegistrationOptions o;
    o.iterations = 8;
    if (cheap) {
      o.coarse_stages = 3;
      o.freeze_iterations = 1;
      o.freeze_displacement = 0.5;
    }
    register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, P, o);
    for (std::size_t k = 0; k < s.fixed.size(); ++k)
      EXPECT_LT(
          (s.fixed[k].position(P) - s.fixed_targets.row(static_cast<Index>(k)).transpose()).norm(),
          1e-13)
          << "landmark " << k << (cheap ? ", coarse stages and freeze" : "");
  }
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
  for (const bool cheap : {false, true}) {  // the defaults; the coarse stages with the freeze
    Points a = s.ls_start(), b = a;
    RegistrationOptions o;
    o.iterations = cheap ? 24 : 6;
    if (cheap) {
      o.coarse_stages = 3;
      o.freeze_iterations = 1;
      o.freeze_displacement = 0.05;
    }
    const RegistrationStats sa =
        register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, a, o);
    o.parallel = false;
    const RegistrationStats sb =
        register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, b, o);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(sa.frozen_pairs, sb.frozen_pairs);
    if (cheap) {
      EXPECT_GT(sa.frozen_pairs, 0);
    }
  }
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

TEST(Registration, CoarseEarlyStagesQueryASubsampleAndStillRecoverTheBend) {
  // The three stiff stages on the 1-ring independent set (about a quarter of the vertices), the
  // last one on all: fewer queries, and the bend is recovered within the bounds of the full
  // data term (RecoversAnIsometricBendFromASmoothStart).
  const BentStrip s;
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.coarse_stages = 0;
  o.freeze_iterations = 0;
  Points full = s.ls_start(), coarse = full;
  const RegistrationStats a =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, full, o);
  o.coarse_stages = 3;
  const RegistrationStats b =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, coarse, o);
  std::cout << "coarse stages: " << b.coarse_data_vertices << " of " << b.data_vertices
            << " data vertices, queries " << b.queries << " vs " << a.queries << ", mean error "
            << s.mean_error(coarse) << " vs " << s.mean_error(full) << ", max "
            << s.max_error(coarse) << "\n";
  EXPECT_EQ(a.coarse_stages, 0);
  EXPECT_EQ(a.coarse_data_vertices, a.data_vertices);
  EXPECT_EQ(b.coarse_stages, 3);
  EXPECT_GT(b.coarse_data_vertices, b.data_vertices / 6);
  EXPECT_LT(b.coarse_data_vertices, b.data_vertices / 2);
  // 10 iterations per stage: a queries every unlocked data vertex 40 times, b 10 times, plus
  // its unlocked coarse vertices 30 times.
  ASSERT_EQ(a.queries % 40, 0);
  const Index fine = a.queries / 40;
  EXPECT_EQ((b.queries - 10 * fine) % 30, 0);
  EXPECT_LT(b.queries, a.queries / 2);
  EXPECT_EQ(b.frozen_pairs, 0);
  EXPECT_LT(s.mean_error(coarse), 0.002);
  EXPECT_LT(s.max_error(coarse), 0.01);
  EXPECT_EQ(b.folds_after, 0);
  // The last stage always has every data vertex; both are off by default.
  o.stages = 2;
  o.coarse_stages = 5;
  EXPECT_EQ(o.resolved().coarse_stages, 1);
  const RegistrationOptions defaults;
  EXPECT_EQ(defaults.resolved().coarse_stages, kDefaultCoarseStages);
  EXPECT_EQ(defaults.resolved().coarse_rings, kDefaultCoarseRings);
  EXPECT_EQ(defaults.resolved().freeze_iterations, 0);  // off
}

TEST(Registration, AFrozenVertexIsQueriedAgainWhenItOrANeighbourMoves) {
  const Mesh g = test::grid(5, 5, 1, 1);
  const ArapModel m = make_arap_model(g);
  const Index n = g.num_vertices();
  std::vector<std::uint8_t> flags(static_cast<std::size_t>(n), 0);
  std::vector<SurfacePoint> hits(static_cast<std::size_t>(n));
  for (SurfacePoint& h : hits) h.face = 0;
  std::vector<int> steady(static_cast<std::size_t>(n), 3);
  const Points anchors = g.vertices();
  Points P = anchors;
  const Scalar length = 0.01;  // a 40th of the grid spacing
  auto frozen = [&] { return frozen_vertices(m.W, flags, hits, steady, P, anchors, length, 3); };
  for (std::uint8_t f : frozen()) EXPECT_EQ(f, 1);
  // The centre (12) moves by more than the length: it and its neighbours are queried again.
  P(12, 2) += 2 * length;
  std::vector<std::uint8_t> near(static_cast<std::size_t>(n), 0);
  near[12] = 1;
  for (Index f = 0; f < g.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (g.faces()(f, c) == 12)
        for (int e = 0; e < 3; ++e) near[static_cast<std::size_t>(g.faces()(f, e))] = 1;
  const std::vector<std::uint8_t> after = frozen();
  Index thawed = 0;
  for (Index i = 0; i < n; ++i) {
    EXPECT_EQ(after[static_cast<std::size_t>(i)], near[static_cast<std::size_t>(i)] ? 0 : 1)
        << "vertex " << i;
    thawed += near[static_cast<std::size_t>(i)];
  }
  EXPECT_GE(thawed, 7);  // the centre and its (at least six) neighbours
  // Less than the length: still frozen.
  P(12, 2) = anchors(12, 2) + 0.5 * length;
  for (std::uint8_t f : frozen()) EXPECT_EQ(f, 1);
  // Not steady long enough, no data term, no last hit: never frozen.
  steady[0] = 2;
  flags[1] |= kSkipVertex;
  hits[2].face = -1;
  const std::vector<std::uint8_t> rules = frozen();
  EXPECT_EQ(rules[0], 0);
  EXPECT_EQ(rules[1], 0);
  EXPECT_EQ(rules[2], 0);
  EXPECT_EQ(rules[3], 1);
  EXPECT_THROW(frozen_vertices(m.W, flags, hits, steady, P.topRows(3), anchors, length, 3),
               InputError);
}

TEST(Registration, FreezeReusesSettledPairsAndKeepsTheResult) {
  // 200 iterations: the strip settles within each stage, so most later queries are frozen; the
  // result stays that of the unfrozen run to a small fraction of an edge.
  const BentStrip s;
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.iterations = 200;
  o.coarse_stages = 0;
  o.freeze_iterations = 0;
  Points full = s.ls_start(), frozen = full;
  const RegistrationStats a =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, full, o);
  o.freeze_iterations = 3;
  const RegistrationStats b =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, frozen, o);
  const Scalar edge = 0.1;
  const Scalar diff = (full - frozen).rowwise().norm().maxCoeff();
  std::cout << "freeze: " << b.queries << " queries + " << b.frozen_pairs << " frozen pairs ("
            << a.queries << " without), max difference " << diff / edge << " edges, errors "
            << s.mean_error(full) << " / " << s.mean_error(frozen) << "\n";
  EXPECT_EQ(a.frozen_pairs, 0);
  EXPECT_EQ(b.queries + b.frozen_pairs, a.queries);
  EXPECT_GT(b.frozen_pairs, a.queries / 4);
  EXPECT_LT(diff, 1e-2 * edge);
  EXPECT_LT(s.mean_error(frozen), 0.002);
  EXPECT_EQ(b.folds_after, 0);
}

TEST(Registration, ClosedFormRotationsGiveTheSvdsResult) {
  // The closed-form polar factors are the SVD's rotations up to round-off, so the registration
  // (40 iterations, fold repair) ends where the SVD's does; a wrong sign or a missed reflection
  // would move it by a grid spacing.
  const BentStrip s;
  const SurfaceIndex index(s.target);
  Points svd = s.ls_start(), closed = svd;
  RegistrationOptions o;
  o.closed_form_rotations = false;  // the default is on
  register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, svd, o);
  o.closed_form_rotations = true;
  const RegistrationStats b =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, closed, o);
  const Scalar diff = (svd - closed).rowwise().norm().maxCoeff();
  std::cout << "closed-form rotations: max difference " << diff << ", rotations "
            << b.rotation_seconds << " s\n";
  EXPECT_LT(diff, 1e-9);
  EXPECT_LT(s.mean_error(closed), 0.002);
  // A start folded over itself (every other column mirrored through the strip's plane) has
  // one-ring frames with det S < 0, where both must flip the weakest direction alike.
  Points folded = s.ls_start();
  for (Index i = 0; i < folded.rows(); i += 2) folded(i, 2) = -folded(i, 2) + 0.05;
  Points fa = folded, fb = folded;
  o.iterations = 4;
  o.repair_folds = false;
  o.closed_form_rotations = false;
  register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, fa, o);
  o.closed_form_rotations = true;
  register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, fb, o);
  EXPECT_LT((fa - fb).rowwise().norm().maxCoeff(), 1e-9);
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

// Bit for bit: every coordinate the same double.
bool same_bits(const Points& a, const Points& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

TEST(RegistrationSystem, StartsSideBySideGiveExactlyWhatStartsInTurnGive) {
  // With `parallel` the starts of a stage run side by side (each its own state and scratch, the
  // stage's factor shared and only read); without it one after the other. The maps and the
  // counts must be the same to the last bit.
  const BentStrip s;
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.iterations = 10;
  const Points ls = s.ls_start(), flat = s.source.vertices();
  std::vector<Points> maps[2];
  std::vector<RegistrationStats> stats[2];
  for (int k = 0; k < 2; ++k) {
    o.parallel = k == 1;
    RegistrationSystem system(s.source, s.target, index, s.fixed, s.fixed_targets, o);
    maps[k] = {ls, flat};
    stats[k] = system.register_starts({{&maps[k][0], -1}, {&maps[k][1], 12}});
    EXPECT_EQ(system.factorizations(), 4 + 1);
  }
  for (int j = 0; j < 2; ++j) {
    EXPECT_TRUE(same_bits(maps[0][j], maps[1][j])) << j;
    EXPECT_EQ(stats[0][j].iterations, stats[1][j].iterations);
    EXPECT_EQ(stats[0][j].queries, stats[1][j].queries);
    EXPECT_EQ(stats[0][j].folds_after, stats[1][j].folds_after);
    EXPECT_EQ(stats[0][j].mean_distance, stats[1][j].mean_distance);
  }
  EXPECT_FALSE(same_bits(maps[1][0], maps[1][1]));
}

TEST(RegistrationSystem, StartsTogetherGiveExactlyWhatSeparateRegistrationsGive) {
  // The pipeline's `best` start: one side registered from a least-squares map and from the mesh
  // itself with a warm-up, then a retry from a third start. Through one system the analysis is
  // done once and each stage factorized once for the two starts together; the maps must be
  // those of separate register_surface() calls to the last bit. The source has a vertex no face
  // references, at a different place in each start: it stays where its start put it (its hard
  // row's right-hand side is the start's, not shared).
  const BentStrip s;
  Points V = s.source.vertices();
  V.conservativeResize(V.rows() + 1, 3);
  V.row(V.rows() - 1) = Vec3(9, 9, 9).transpose();
  const Mesh source(V, s.source.faces());
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.iterations = 10;  // 4 stages of 3, 3, 2, 2: the stages' split is per start too
  // register_starts() does not untangle (the pipeline untangles the map it keeps), while
  // register_surface() does when the option is on: compare the two without it.
  o.untangle_regions = false;
  const int warmup = 12;
  auto with_loose = [&](Points P, Scalar at) {
    P.conservativeResize(P.rows() + 1, 3);
    P.row(P.rows() - 1) = Vec3(at, -at, 2 * at).transpose();
    return P;
  };
  const Points ls = with_loose(s.ls_start(), 5), flat = with_loose(s.source.vertices(), 7);
  const Points third = with_loose(0.5 * (s.ls_start() + s.source.vertices()), 3);

  Points ref_ls = ls, ref_flat = flat, ref_third = third;
  const RegistrationStats st_ls =
      register_surface(source, s.target, index, s.fixed, s.fixed_targets, ref_ls, o);
  RegistrationOptions ow = o;
  ow.warmup_iterations = warmup;
  const RegistrationStats st_flat =
      register_surface(source, s.target, index, s.fixed, s.fixed_targets, ref_flat, ow);
  register_surface(source, s.target, index, s.fixed, s.fixed_targets, ref_third, o);

  RegistrationSystem system(source, s.target, index, s.fixed, s.fixed_targets, o);
  EXPECT_EQ(system.analyses(), 1);
  EXPECT_EQ(system.factorizations(), 0);
  Points a = ls, b = flat, c = third;
  const std::vector<RegistrationStats> st = system.register_starts({{&a, -1}, {&b, warmup}});
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(system.analyses(), 1);
  EXPECT_EQ(system.factorizations(), 4 + 1);  // the stages once, W + hard rows for the warm-up
  EXPECT_TRUE(same_bits(a, ref_ls));
  EXPECT_TRUE(same_bits(b, ref_flat));
  EXPECT_FALSE(same_bits(a, b));
  EXPECT_NEAR(a(a.rows() - 1, 0), 5, 1e-9);  // the loose vertex stays at its own start
  EXPECT_NEAR(b(b.rows() - 1, 0), 7, 1e-9);
  EXPECT_EQ(st[0].iterations, st_ls.iterations);
  EXPECT_EQ(st[1].iterations, st_flat.iterations);
  EXPECT_EQ(st[0].queries, st_ls.queries);
  EXPECT_EQ(st[1].queries, st_flat.queries);
  EXPECT_EQ(st[1].folds_after, st_flat.folds_after);
  EXPECT_GT(st[1].warmup_seconds, 0);
  EXPECT_EQ(st[0].warmup_seconds, 0);
  EXPECT_GT(st[0].setup_seconds, 0);  // the shared setup is the first start's
  EXPECT_EQ(st[1].setup_seconds, 0);

  // The retry: the kept system refactorizes its stages, but does not analyze again.
  system.register_start(c);
  EXPECT_TRUE(same_bits(c, ref_third));
  EXPECT_EQ(system.analyses(), 1);
  EXPECT_EQ(system.factorizations(), 5 + 4);
  EXPECT_EQ(system.on_sheet_factorizations(), 1);  // the on-sheet pass's, shared by all three

  Points wrong = ls.topRows(10);
  EXPECT_THROW(system.register_start(wrong), InputError);
  EXPECT_THROW(system.register_starts({{nullptr, -1}}), InputError);
  EXPECT_THROW(RegistrationSystem(source, s.target, index, s.fixed, s.fixed_targets.topRows(2)),
               InputError);
}

TEST(RegistrationSystem, ADeferredStartIsFinishedExactlyAsWithoutTheDeferral) {
  // The pipeline's early pair decision: both starts stop after their stages (no fold repair,
  // on-sheet pass or exact landmarks yet), the caller compares them and finishes one. The
  // finished one must be the undeferred registration to the last bit, whichever it is and
  // wherever its positions have moved to meanwhile; the other is dropped.
  const BentStrip s;
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.iterations = 8;
  const int warmup = 12;
  const Points ls = s.ls_start(), flat = s.source.vertices();
  Points ref_ls = ls, ref_flat = flat;
  RegistrationSystem full(s.source, s.target, index, s.fixed, s.fixed_targets, o);
  const std::vector<RegistrationStats> st_full =
      full.register_starts({{&ref_ls, -1}, {&ref_flat, warmup}});

  for (int which : {0, 1}) {
    RegistrationSystem system(s.source, s.target, index, s.fixed, s.fixed_targets, o);
    Points a = ls, b = flat;
    RegistrationStart sa{&a, -1}, sb{&b, warmup};
    sa.defer_finish = sb.defer_finish = true;
    const std::vector<RegistrationStats> st = system.register_starts({sa, sb});
    EXPECT_EQ(system.deferred(), 2);
    EXPECT_EQ(system.on_sheet_factorizations(), 0);  // no pass ran yet
    EXPECT_EQ(st[0].iterations, 0);                  // set by the finish
    EXPECT_EQ(st[0].on_sheet_seconds, 0);
    // After the stages, before the finish: not the finished map yet.
    EXPECT_FALSE(same_bits(which == 0 ? a : b, which == 0 ? ref_ls : ref_flat));
    Points moved = std::move(which == 0 ? a : b);  // the caller's object moves
    const RegistrationStats done = system.finish_deferred(which, moved);
    EXPECT_TRUE(same_bits(moved, which == 0 ? ref_ls : ref_flat));
    EXPECT_EQ(done.iterations, st_full[static_cast<std::size_t>(which)].iterations);
    EXPECT_EQ(done.folds_after, st_full[static_cast<std::size_t>(which)].folds_after);
    EXPECT_EQ(done.on_sheet_moved, st_full[static_cast<std::size_t>(which)].on_sheet_moved);
    EXPECT_GE(done.seconds, st[static_cast<std::size_t>(which)].seconds);
    EXPECT_EQ(system.deferred(), 1);
    EXPECT_EQ(system.on_sheet_factorizations(), 1);
    EXPECT_THROW(system.finish_deferred(1, moved), UsageError);  // one left: index 0 only
    Points short_rows = ls.topRows(10);
    EXPECT_THROW(system.finish_deferred(0, short_rows), InputError);
    system.discard_deferred();
    EXPECT_EQ(system.deferred(), 0);
    EXPECT_THROW(system.finish_deferred(0, moved), UsageError);
  }
}

TEST(Registration, WarmupStopRuleEndsTheWarmupOnceItSettles) {
  // The bent strip from the flat source: the warm-up's largest displacement falls from about the
  // strip's size to a small fraction of an edge. At 0 every one of the 200 iterations runs; at
  // 1e-2 mean edges it stops well before. ARAP creeps: a small last move does not mean that
  // little is left (measured: stopped after 69, 0.009 from the full warm-up, 9 % of the spacing),
  // which is why the rule is off by default.
  const BentStrip s;
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.iterations = 1;
  o.stages = 1;
  o.data_weight_start = o.data_weight_end = 1e-9;
  o.repair_folds = false;
  o.on_sheet_pass = false;
  o.warmup_iterations = 200;
  o.warmup_stop_displacement = 0;
  Points full = s.source.vertices(), stopped = full;
  const RegistrationStats st_full =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, full, o);
  o.warmup_stop_displacement = 1e-2;
  const RegistrationStats st =
      register_surface(s.source, s.target, index, s.fixed, s.fixed_targets, stopped, o);
  std::cout << "warm-up stop rule: " << st.warmup_done << " of 200 iterations (last move "
            << st.warmup_last_displacement << " edges), mean difference "
            << (stopped - full).rowwise().norm().mean() << "\n";
  EXPECT_EQ(st_full.warmup_done, 200);
  EXPECT_LT(st.warmup_done, 200);
  EXPECT_GT(st.warmup_done, 1);
  EXPECT_LE(st.warmup_last_displacement, 1e-2);
  EXPECT_GT(st_full.warmup_last_displacement, 0);
  EXPECT_LT((stopped - full).rowwise().norm().mean(), 0.15 * 0.1);  // spacing 0.1
  EXPECT_LT(s.mean_error(stopped), 0.03);
}

TEST(Registration, WarmupOnTheFirstStagesFactorSavesAFactorizationAndBendsAlike) {
  // warmup_shares_stage_factor: the warm-up solves with stage 0's matrix (a proximal ARAP step,
  // its weight lambda_0 A_i / A), so the system factorizes once less; the result is near the
  // warm-up on W + hard rows, not the same bits.
  const BentStrip s;
  const SurfaceIndex index(s.target);
  RegistrationOptions o;
  o.iterations = 8;
  o.warmup_iterations = 30;
  Points own = s.source.vertices(), shared = own;
  RegistrationSystem a(s.source, s.target, index, s.fixed, s.fixed_targets, o);
  a.register_start(own);
  o.warmup_shares_stage_factor = true;
  RegistrationSystem b(s.source, s.target, index, s.fixed, s.fixed_targets, o);
  const RegistrationStats st = b.register_start(shared);
  EXPECT_EQ(a.factorizations(), 4 + 1);
  EXPECT_EQ(b.factorizations(), 4);
  EXPECT_EQ(st.warmup_done, 30);
  EXPECT_FALSE(same_bits(own, shared));
  EXPECT_LT((own - shared).rowwise().norm().mean(), 0.01 * 0.1);
  EXPECT_LT(s.mean_error(shared), 0.03);
}

}  // namespace
}  // namespace lsmap
