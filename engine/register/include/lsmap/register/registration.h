#pragma once
/// @file registration.h
/// Non-rigid registration of M' (the least-squares map: the source's connectivity, positions
/// near the target) onto the target surface, keeping the source's local shape: non-rigid ICP
/// with an as-rigid-as-possible shape term (arap.h), a closest-point data term on the target's
/// triangles (correspondences.h), hard landmark constraints, a stiffness continuation, and a
/// fold repair at the end (folds.h). docs/registration.md gives the method, the defaults and
/// the measurements behind them.
///
/// Energy minimised at each iteration, for fixed closest points c_i and rotations R_i:
///   E(p) = E_ARAP(p; R) + lambda * sum_i (A_i / A) |p_i - c_i|^2 + alpha^2 |S p - f|^2,
/// A_i the source's vertex areas (A their sum), S the landmark rows (barycentric weights), f their
/// targets. lambda is dimensionless: at n vertices of equal area a vertex's data weight is
/// lambda / n against cotangent edge weights of about 0.6, and the balance is the same at every
/// resolution. Rejected pairs keep their weight with c_i = p_i (their current position), so the
/// matrix W + lambda diag(A_i / A) + alpha^2 S^T S stays fixed within a stage.

#include <cstddef>
#include <memory>
#include <vector>

#include "lsmap/core/progress.h"
#include "lsmap/mesh/mesh_point.h"
#include "lsmap/register/arap.h"
#include "lsmap/register/consistency.h"
#include "lsmap/register/correspondences.h"
#include "lsmap/register/folds.h"
#include "lsmap/register/on_sheet.h"
#include "lsmap/register/polish.h"
#include "lsmap/register/reembed.h"
#include "lsmap/register/relax.h"
#include "lsmap/register/untangle.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

/// Options of register_surface(). Zero / negative fields mean "the tuned default".
struct RegistrationOptions {
  int iterations = 0;  ///< 0: the tuned default (kDefaultRegistrationIterations)
  bool repair_folds = true;
  bool parallel = true;                ///< TBB inside (closest points, rotations)
  std::size_t memory_limit_bytes = 0;  ///< cap on the Cholesky factor (0: none)
  ProgressCallback progress;

