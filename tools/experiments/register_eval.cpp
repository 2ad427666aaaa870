// Tuning harness of the registration stage (see register_eval.h).
#include "register_eval.h"

#include <CLI/CLI.hpp>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gt_landmarks.h"
#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/core/timer.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/mesh/geodesic.h"
#include "lsmap/metrics/ground_truth.h"
#include "lsmap/metrics/quality.h"
#include "lsmap/pipeline/surface_mapper.h"
#include "lsmap/register/registration.h"
#include "lsmap/register/similarity.h"

namespace lsmap::experiments {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// The landmark pairs (vertex on M1, vertex on M2).
std::vector<std::pair<Index, Index>> landmark_pairs(const RegisterEvalOptions& o, const Mesh& m1,
                                                    const Mesh& m2,
                                                    const std::vector<Index>& target_of) {
  if (o.landmarks.empty()) return gt_landmark_pairs(m1, m2, target_of, o.count);
  std::ifstream in(o.landmarks, std::ios::binary);
  if (!in) throw_input_error(o.landmarks, "", "cannot open the landmark file");
  std::vector<std::pair<Index, Index>> pairs;
  for (const RawLandmark& r : read_landmarks_csv(in, o.landmarks)) {
    if (r.src.kind != RawPoint::Kind::vertex || r.dst.kind != RawPoint::Kind::vertex)
      throw_input_error(o.landmarks, r.element, "expected a vertex pair");
    pairs.emplace_back(r.src.vertex, r.dst.vertex);
  }
  return pairs;
}

// Identity GT only: the share of M1' faces whose normal is more than 90 degrees from the
// normal of the same face on M2 (a face turned over against its true image; -1 otherwise).
Scalar inverted_share(const Mesh& m1, const Points& p, const Mesh& m2, bool identity) {
  if (!identity || m1.faces().rows() != m2.faces().rows() || m1.faces() != m2.faces()) return -1;
  const Triangles& F = m1.faces();
  Index count = 0;
  for (Index f = 0; f < F.rows(); ++f) {
    auto normal = [&](const Points& x) {
      const Vec3 a = x.row(F(f, 0)), b = x.row(F(f, 1)), c = x.row(F(f, 2));
      return Vec3((b - a).cross(c - a));
    };
    if (normal(p).dot(normal(m2.vertices())) < 0) ++count;
  }
  return static_cast<Scalar>(count) / std::max<Index>(1, F.rows());
}

// How far the pair is from an isometry at the landmarks: the median and mean over landmark
// pairs (i, j) of |d1(i, j) - d2(i, j)| / max(d1, d2), edge-graph distances over sqrt(area).
std::pair<Scalar, Scalar> landmark_distortion(const Mesh& m1, const Mesh& m2,
                                              const std::vector<std::pair<Index, Index>>& pairs) {
  const EdgeGraphGeodesics g1(m1), g2(m2);
  const Scalar s1 = std::sqrt(m1.area()), s2 = std::sqrt(m2.area());
  std::vector<Vector> d1, d2;
  for (const auto& [a, b] : pairs)
    d1.push_back(g1.distances_from(a) / s1), d2.push_back(g2.distances_from(b) / s2);
  std::vector<Scalar> r;
  for (std::size_t i = 0; i < pairs.size(); ++i)
    for (std::size_t j = i + 1; j < pairs.size(); ++j) {
      const Scalar a = d1[i][pairs[j].first], b = d2[i][pairs[j].second];
      if (std::isfinite(a) && std::isfinite(b) && std::max(a, b) > 0)
        r.push_back(std::abs(a - b) / std::max(a, b));
    }
  if (r.empty()) return {0, 0};
  Scalar mean = 0;
  for (Scalar x : r) mean += x;
  std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
  return {r[r.size() / 2], mean / static_cast<Scalar>(r.size())};
}

struct Start {
  std::string name;
  Points m1_as_m2, m2_as_m1;
  double seconds = 0;
};

struct SideResult {
  RegistrationStats stats;
  Scalar flipped = 0;
  Points positions;
};

}  // namespace

