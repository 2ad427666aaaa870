// lsmap map: the inter-surface mapping of thesis §5.3 between two meshes.
// Everything is computed in memory first; only then are the outputs written,
// into a staging folder that is moved into place as a whole (OutputStage), so a
// failed run leaves no half-written result.
#include <charconv>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "cli_inputs.h"
#include "figure_support.h"
#include "lsmap/core/error.h"
#include "lsmap/core/threads.h"
#include "lsmap/core/timer.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/pipeline/surface_mapper.h"
#include "lsmap/render/figures.h"
#include "map_folder.h"
#include "mapping_args.h"
#include "output_stage.h"
#include "progress_bar.h"
#include "verbosity.h"
#include "version.h"

namespace lsmap::cli {
namespace {

struct MapArgs {
  std::string m1, m2, out, format = "obj", progress = "auto", memory_cap;
  std::vector<std::string> landmarks;
  MappingArgs mapping;
  int threads = 0, iterations = 3;
  Index index_base = 0;
  double group_separation = -1;
  bool no_metrics = false, pictures = false, deterministic = false;
};

/// report.json's schema: 2 added schema_version, lsmap_version, command, units
/// and warnings, and turned the per-mesh [M1, M2] arrays into {"m1", "m2"}.
constexpr int report_schema_version = 2;

/// A per-mesh pair of values as {"m1": ..., "m2": ...}.
template <class Pair>
nlohmann::json per_mesh(const Pair& values) {
  if (values.size() != 2) return nullptr;
  return {{"m1", values[0]}, {"m2", values[1]}};
}

nlohmann::json similarity_json(const Similarity& s, bool fitted) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    rows.push_back({s.rotation(i, 0), s.rotation(i, 1), s.rotation(i, 2)});
  }
  return {{"fitted", fitted},
          {"scale", s.scale},
          {"rotation", rows},
          {"translation", {s.translation[0], s.translation[1], s.translation[2]}}};
}

nlohmann::json registration_json(const SideRegistration& side) {
  const RegistrationStats& st = side.stats;
  nlohmann::json tries = nlohmann::json::array();
  for (const RegistrationTry& t : side.tries)
    tries.push_back({{"start", to_string(t.start)},
                     {"accepted", t.accepted},
                     {"error_mean_after", t.error_after},
                     {"flipped_after", t.flipped_after},
                     {"seconds", t.seconds},
                     {"round_trip", t.round_trip}});
  return {{"accepted", side.accepted},
          {"tries", tries},
          {"skipped", side.skipped},
          {"start", to_string(side.start)},
          {"retried", side.retried},
          {"error_mean_before", side.error_before},
          {"error_mean_landmarks_only", side.error_landmarks_only},
          {"error_mean_after", side.error_after},
          {"flipped_before", side.flipped_before},
          {"flipped_landmarks_only", side.flipped_landmarks_only},
          {"flipped_after", side.flipped_after},
          {"iterations", st.iterations},
          {"stages", st.stages},
          {"iteration_s", st.iteration_seconds},
          {"setup_s", st.setup_seconds},
          {"fold_repair_s", st.fold_repair_seconds},
          {"on_sheet_s", st.on_sheet_seconds},
          {"warmup_s", st.warmup_seconds},
          {"warmup_iterations", st.warmup_done},
          {"warmup_last_displacement", st.warmup_last_displacement},
          {"seconds", st.seconds},
          {"folds_before", st.folds_before},
          {"folds_after", st.folds_after},
          {"fold_repair_rounds", st.fold_repair_rounds},
          {"untangle",
           {{"kept", side.untangled},
            {"regions", st.untangle.regions},
            {"regions_kept", st.untangle.regions_kept},
            {"retries", st.untangle.retries},
            {"retries_kept", st.untangle.retries_kept},
            {"flipped_faces_before", st.untangle.flipped_before},
            {"flipped_faces_after", st.untangle.flipped_after},
            {"seconds", st.untangle_seconds}}},
          {"consistency",
           {{"kept", side.consistent},
            {"disagreeing", st.consistency.disagreeing},
            {"regions", st.consistency.regions},
            {"regions_trusted", st.consistency.regions_trusted},
            {"parts", st.consistency.parts},
            {"parts_kept", st.consistency.parts_kept},
            {"disagreement_before", st.consistency.disagreement_before},
            {"disagreement_after", st.consistency.disagreement_after},
            {"seconds", st.consistency_seconds}}},
          {"average",
           {{"kept", side.averaged},
            {"guarded", st.average.parts_kept > 0},
            {"disagreement_before", st.average.disagreement_before},
            {"disagreement_after", st.average.disagreement_after},
            {"seconds", st.average_seconds}}},
          {"relax",
           {{"kept", side.relaxed},
            {"flipped_faces_before", st.relax.flipped_before},
            {"flipped_faces_after", st.relax.flipped_after},
            {"folded_faces_before", st.relax.folded_before},
            {"folded_faces_after", st.relax.folded_after},
            {"flipped_by_region_size",
             {{"1", st.relax.flipped_single},
              {"2", st.relax.flipped_pair},
              {"3-20", st.relax.flipped_small},
              {"21-200", st.relax.flipped_medium},
              {"over_200", st.relax.flipped_large}}},
            {"parts", st.relax.parts},
            {"parts_kept", st.relax.parts_kept},
            {"seconds", st.relax_seconds}}},
          {"reembed",
           {{"kept", side.reembedded},
            {"flipped_faces_before", st.reembed.flipped_before},
            {"flipped_faces_after", st.reembed.flipped_after},
            {"folded_faces_before", st.reembed.folded_before},
            {"folded_faces_after", st.reembed.folded_after},
            {"parts", st.reembed.parts},
            {"parts_curved", st.reembed.parts_curved},
            {"parts_injective", st.reembed.parts_injective},
            {"parts_kept", st.reembed.parts_kept},
            {"seconds", st.reembed_seconds}}},
          {"polish",
           {{"kept", side.polished},
            {"flipped_faces_before", st.polish.flipped_before},
            {"flipped_faces_after", st.polish.flipped_after},
            {"folded_faces_before", st.polish.folded_before},
            {"folded_faces_after", st.polish.folded_after},
            {"vertices_tried", st.polish.moves_tried},
            {"vertices_moved", st.polish.moves_kept},
            {"sweeps", st.polish.sweeps},
            {"seconds", st.polish_seconds}}},
          {"mean_distance", st.mean_distance},
          {"accepted_share", st.accepted_share}};
}