  /// Continuation stages: lambda goes geometrically from data_weight_start to data_weight_end
  /// over this many stages, iterations / stages each; one numeric refactorization per stage.
  int stages = 0;                ///< 0: default 4
  Scalar data_weight_start = 0;  ///< lambda of the first stage (0: default)
  Scalar data_weight_end = 0;    ///< lambda of the last stage (0: default)
  /// Rest shape: the source scaled by this factor (0: sqrt(area(target) / area(source)), so a
  /// pair of different sizes is registered at the target's size).
  Scalar rest_scale = 0;
  /// Landmark weight alpha^2, relative to the mean diagonal of W (as the least-squares meshes'
  /// alpha = 1e6 against unitless Laplacians).
  Scalar constraint_weight = 1e12;
  /// Meshes with more vertices than this get the data term on an even subsample of at most
  /// this many (greedy independent sets of the k-ring graph); the others follow through the
  /// shape term. 0: every vertex.
  Index max_data_vertices = 50000;
  /// Weight beta of the coverage term (coverage_pulls(), correspondences.h) against the closest
  /// points in [0, 1]: a vertex with both kinds of pair is pulled to (1 - beta) c_i +
  /// beta (p_i + r_i), with only one kind to that one. 0: off (no index over M' per iteration).
  Scalar coverage_weight = 0;
  /// Sweeps of Laplacian smoothing (uniform weights, step 1/2, the locked vertices fixed)
  /// applied to the start before the first iteration: an enriched M' has local folds that the
  /// first local step would otherwise fit rotations to (and keep). 0: none.
  int presmooth_iterations = 0;
  /// Pure ARAP local/global iterations (landmarks hard, no data term, no closest points) run on
  /// the start before the first stage: from a start that is the source itself, similarity-fitted
  /// to the landmarks, they bend it onto the landmarks as rigidly as possible. 0: none.
  int warmup_iterations = 0;
  /// Stop rule of the warm-up: it ends before warmup_iterations once an iteration moves no
  /// vertex farther than this fraction of the start's mean edge length (pure ARAP with hard
  /// landmarks descends its energy, so unlike the data stages its displacement settles).
  /// 0: every warm-up iteration runs; negative: the default (kDefaultWarmupStopDisplacement).
  Scalar warmup_stop_displacement = -1;
  /// The warm-up solves with the first stage's factor (W + the hard rows + lambda_0 diag(A_i/A),
  /// its data targets the current positions: a proximal ARAP step with the same minimum) instead
  /// of a factorization of its own of W + the hard rows: one numeric factorization less per
  /// system. Changes the warm-up's path slightly (the proximal weight lambda_0 A_i / A).
  bool warmup_shares_stage_factor = false;
  /// Stop rule: a stage ends before its iterations are spent once an iteration moves no vertex
  /// farther than this fraction of the start's mean edge length (the remaining ones of that
  /// stage are skipped, not carried over). 0: every iteration runs; negative: the default
  /// (kDefaultRegistrationStopDisplacement).
  Scalar stop_displacement = -1;
  /// The on-sheet pass (on_sheet.h) after the fold repair: each free vertex with an accepted
  /// pair on its own sheet is put on it, undone where a face would turn over or a fold appear.
  /// On by default: it lowered the GT error and M1''s flipped share on all ten shared GT pairs
  /// (docs/registration.md, "Flips: the on-sheet pass").
  bool on_sheet_pass = true;
  /// The region untangle (untangle.h) of the registered M': edge-connected regions of faces
  /// flipped against the target are restarted from their rest shape fitted to the ring around
  /// them and re-registered alone, kept where they flip less. register_surface() runs it after
  /// the on-sheet pass; RegistrationSystem::register_starts() does not (the pipeline untangles
  /// the map it keeps, RegistrationSystem::untangle()). On by default since the fresh-set
  /// check (docs/registration.md, "Flips: region untangle (engineer F)" and "The fresh set").
  bool untangle_regions = true;
  /// Coarse-to-fine data term: the first `coarse_stages` stages (the stiff ones) query closest
  /// points only on an even subsample of the data vertices, a greedy independent set of the
  /// `coarse_rings`-ring graph (with their area shares renormalised, so lambda keeps its
  /// meaning); the later stages on all of them. Capped at stages - 1, so the last stage always
  /// sees every data vertex (so any count >= stages - 1 means every stage but the last). 0: off;
  /// negative: the default (kDefaultCoarseStages).
  int coarse_stages = -1;
  /// Rings of the coarse subsample (k of the k-ring independent set, added to the rings of the
  /// large-mesh subsample of max_data_vertices). 1 keeps about a quarter of a triangle mesh's
  /// vertices, 2 about a tenth. 0: the default (kDefaultCoarseRings).
  int coarse_rings = 0;
  /// Per-vertex freeze: a data vertex whose closest face stayed the same and which moved less
  /// than freeze_displacement over `freeze_iterations` consecutive queries is not queried
  /// again (its last pair, accepted or not, is reused) until it or one of its neighbours moves
  /// farther than freeze_displacement from where its own pair was last computed. 0: off;
  /// negative: the default (kDefaultFreezeIterations).
  int freeze_iterations = -1;
  /// The freeze's length, as a fraction of the start's mean edge length (0: the default,
  /// kDefaultFreezeDisplacement).
  Scalar freeze_displacement = 0;
  /// Local step: the polar factors from a closed-form 3x3 eigensolver of S^T S instead of
  /// fit_rotations()' Jacobi SVD (the same rotations up to round-off; vertices whose second
  /// singular value is below 1e-3 of the first still take the SVD). false: the SVD everywhere.
  /// On by default: 3-4x cheaper rotations, the same maps but for round-off
  /// (docs/registration.md, "Cheaper iterations").
  bool closed_form_rotations = true;
  /// The two-sided consistency step (consistency.h) at the end of the pipeline's registration
  /// of both sides (SurfaceMapper::register_sides): regions where a side's M' disagrees with the
  /// inverse estimate from the other side's M', and the inverse estimate flips fewer faces, are
  /// re-solved towards it; kept only under the keep rule. On by default: better or equal GT on
  /// the training, held-out and fresh pairs at no more flips (docs/registration.md, "Two-sided
  /// consistency (engineer K)"). register_surface() (one side) never runs it.
  bool consistency_pass = true;
  ConsistencyOptions consistency;  ///< used when consistency_pass or average_pass
  /// The averaging pass of the consistency step (ConsistencyOptions::average), after the
  /// trust-rule pass: each kept M' is re-solved as a whole towards the midpoint
  /// (average_weight) of itself and the inverse estimate from the other side's M', kept only where
  /// it flips no more (the consistency guard and the keep rule). On by default: better or equal GT
  /// on every training, held-out and fresh pair at no more flips, fewer on the demo and E1
  /// (docs/registration.md, "Averaging both maps"). register_surface() never runs it.
  bool average_pass = true;
  Scalar average_weight = 0.5;  ///< the fraction of the way to the inverse estimate
  /// The surface relaxation (relax.h) at the very end of the pipeline's registration, after the
  /// consistency step: the flipped and folded faces' vertices plus rings relaxed toward their
  /// neighbours on the target's surface, kept per part by a guard and per side under the keep
  /// rule (flipped share must drop). On by default: fewer flipped faces on every side of the
  /// training and held-out pairs and E1 at a GT mean within 0.0002 (docs/registration.md, "Flips:
  /// surface relaxation (engineer A)"). register_surface() (one side) never runs it.
  bool relax_flips = true;
  RelaxOptions relax;  ///< used when relax_flips
  /// The local re-embedding (reembed.h) after the surface relaxation: each part of what is still
  /// flipped or folded, plus rings, flattened onto a plane, embedded there by a Tutte solve with
  /// its rim fixed and lifted back onto the target along the plane's normal (a part too curved
  /// for a plane: solved in space and lifted along that membrane's normals); kept per part by a
  /// guard and per side under the keep rule (flipped share must drop). On by default since the
  /// lead's check on the fresh set (docs/registration.md, "Flips: local re-embedding (engineer
  /// A)"). register_surface() never runs it.
  bool reembed_flips = true;
  ReembedOptions reembed;  ///< used when reembed_flips
  /// The vertex polish (polish.h) after the local re-embedding: each free vertex of a flipped or
  /// folded face moved on the target toward its neighbours' average where, counted exactly on
  /// the faces the move changes, no face is newly flipped and flipped + folded faces drop; kept
  /// per side under the keep rule (flipped share no higher). On by default: fewer flipped and
  /// fewer folded faces on every side of the four training and two held-out pairs, E1 and the
  /// demo, GT mean within 0.00001 (docs/registration.md, "Flips and folds: the vertex polish
  /// (engineer F)"). register_surface() never runs it.
  bool polish_flips = true;
  PolishOptions polish;  ///< used when polish_flips
  CorrespondenceOptions correspondences;
  ArapWeightOptions weights;
  FoldRepairOptions fold_repair;
  OnSheetOptions on_sheet;   ///< used when on_sheet_pass
  UntangleOptions untangle;  ///< used when untangle_regions