CLI::App* add_register_eval(CLI::App& app, RegisterEvalOptions& o, std::string& which) {
  CLI::App* sub = app.add_subcommand(
      "register-eval", "Registration tuning: map a GT pair, register both sides, print GT error");
  sub->add_option("--m1", o.m1, "Mesh A")->required();
  sub->add_option("--m2", o.m2, "Mesh B")->required();
  sub->add_option("--gt", o.gt, "identity, a dense map file, or none")->capture_default_str();
  sub->add_option("--gt-base", o.gt_base, "Index base of the dense map")->capture_default_str();
  sub->add_option("--landmarks", o.landmarks, "CSV landmarks (default: FPS from the GT)");
  sub->add_option("--count", o.count, "FPS landmark count")->capture_default_str();
  sub->add_option("--starts", o.starts,
                  "lo, en and/or rest (the mesh itself, similarity-fitted), comma-separated")
      ->capture_default_str();
  sub->add_option("--map-iterations", o.map_iterations, "Enrichment iterations of the en start")
      ->capture_default_str();
  sub->add_option("--iterations", o.iterations, "Registration iterations (list; 0 = default)")
      ->delimiter(',');
  sub->add_option("--stages", o.stages, "Continuation stages (list; 0 = default)")->delimiter(',');
  sub->add_option("--lambda-start", o.lambda_start, "First data weight (list; 0 = default)")
      ->delimiter(',');
  sub->add_option("--lambda-end", o.lambda_end, "Last data weight (list; 0 = default)")
      ->delimiter(',');
  sub->add_option("--angle", o.angle, "Normal rejection angle, degrees (list)")->delimiter(',');
  sub->add_option("--outlier", o.outlier, "Distance rejection factor (list; 0 = off)")
      ->delimiter(',');
  sub->add_option("--coverage", o.coverage, "Coverage weight (list; 0 = off)")->delimiter(',');
  sub->add_option("--presmooth", o.presmooth, "Presmoothing sweeps (list)")->delimiter(',');
  sub->add_option("--warmup", o.warmup, "ARAP warm-up iterations")->capture_default_str();
  sub->add_option("--local-search", o.local_search, "Local re-projection limit, edges (list)")
      ->delimiter(',');
  sub->add_option("--coarse-stages", o.coarse_stages,
                  "Stages with the coarse data term (list; -1 = default, 0 = off)")
      ->delimiter(',');
  sub->add_option("--coarse-rings", o.coarse_rings,
                  "Rings of the coarse subsample (list; 0 = default)")
      ->delimiter(',');
  sub->add_option("--freeze", o.freeze,
                  "Steady queries before a vertex freezes (list; -1 = default, 0 = off)")
      ->delimiter(',');
  sub->add_option("--freeze-displacement", o.freeze_displacement,
                  "Freeze length, start's mean edges (list; 0 = default)")
      ->delimiter(',');
  sub->add_option("--closed-form-rotations", o.closed_form_rotations,
                  "Closed-form polar factors in the local step (list of 1/0; -1 = default)")
      ->delimiter(',');
  sub->add_option("--on-sheet", o.on_sheet, "On-sheet pass 1/0 (list; -1 = default)")
      ->delimiter(',');
  sub->add_option("--on-sheet-backtrack", o.on_sheet_backtrack,
                  "On-sheet pass backtrack steps (list; -1 = default)")
      ->delimiter(',');
  sub->add_option("--on-sheet-solve", o.on_sheet_solve,
                  "On-sheet pass: stiff ARAP iterations before the projection");
  sub->add_option("--on-sheet-weight", o.on_sheet_weight, "... their data weight (0: default)");
  sub->add_option("--on-sheet-turn", o.on_sheet_turn, "On-sheet pass: largest face turn, degrees");
  sub->add_option("--on-sheet-rounds", o.on_sheet_rounds, "On-sheet pass rounds (0 = default)");
  sub->add_option("--repair", o.repair, "Fold repair 1/0")->capture_default_str();
  sub->add_option("--threads", o.threads, "Threads")->capture_default_str();
  sub->add_option("--repeat", o.repeat, "Runs per setting (alternating the settings)")
      ->capture_default_str();
  sub->add_option("--both-sides", o.both_sides, "Also register M2' onto M1 (1/0)")
      ->capture_default_str();
  sub->add_option("--out", o.out, "JSON lines file to append to");
  sub->add_option("--name", o.name, "Pair name for the output");
  sub->add_option("--max-evaluated", o.max_evaluated, "GT pairs evaluated (0: all)");
  sub->callback([&which] { which = "register-eval"; });
  return sub;
}