// metrics_json() (approximation, quality, flips) plus the map-level metrics.
nlohmann::json mapped_json(const MappedMetrics& m) {
  nlohmann::json j = metrics_json(m.error, m.quality, m.flipped_share);
  j["coverage"] = m.coverage;
  j["area_distortion"] = {
      {"p1", m.area_distortion.p1}, {"p50", m.area_distortion.p50}, {"p99", m.area_distortion.p99}};
  j["round_trip"] = m.round_trip;
  return j;
}

int run_map(const MapArgs& a) {
  // Outputs are byte-identical at any thread count (README "Determinism"), so
  // --deterministic no longer needs to change the threads.
  const ThreadLimit limit(a.threads);
  MapOptions opt = a.mapping.map_options();
  opt.iterations = a.iterations;
  opt.group_separation = a.group_separation;
  opt.compute_metrics = !a.no_metrics;
  opt.progress = make_progress(a.progress);
  opt.memory_limit_bytes = resolve_memory_cap(a.memory_cap);
  const ComponentPolicy policy = parse_component_policy(a.mapping.policy);

  if (a.pictures) load_figure_font();  // a missing font fails before the work
  Timer total, t;
  MeshReadInfo m1_info, m2_info;  // OBJ materials, kept in M1', M2' (issue 14)
  const Mesh m1 = read_mesh(a.m1, &m1_info);
  const Mesh m2 = read_mesh(a.m2, &m2_info);
  const LoadedLandmarks lm = load_landmarks(a.landmarks, m1, m2, policy, a.index_base);
  const double load_s = t.seconds();
  for (const std::string& note : lm.notes) print_note("map", note);
  std::vector<std::string> warnings = lm.warnings;
  for (const std::string& w : lm.warnings) print_warning("map", w);

  const MapResult r = map_surfaces(m1, m2, lm.landmarks, opt, lm.pins);
  const MapOptions used = opt.resolved();
  end_progress_line();
  // Warnings about the result: collapse, folds and coverage (the engine's rules).
  for (const std::string& w : quality_warnings(m1, m2, r, opt.compute_metrics)) {
    print_warning("map", w);
    warnings.push_back(w);
  }

  nlohmann::json iterations = nlohmann::json::array();
  for (size_t i = 0; i < r.sorting.size(); ++i) {
    iterations.push_back({{"added", r.sorting[i].added},
                          {"dropped", r.sorting[i].dropped},
                          {"rejected", r.sorting[i].rejected},
                          {"rounds", r.sorting[i].rounds},
                          {"solve_s", r.sorting[i].solve_seconds},
                          {"query_s", r.sorting[i].query_seconds}});
  }
  // report.json, schema in docs/formats.md (bump report_schema_version on any
  // change that breaks a reader).
  nlohmann::json report = {
      {"schema_version", report_schema_version},
      {"lsmap_version", lsmap_version()},
      {"command", command_line()},
      {"units",
       {{"lengths", "the input meshes' units"},
        {"errors", "fraction of the target mesh's bounding-box diagonal"},
        {"shares", "fraction of the faces, 0..1"},
        {"times", "seconds"}}},
      {"mode", to_string(opt.mode)},
      {"threads", limit.threads()},
      {"inputs",
       {{"m1", {{"path", a.m1}, {"vertices", m1.num_vertices()}, {"faces", m1.num_faces()}}},
        {"m2", {{"path", a.m2}, {"vertices", m2.num_vertices()}, {"faces", m2.num_faces()}}},
        {"landmarks", lm.landmarks.size()},
        {"landmark_files", a.landmarks}}},
      {"options",
       {{"iterations", opt.iterations},
        {"laplacian", to_string(opt.laplacian)},
        {"distance", to_string(opt.distance)},
        {"alpha", opt.alpha},
        {"batch", used.batch},
        {"block_columns", used.block_columns},
        {"refine_steps", used.refine_steps},
        {"separation", used.separation},
        {"distance_ratio", used.distance_ratio},
        {"guard_tolerance", used.guard_tolerance},
        {"group_separation", used.group_separation},
        {"register", to_string(used.register_mode)},
        {"register_start", to_string(used.register_start)},
        {"register_untangle", used.registration.untangle_regions},
        {"register_consistency", used.registration.consistency_pass},
        {"register_average", used.registration.average_pass},
        {"register_relax", used.registration.relax_flips},
        {"register_reembed", used.registration.reembed_flips},
        {"register_polish", used.registration.polish_flips},
        {"register_untangle_retry", !used.registration.untangle.retry_rejected ? "off"
                                    : used.registration.untangle.best_of_both  ? "both"
                                                                               : "rejected"},
        {"component_policy", a.mapping.policy},
        {"deterministic", a.deterministic}}},
      {"constraints",
       {{"initial", r.initial_constraints},
        {"total", r.correspondences.size()},
        {"per_iteration", r.constraints_per_iteration},
        {"pinned", per_mesh(r.pinned)}}},
      {"iterations", iterations},
      {"timings_s",
       {{"total", 0.0},
        {"load", load_s},
        {"setup", r.timings.setup},
        {"factorize", per_mesh(r.timings.factorize)},
        {"refactorize", r.timings.refactorize},
        {"enrich", r.timings.enrich},
        {"pair", r.timings.pair},
        {"solve", r.timings.solve},
        {"register", r.timings.registration},
        {"metrics", r.timings.metrics},
        {"guard", r.timings.guard},
        {"map", r.timings.total}}},
      {"alignment", similarity_json(r.alignment, r.aligned)},
      {"notes", lm.notes},
      {"warnings", warnings}};
  if (r.registered) {
    report["registration"] = {{"m1_as_m2", registration_json(r.registration[0])},
                              {"m2_as_m1", registration_json(r.registration[1])}};
  }
  if (opt.compute_metrics) {
    report["metrics"] = {{"m1_as_m2", mapped_json(r.m1_as_m2_metrics)},
                         {"m2_as_m1", mapped_json(r.m2_as_m1_metrics)}};
  }

  std::vector<unsigned char> figure;
  if (a.pictures) {
    Timer tp;
    // The first initial_constraints pairs are the user's landmarks (numbered in
    // the figure), the rest the enrichment's (figure_support.h).
    FigureConstraints c;
    for (size_t k = 0; k < r.correspondences.size(); ++k) {
      const LandmarkPair& p = r.correspondences[k];
      const bool landmark = static_cast<Index>(k) < r.initial_constraints;
      (landmark ? c.landmarks1 : c.enrichment1).push_back(p.src.nearest_vertex());
      (landmark ? c.landmarks2 : c.enrichment2).push_back(p.dst.nearest_vertex());
    }
    FigureOptions fo = figure_options(FigureArgs{});
    // Drawn in M2's frame with the pre-alignment the map itself used.
    if (r.aligned) {
      fo.m1_to_m2 = similarity_affine(r.alignment);
    } else {
      std::cerr << "lsmap map: note: figure drawn without aligning M1 to M2 (fewer than 3 or "
                   "collinear landmarks)\n";
    }
    figure =
        figure_6_2_png(m1, m1.with_vertices(r.m1_as_m2), m2, m2.with_vertices(r.m2_as_m1), c, fo);
    report["timings_s"]["pictures"] = tp.seconds();
  }

  OutputStage stage;  // outputs are built in memory, then staged and moved into place together
  MapFolderWriter folder(stage, a.out);
  folder.mapped_meshes(m1.with_vertices(r.m1_as_m2), m2.with_vertices(r.m2_as_m1), a.format,
                       m1_info.obj_materials, a.m1, m2_info.obj_materials, a.m2);
  folder.correspondences(r.correspondences);
  if (!r.m1_to_m2.empty()) folder.point_map(MapDirection::m1_to_m2, r.m1_to_m2);
  if (!r.m2_to_m1.empty()) folder.point_map(MapDirection::m2_to_m1, r.m2_to_m1);
  if (a.pictures) folder.figure(figure);
  report["timings_s"]["total"] = total.seconds();
  folder.report(report);
  stage.commit();

  if (verbosity() == Verbosity::verbose) {
    std::cerr << "lsmap map: constraints per iteration:";
    for (const auto c : r.constraints_per_iteration) std::cerr << " " << c;
    std::cerr << "\nlsmap map: times (s): load " << load_s << ", setup " << r.timings.setup
              << ", factorize " << r.timings.factorize[0] << " + " << r.timings.factorize[1]
              << ", enrich " << r.timings.enrich << ", pair " << r.timings.pair << ", solve "
              << r.timings.solve << ", metrics " << r.timings.metrics << "\n";
  }
  std::ostream& out = summary_stream();
  out << "lsmap map (" << to_string(opt.mode) << ", " << limit.threads()
      << " threads): " << r.initial_constraints << " -> " << r.correspondences.size()
      << " constraints in " << report["timings_s"]["total"].get<double>() << " s";
  if (opt.compute_metrics) {
    out << "; error mean/max M1'->M2 " << r.m1_as_m2_metrics.error.mean << "/"
        << r.m1_as_m2_metrics.error.max << ", M2'->M1 " << r.m2_as_m1_metrics.error.mean << "/"
        << r.m2_as_m1_metrics.error.max;
  }
  out << " -> " << a.out << "\n";
  if (opt.compute_metrics) {
    // The map-level metrics of both directions, on a line of their own.
    auto line = [&out](const char* name, const MappedMetrics& m) {
      out << "  " << name << ": flipped " << 100 * m.flipped_share << " %, coverage "
          << 100 * m.coverage << " %, area ratio p1/p50/p99 " << m.area_distortion.p1 << "/"
          << m.area_distortion.p50 << "/" << m.area_distortion.p99 << ", round trip "
          << m.round_trip << "\n";
    };
    line("M1'->M2", r.m1_as_m2_metrics);
    line("M2'->M1", r.m2_as_m1_metrics);
  }
  return 0;
}