  /// These options with every default filled in (for a mesh of at most
  /// kRegistrationFullBudgetVertices vertices).
  RegistrationOptions resolved() const;
  /// ... for a source mesh of this many vertices: above kRegistrationFullBudgetVertices the
  /// default iterations fall as 40 (30000 / n)^0.6 (at least 12; E3's 173k vertices: 14) and the
  /// default stages to 2, to keep the registration of both sides within half of fast mode's
  /// time (issue 12: total at most 1.5x); register_surface() uses this one.
  RegistrationOptions resolved(Index vertices) const;
};

/// The tuned defaults (docs/registration.md).
inline constexpr int kDefaultRegistrationIterations = 40;
inline constexpr Index kRegistrationFullBudgetVertices = 30000;
inline constexpr int kDefaultRegistrationStages = 4;
inline constexpr Scalar kDefaultDataWeightStart = 1;
inline constexpr Scalar kDefaultDataWeightEnd = 3000;
/// Off: on the real pairs the largest displacement does not settle (docs/registration.md).
inline constexpr Scalar kDefaultRegistrationStopDisplacement = 0;
/// Coarse-to-fine data term and per-vertex freeze (docs/registration.md, "Cheaper iterations"):
/// both off. The coarse data term on every stage but the last (coarse_stages = 3) kept the
/// ground-truth error on the training and held-out pairs with 42-45 % of the queries, but was
/// slightly worse on the four untouched pairs (one by 5 %, a fold repair that left more folds),
/// so by the held-out protocol it is an option; the freeze saved little at lengths that keep
/// the maps.
inline constexpr int kDefaultCoarseStages = 0;
inline constexpr int kDefaultCoarseRings = 1;
inline constexpr int kDefaultFreezeIterations = 0;
/// The warm-up's stop rule (RegistrationOptions::warmup_stop_displacement): off
/// (docs/registration.md, "Cost: cheaper best (engineer Q)").
inline constexpr Scalar kDefaultWarmupStopDisplacement = 0;
inline constexpr Scalar kDefaultFreezeDisplacement = 1e-3;