void run_register_eval(const RegisterEvalOptions& o) {
  const ThreadLimit limit(o.threads);
  const Mesh m1 = read_mesh(o.m1), m2 = read_mesh(o.m2);
  const bool evaluate = o.gt != "none";
  std::vector<Index> target_of;
  GroundTruth truth = GroundTruth::identity();
  GtLandmarkOptions g;
  g.gt = o.gt;
  g.gt_base = o.gt_base;
  g.m2 = o.m2;
  if (evaluate) {
    target_of = read_ground_truth(g, m1, m2);
    truth = o.gt == "identity" ? GroundTruth::identity() : GroundTruth::dense(target_of);
  }
  const auto pairs = landmark_pairs(o, m1, m2, target_of);
  Landmarks landmarks;
  for (const auto& [a, b] : pairs) {
    LandmarkPair p;
    p.src = MeshPoint::at_vertex(a);
    p.dst = MeshPoint::at_vertex(b);
    landmarks.push_back(p);
  }
  const std::string name = o.name.empty() ? o.m1 : o.name;
  const auto [distortion_median, distortion_mean] = landmark_distortion(m1, m2, pairs);
  std::cout << "# landmark distortion median " << distortion_median << " mean " << distortion_mean
            << "\n";
  std::cout << "# " << name << ": " << m1.num_vertices() << " -> " << m2.num_vertices() << " v, "
            << landmarks.size() << " landmarks, " << limit.threads() << " threads\n";

  auto gt_error = [&](const Points& P) -> MapError {
    if (!evaluate) return {};
    MapErrorOptions eo;
    eo.max_evaluated = o.max_evaluated;
    return ground_truth_map_error(m1.with_vertices(P), m2, truth, eo);
  };
  std::vector<Start> starts;
  for (const std::string& s : split(o.starts)) {
    if (s != "lo" && s != "en" && s != "rest")
      throw UsageError("--starts: expected lo, en or rest, got " + s);
    if (s == "rest") {  // each mesh itself, similarity-fitted to the other's landmarks
      Points a(static_cast<Index>(pairs.size()), 3), b(static_cast<Index>(pairs.size()), 3);
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        a.row(static_cast<Index>(k)) = m1.vertices().row(pairs[k].first);
        b.row(static_cast<Index>(k)) = m2.vertices().row(pairs[k].second);
      }
      starts.push_back({s, fit_similarity(a, b).apply(m1.vertices()),
                        fit_similarity(b, a).apply(m2.vertices()), 0.0});
      continue;
    }
    MapOptions mo;
    mo.mode = MapMode::fast;
    mo.iterations = s == "lo" ? 0 : o.map_iterations;
    mo.register_mode = RegisterMode::none;  // the least-squares maps: the starts to register
    mo.compute_metrics = false;
    Timer t;
    const MapResult r = map_surfaces(m1, m2, landmarks, mo);
    starts.push_back({s, r.m1_as_m2, r.m2_as_m1, t.seconds()});
    const MapError e = gt_error(r.m1_as_m2);
    std::cout << std::fixed << std::setprecision(4) << "start " << s << ": GT mean " << e.mean
              << " median " << e.median << ", flipped "
              << flipped_share(m1.with_vertices(r.m1_as_m2), m2) << " / "
              << flipped_share(m2.with_vertices(r.m2_as_m1), m1) << ", map " << std::setprecision(2)
              << starts.back().seconds << " s\n";
  }
  const SurfaceIndex index1(m1), index2(m2);
  std::vector<MeshPoint> fixed1, fixed2;
  Points targets1(static_cast<Index>(pairs.size()), 3),
      targets2(static_cast<Index>(pairs.size()), 3);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    fixed1.push_back(MeshPoint::at_vertex(pairs[k].first));
    fixed2.push_back(MeshPoint::at_vertex(pairs[k].second));
    targets1.row(static_cast<Index>(k)) = m2.vertices().row(pairs[k].second);
    targets2.row(static_cast<Index>(k)) = m1.vertices().row(pairs[k].first);
  }
  std::cout << "start it st l0 l1 angle outl | GT mean median | flip1 flip2 | folds1 b>a folds2 "
               "b>a | reg1 s (per it) reg2 s\n";
  // Every combination of the listed settings.
  std::vector<RegistrationOptions> settings;
  for (int it : o.iterations)
    for (int st : o.stages)
      for (Scalar l0 : o.lambda_start)
        for (Scalar l1 : o.lambda_end)
          for (Scalar angle : o.angle)
            for (Scalar outlier : o.outlier)
              for (Scalar coverage : o.coverage)
                for (int presmooth : o.presmooth)
                  for (Scalar local : o.local_search)
                    for (int cs : o.coarse_stages)
                      for (int cr : o.coarse_rings)
                        for (int fz : o.freeze)
                          for (Scalar fd : o.freeze_displacement)
                            for (int cf : o.closed_form_rotations)
                              for (int snap : o.on_sheet)
                                for (int bt : o.on_sheet_backtrack) {
                                  RegistrationOptions ro;
                                  ro.iterations = it;
                                  ro.stages = st;
                                  ro.data_weight_start = l0;
                                  ro.data_weight_end = l1;
                                  ro.correspondences.max_normal_angle_degrees = angle;
                                  ro.correspondences.outlier_factor = outlier;
                                  ro.repair_folds = o.repair != 0;
                                  ro.coverage_weight = coverage;
                                  ro.presmooth_iterations = presmooth;
                                  ro.correspondences.local_search_edges = local;
                                  ro.coarse_stages = cs;
                                  ro.coarse_rings = cr;
                                  ro.freeze_iterations = fz;
                                  ro.freeze_displacement = fd;
                                  if (cf >= 0) ro.closed_form_rotations = cf != 0;
                                  ro.warmup_iterations = o.warmup;
                                  if (snap >= 0) ro.on_sheet_pass = snap != 0;
                                  if (o.on_sheet_rounds > 0) ro.on_sheet.rounds = o.on_sheet_rounds;
                                  if (bt >= 0) ro.on_sheet.backtrack_steps = bt;
                                  if (o.on_sheet_solve >= 0)
                                    ro.on_sheet.solve_iterations = o.on_sheet_solve;
                                  if (o.on_sheet_weight > 0)
                                    ro.on_sheet.data_weight = o.on_sheet_weight;
                                  if (o.on_sheet_turn > 0)
                                    ro.on_sheet.max_turn_degrees = o.on_sheet_turn;
                                  settings.push_back(ro);
                                }
  // Repeats outermost, so that the settings alternate in time (the machine is shared).
  for (const Start& s : starts)
    for (int rep = 0; rep < o.repeat; ++rep)
      for (const RegistrationOptions& ro : settings) {
        const Scalar coverage = ro.coverage_weight;
        const int presmooth = ro.presmooth_iterations;
        const Scalar local = ro.correspondences.local_search_edges;
        const Scalar angle = ro.correspondences.max_normal_angle_degrees;
        const Scalar outlier = ro.correspondences.outlier_factor;
        const RegistrationOptions shown = ro.resolved(m1.num_vertices());
        SideResult a, b;
        a.positions = s.m1_as_m2;
        a.stats = register_surface(m1, m2, index2, fixed1, targets1, a.positions, ro);
        a.flipped = flipped_share(m1.with_vertices(a.positions), m2);
        if (o.both_sides) {
          b.positions = s.m2_as_m1;
          b.stats = register_surface(m2, m1, index1, fixed2, targets2, b.positions, ro);
          b.flipped = flipped_share(m2.with_vertices(b.positions), m1);
        }
        const MapError e = gt_error(a.positions);
        const Scalar inverted = inverted_share(m1, a.positions, m2, evaluate && o.gt == "identity");
        double per_it = 0;
        for (double x : a.stats.iteration_seconds) per_it += x;
        per_it /= std::max<std::size_t>(1, a.stats.iteration_seconds.size());
        std::cout << std::fixed << s.name << " " << shown.iterations << " " << shown.stages << " "
                  << std::setprecision(0) << shown.data_weight_start << " " << shown.data_weight_end
                  << " " << shown.correspondences.max_normal_angle_degrees << " "
                  << std::setprecision(1) << shown.correspondences.outlier_factor << " cov "
                  << coverage << " ps " << presmooth << " ls " << local << " cs "
                  << shown.coarse_stages << "/" << shown.coarse_rings << " fz "
                  << shown.freeze_iterations << "/" << std::setprecision(4)
                  << shown.freeze_displacement << " cf " << shown.closed_form_rotations << " wu "
                  << shown.warmup_iterations << " snap " << shown.on_sheet_pass << " | "
                  << std::setprecision(4) << e.mean << " " << e.median << " | " << a.flipped << " "
                  << b.flipped << " inv " << inverted << " | " << a.stats.folds_before << ">"
                  << a.stats.folds_after << " " << b.stats.folds_before << ">"
                  << b.stats.folds_after << " | " << std::setprecision(2) << a.stats.seconds << " ("
                  << std::setprecision(3) << per_it << ", setup " << a.stats.setup_seconds
                  << ", repair " << a.stats.fold_repair_seconds << "; cp "
                  << a.stats.closest_seconds << " rot " << a.stats.rotation_seconds << " rhs "
                  << a.stats.rhs_seconds << " sol " << a.stats.solve_seconds << "; data "
                  << a.stats.data_vertices << "/" << a.stats.coarse_data_vertices << " q "
                  << a.stats.queries << " fr " << a.stats.frozen_pairs << ") "
                  << std::setprecision(2) << b.stats.seconds << " (cp " << b.stats.closest_seconds
                  << ") both " << a.stats.seconds + b.stats.seconds;
        if (shown.on_sheet_pass)
          std::cout << " | snap1 " << a.stats.on_sheet_moved << "/" << a.stats.on_sheet_candidates
                    << " undone " << a.stats.on_sheet_undone << " folds " << a.stats.on_sheet_folds
                    << " " << std::setprecision(3) << a.stats.on_sheet_seconds << " s; snap2 "
                    << b.stats.on_sheet_moved << "/" << b.stats.on_sheet_candidates << " "
                    << b.stats.on_sheet_seconds << " s";
        std::cout << "\n" << std::flush;
        if (!o.out.empty()) {
          nlohmann::json j = {{"pair", name},
                              {"start", s.name},
                              {"start_seconds", s.seconds},
                              {"iterations", shown.iterations},
                              {"stages", shown.stages},
                              {"lambda_start", shown.data_weight_start},
                              {"lambda_end", shown.data_weight_end},
                              {"angle", angle},
                              {"outlier", outlier},
                              {"coverage", coverage},
                              {"presmooth", presmooth},
                              {"local_search", local},
                              {"repair", o.repair},
                              {"threads", limit.threads()},
                              {"gt_mean", e.mean},
                              {"gt_median", e.median},
                              {"flipped1", a.flipped},
                              {"flipped2", b.flipped},
                              {"folds1", {a.stats.folds_before, a.stats.folds_after}},
                              {"folds2", {b.stats.folds_before, b.stats.folds_after}},
                              {"seconds1", a.stats.seconds},
                              {"seconds2", b.stats.seconds},
                              {"setup1", a.stats.setup_seconds},
                              {"per_iteration1", per_it},
                              {"repair1", a.stats.fold_repair_seconds},
                              {"closest1", a.stats.closest_seconds},
                              {"rotations1", a.stats.rotation_seconds},
                              {"rhs1", a.stats.rhs_seconds},
                              {"solve1", a.stats.solve_seconds},
                              {"accepted1", a.stats.accepted_share},
                              {"coarse_stages", shown.coarse_stages},
                              {"coarse_rings", shown.coarse_rings},
                              {"freeze", shown.freeze_iterations},
                              {"freeze_displacement", shown.freeze_displacement},
                              {"closed_form_rotations", shown.closed_form_rotations},
                              {"warmup", shown.warmup_iterations},
                              {"on_sheet", shown.on_sheet_pass},
                              {"on_sheet_moved1", a.stats.on_sheet_moved},
                              {"on_sheet_undone1", a.stats.on_sheet_undone},
                              {"on_sheet_seconds1", a.stats.on_sheet_seconds},
                              {"on_sheet_seconds2", b.stats.on_sheet_seconds},
                              {"inverted1", inverted},
                              {"queries1", a.stats.queries},
                              {"frozen1", a.stats.frozen_pairs},
                              {"closest2", b.stats.closest_seconds},
                              {"iterations2", b.stats.iterations}};
          std::ofstream(o.out, std::ios::app) << j.dump() << "\n";
        }
      }
}

}  // namespace lsmap::experiments