const Register reg{Command{
    "map", "Map M1 onto M2 and M2 onto M1 from landmark pairs (thesis 5.3)",
    [](CLI::App& app) -> std::function<int()> {
      auto a = std::make_shared<MapArgs>();
      app.add_option("m1", a->m1, "First mesh M1")->required();
      app.add_option("m2", a->m2, "Second mesh M2")->required();
      app.add_option("--landmarks,-l", a->landmarks,
                     "Landmark pairs: a CSV (i,j per line) or JSON file, or two MeshLab .pp "
                     "files (M1's then M2's, paired by point name)")
          ->required()
          ->expected(1, 2);
      app.add_option("--out,-o", a->out,
                     "Output folder: m1_as_m2.*, m2_as_m1.*, correspondences.csv/.json, "
                     "m1_to_m2.csv, m2_to_m1.csv (dense maps), report.json (docs/formats.md)")
          ->required();
      add_mapping_options(app, a->mapping);
      app.add_option(
             "--iterations", a->iterations,
             "Enrichment iterations, at most 1000 (default 3; stops early when one adds no pair)")
          ->check(CLI::Range(0, 1000));
      app.add_option("--group-separation", a->group_separation,
                     "Laplace Voronoi: sites this many constraint spacings apart share one "
                     "solve (paper 0 = one solve per site, fast 4)");
      app.add_option("--threads", a->threads, "Threads (default: all cores)");
      app.add_flag("--deterministic", a->deterministic,
                   "Kept for older scripts: outputs are byte-identical for the same inputs "
                   "and options at any --threads already (see the README)");
      app.add_option("--format", a->format, "Mesh output format: obj (default), off, ply")
          ->check(CLI::IsMember({"obj", "off", "ply"}));
      app.add_option("--index-base", a->index_base, "Index base of CSV landmarks (0 or 1)")
          ->check(CLI::IsMember({0, 1}));
      app.add_flag("--no-metrics", a->no_metrics, "Skip the quality metrics");
      app.add_flag("--pictures", a->pictures,
                   "Also write figure_6_2.png: M1 | M2' | M1' | M2, error colour map (Fig. 6.2)");
      add_progress_option(app, a->progress);
      add_memory_cap_option(app, a->memory_cap);
      return [a] { return run_map(*a); };
    }}};

}  // namespace
}  // namespace lsmap::cli