/// What a registration did and how long it took.
struct RegistrationStats {
  int iterations = 0;
  std::vector<double> iteration_seconds;  ///< wall seconds of each iteration
  double setup_seconds = 0;               ///< operators + factorizations
  double fold_repair_seconds = 0;
  double warmup_seconds = 0;  ///< the ARAP warm-up (RegistrationOptions::warmup_iterations)
  /// Warm-up iterations run (fewer than warmup_iterations when its stop rule ended it), and the
  /// largest vertex displacement of its last iteration, in the start's mean edge lengths.
  int warmup_done = 0;
  Scalar warmup_last_displacement = 0;
  /// Folded faces (folds.h: faces with an edge whose two normals turned more than 90 degrees
  /// against each other, relative to the source) before and after the fold repair.
  Index folds_before = 0, folds_after = 0;
  double seconds = 0;  ///< total
  // Added by engineer B:
  int stages = 0;
  Index data_vertices = 0;  ///< vertices with a data term
  int fold_repair_rounds = 0;
  Index fold_repair_vertices = 0;  ///< vertices the fold repair moved
  Scalar mean_distance = 0;        ///< mean accepted closest-point distance, last iteration
  Scalar accepted_share = 0;  ///< share of the data vertices with an accepted pair, last iteration
  Index rejected_normal = 0, rejected_distance = 0, rejected_boundary = 0;  ///< last iteration
  double factorize_seconds = 0;  ///< numeric factorizations (part of setup_seconds)
  /// Parts of the iterations (sums over all): closest points with their tests and the normals,
  /// local rotations, right-hand sides, solves.
  double closest_seconds = 0, rotation_seconds = 0, rhs_seconds = 0, solve_seconds = 0;
  /// Iterations of the budget that the stop rule skipped (RegistrationOptions::stop_displacement).
  int stopped_early = 0;
  /// The on-sheet pass (RegistrationOptions::on_sheet_pass; all 0 when off): free vertices with
  /// an accepted pair, vertices moved, moves taken back entirely, the mean / largest move, folded
  /// faces after it (at most folds_after: the pass adds no fold edge), its wall seconds.
  Index on_sheet_candidates = 0, on_sheet_moved = 0, on_sheet_undone = 0;
  Scalar on_sheet_mean_move = 0, on_sheet_max_move = 0;
  Index on_sheet_folds = 0;
  double on_sheet_seconds = 0;
  /// The post-passes' own figures (all 0 when a pass is off) and wall seconds: the region
  /// untangle (RegistrationOptions::untangle_regions), the two-sided consistency step
  /// (consistency_pass), the averaging pass (average_pass: its re-solve passed the consistency
  /// guard where average.parts_kept > 0), the surface relaxation (relax_flips) and the local
  /// re-embedding (reembed_flips).
  UntangleResult untangle;
  double untangle_seconds = 0;
  ConsistencyResult consistency;
  double consistency_seconds = 0;
  ConsistencyResult average;
  double average_seconds = 0;
  RelaxResult relax;
  double relax_seconds = 0;
  ReembedResult reembed;
  double reembed_seconds = 0;
  /// The vertex polish (RegistrationOptions::polish_flips; all 0 when off).
  PolishResult polish;
  double polish_seconds = 0;
  /// Data vertices of the coarse stages (RegistrationOptions::coarse_stages; equal to
  /// data_vertices when there are none), and how many coarse stages ran.
  Index coarse_data_vertices = 0;
  int coarse_stages = 0;
  /// Closest-point queries over all iterations (one per data vertex of the iteration's stage
  /// that was not frozen), and pairs reused from a frozen vertex instead of a query.
  Index queries = 0, frozen_pairs = 0;
};

/// The one-off registration (RegistrationSystem with one start).
///
/// Moves `positions` (one row per vertex of `source`: the current M', source's connectivity) onto
/// the surface of `target` while keeping source's local shape; the points `fixed` (on source)
/// stay at `fixed_targets` (one row each; hard constraints: the user's landmarks).
///
/// Vertices that no face references stay where they are. `target_index` must index `target`.
/// @throws InputError if positions does not have one row per source vertex or is not finite,
///         fixed and fixed_targets differ in length, a fixed point is out of range, or the
///         source or target has no faces.
/// @throws ResourceError if the factor would exceed memory_limit_bytes.
/// @throws NumericalError if the system cannot be factorized or a solve is not finite.
RegistrationStats register_surface(const Mesh& source, const Mesh& target,
                                   const SurfaceIndex& target_index,
                                   const std::vector<MeshPoint>& fixed, const Points& fixed_targets,
                                   Points& positions, const RegistrationOptions& options = {});

/// One start of RegistrationSystem::register_starts(): the positions it moves (one row per
/// source vertex; the registered M' on return) and its ARAP warm-up.
struct RegistrationStart {
  Points* positions = nullptr;
  /// Pure ARAP iterations before the first stage (RegistrationOptions::warmup_iterations);
  /// negative: the system's options'.
  int warmup_iterations = -1;
  /// Stop after the stages: no fold repair, on-sheet pass or exact fixed points yet. The
  /// positions are then the stages' result, and the start waits in the system until
  /// finish_deferred() completes it (bit for bit as without the deferral) or
  /// discard_deferred() drops it; so a caller can compare starts before paying for the finish
  /// of all of them.
  bool defer_finish = false;
};

/// register_surface() split into a precomputation and any number of starts (libigl's
/// min_quad_with_fixed precompute/solve split; geometry-central's HeatMethodDistanceSolver
/// beside its one-off function): the ARAP model, the hard rows, the data weights, the target's
/// surface data and the symbolic analysis of W + lambda diag(A_i / A) + alpha^2 S^T S depend on
/// the source, the target, the fixed points and the options, not on the start, so they are
/// computed once, by the constructor. register_starts() then runs its starts stage by stage:
/// one numeric factorization per stage (and one of W + the hard rows for the warm-ups), every
/// start's iterations of that stage on it, then each start's fold repair and on-sheet pass (the
/// pass's stiff-stage factorization, start-independent too, made once per system).
/// Each start ends exactly (bit for bit) where register_surface() from that start would.
///
/// Memory: the model, one numeric factor of the n-vertex system (the current stage's) at a time
/// and the on-sheet pass's factor of the free vertices (about as large), plus one n x 3 state
/// per start of the call; the factor is not kept per stage, so a later
/// register_starts() call refactorizes its stages (but does not analyze again).
///
/// `source`, `target` and `target_index` must outlive the system; `fixed` and
/// `fixed_targets` are copied. Not safe for concurrent calls on one object.
class RegistrationSystem {
 public:
  /// The precomputation (no factorization yet).
  /// @throws InputError if the source or target has no faces, fixed and fixed_targets differ
  ///         in length or a fixed point is out of range (as register_surface()).
  /// @throws ResourceError / NumericalError as register_surface().
  RegistrationSystem(const Mesh& source, const Mesh& target, const SurfaceIndex& target_index,
                     const std::vector<MeshPoint>& fixed, const Points& fixed_targets,
                     const RegistrationOptions& options = {});
  ~RegistrationSystem();
  RegistrationSystem(RegistrationSystem&&) noexcept;
  RegistrationSystem& operator=(RegistrationSystem&&) noexcept;
  RegistrationSystem(const RegistrationSystem&) = delete;
  RegistrationSystem& operator=(const RegistrationSystem&) = delete;

  /// Registers every start (see the class comment); one RegistrationStats per start, in their
  /// order. The shared work (the constructor's setup, the first time; the factorizations of
  /// this call) is counted in the first start's setup_seconds, factorize_seconds and seconds,
  /// each start's own work in its own.
  /// @throws InputError if a start has no positions, not one row per source vertex or
  ///         non-finite ones; ResourceError / NumericalError as register_surface().
  std::vector<RegistrationStats> register_starts(const std::vector<RegistrationStart>& starts);
  /// register_starts() with one start and the options' warm-up.
  RegistrationStats register_start(Points& positions);
  /// Completes a start that register_starts() deferred (RegistrationStart::defer_finish): its
  /// fold repair, on-sheet pass and exact fixed points, so that it ends where it would have
  /// without the deferral. `index` is its place among the waiting starts (in the order they
  /// were deferred; a finished one leaves the list), `positions` the positions
  /// register_starts() left it at (the object may have moved since). Returns its stats with
  /// the finish added (seconds, folds, the pass's figures).
  /// @throws UsageError if there is no such deferred start; InputError if positions does not
  ///         have one row per source vertex; NumericalError as register_surface().
  RegistrationStats finish_deferred(int index, Points& positions);
  /// Drops every deferred start that has not been finished.
  void discard_deferred();
  /// Deferred starts waiting for finish_deferred().
  int deferred() const;

  /// Symbolic analyses done (1 after construction) and numeric factorizations so far.
  int analyses() const;
  int factorizations() const;
  /// Factorizations of the on-sheet pass's stiff stage (on_sheet.h, OnSheetCache): at most one
  /// per system, shared by all its starts.
  int on_sheet_factorizations() const;
  /// The options, resolved for the source's size.
  const RegistrationOptions& options() const;
  /// The region untangle (untangle.h, options().untangle with the system's on-sheet and fold
  /// repair options) of `positions` (a registered M' of this system's source), on this system's
  /// model, target and locked vertices (the landmarks never move). Whatever untangle_regions
  /// says: the caller decides.
  /// `centroid_faces` (optional): the target faces nearest the face centroids of `positions`
  /// (untangle_flipped_regions()'s, the same result). `measure` (optional): the measure of
  /// `positions` through this system's target index, read and kept up to date
  /// (UntangleMeasure; the same result).
  /// @throws InputError if positions does not have one finite row per source vertex.
  UntangleResult untangle(Points& positions, const std::vector<Index>* centroid_faces = nullptr,
                          UntangleMeasure* measure = nullptr) const;
  /// The surface relaxation (relax.h, options().relax) of `positions` (a registered M' of this
  /// system's source), on this system's model, target and locked vertices. `centroid_faces`
  /// (optional): the target faces nearest the face centroids of `positions`
  /// (relax_flipped_faces()'s, the same result).
  /// @throws UsageError after a move; InputError if positions has the wrong row count.
  RelaxResult relax(Points& positions, const std::vector<Index>* centroid_faces = nullptr) const;
  /// The local re-embedding (reembed.h, options().reembed with the system's parallelism) of
  /// `positions` (a registered M' of this system's source), on this system's model, target and
  /// locked vertices. `centroid_faces` (optional): the target faces nearest the face centroids
  /// of `positions` (reembed_flipped_regions()'s, the same result).
  /// @throws UsageError after a move; InputError if positions has the wrong row count.
  ReembedResult reembed(Points& positions,
                        const std::vector<Index>* centroid_faces = nullptr) const;
  /// The vertex polish (polish.h, options().polish) of `positions` (a registered M' of this
  /// system's source), on this system's target and locked vertices. `centroid_faces`
  /// (optional): as reembed()'s (polish_flips_and_folds()'s, the same result).
  /// @throws UsageError after a move; InputError if positions has the wrong row count.
  PolishResult polish(Points& positions, const std::vector<Index>* centroid_faces = nullptr) const;
  /// The two-sided consistency step (consistency.h, options().consistency with the system's
  /// parallelism and fold repair options) of `positions` (a registered M' of this system's
  /// source) towards `inverse` (inverse_estimate(): one point on the target per source vertex),
  /// on this system's model, target and locked vertices. Whatever consistency_pass says.
  /// `centroid_faces` (optional): as untangle()'s (make_consistent()'s, the same result).
  /// @throws InputError if positions or inverse do not have one entry per source vertex.
  ConsistencyResult make_consistent(Points& positions, const std::vector<SurfacePoint>& inverse,
                                    const std::vector<Index>* centroid_faces = nullptr) const;
  /// The averaging pass (make_consistent() with ConsistencyOptions::average =
  /// options().average_weight): `positions` re-solved towards the midpoint of itself and
  /// `inverse`. Whatever average_pass says.
  /// @throws InputError if positions or inverse do not have one entry per source vertex.
  ConsistencyResult average_with(Points& positions, const std::vector<SurfacePoint>& inverse,
                                 const std::vector<Index>* centroid_faces = nullptr) const;

 private:
  ConsistencyResult consistent(Points& positions, const std::vector<SurfacePoint>& inverse,
                               Scalar average, const std::vector<Index>* centroid_faces) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double setup_seconds_ = 0;  ///< the constructor's, until a start has been charged with it
};

/// The freeze rule of register_surface() (RegistrationOptions::freeze_iterations), one
/// iteration: vertex i is frozen (its last pair is reused, no query) when it has a data term
/// (no kSkipVertex in `flags`), its last hit was found, `steady[i]` (queries in a row that found
/// the same face within `length`) is at least `steady_queries`, and neither i nor any neighbour
/// in `graph` (a symmetric pattern, e.g. the ARAP matrix W) lies `length` or farther from its
/// anchor, the position at which its own pair was last computed.
/// @throws InputError if the sizes disagree (one entry / row per vertex of `graph`).
std::vector<std::uint8_t> frozen_vertices(const SparseMatrix& graph,
                                          const std::vector<std::uint8_t>& flags,
                                          const std::vector<SurfacePoint>& last_hits,
                                          const std::vector<int>& steady, const Points& positions,
                                          const Points& anchors, Scalar length, int steady_queries);

}  // namespace lsmap
