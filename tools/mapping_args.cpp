#include "mapping_args.h"

#include <CLI/CLI.hpp>

namespace lsmap::cli {

MapOptions MappingArgs::map_options() const {
  MapOptions opt;
  opt.mode = parse_map_mode(mode);
  opt.laplacian = parse_laplacian_type(laplacian);
  opt.distance = parse_distance_kind(distance);
  opt.batch = batch;
  opt.block_columns = block;
  opt.alpha = alpha;
  opt.refine_steps = refine;
  opt.separation = separation;
  opt.distance_ratio = distance_ratio;
  if (!registration.empty()) opt.register_mode = parse_register_mode(registration);
  if (!register_start.empty()) opt.register_start = parse_register_start(register_start);
  if (!register_untangle.empty()) opt.registration.untangle_regions = register_untangle == "on";
  if (!register_consistency.empty())
    opt.registration.consistency_pass = register_consistency == "on";
  if (!register_average.empty()) opt.registration.average_pass = register_average == "on";
  if (!register_relax.empty()) opt.registration.relax_flips = register_relax == "on";
  if (!register_reembed.empty()) opt.registration.reembed_flips = register_reembed == "on";
  if (!register_polish.empty()) opt.registration.polish_flips = register_polish == "on";
  if (!register_untangle_retry.empty()) {
    opt.registration.untangle.retry_rejected = register_untangle_retry != "off";
    opt.registration.untangle.best_of_both = register_untangle_retry == "both";
  }
  opt.guard_tolerance = guard_tolerance;
  return opt;
}

void add_mapping_options(CLI::App& app, MappingArgs& a) {
  app.add_option("--mode", a.mode, "fast (default) or paper (the thesis as written)")
      ->check(CLI::IsMember({"paper", "fast"}));
  app.add_option("--laplacian", a.laplacian,
                 "combinatorial (default), cotangent, normalized-cotangent, "
                 "symmetrized-cotangent, dec");
  app.add_option("--distance", a.distance, "Voronoi distance: laplace (default) or dijkstra")
      ->check(CLI::IsMember({"laplace", "dijkstra"}));
  app.add_option("--batch", a.batch, "Pairs per re-solve, at most (paper 1, fast 256)");
  app.add_option("--block", a.block, "Field right-hand sides per solve (paper 1, fast 32)");
  app.add_option("--refine", a.refine, "Refinement steps per final solve (paper 0, fast 1)");
  app.add_option("--separation", a.separation,
                 "Batches: minimum gap between the pairs of one batch, in constraint "
                 "spacings sqrt(area/constraints) (default 1; 0 = none)");
  app.add_option("--distance-ratio", a.distance_ratio,
                 "Batches: a pair waits if it is this many times farther than the round's "
                 "closest pair (or than half an edge) (paper: unused, fast 2; 0 = off)");
  app.add_option("--guard-tolerance", a.guard_tolerance,
                 "Enrichment guard: skip a pair whose geodesic distances to the nearest "
                 "landmarks disagree between the meshes by more than this, in sqrt(area) "
                 "(paper 0 = off, fast 0.1; 0 = off)");
  app.add_option("--alpha", a.alpha, "Constraint weight")->capture_default_str();
  app.add_option("--register", a.registration,
                 "Registration after the iterations: arap (fast default: M1' and M2' moved onto "
                 "the other surface, keeping their shape, landmarks hard) or none (paper "
                 "default: the least-squares maps)")
      ->check(CLI::IsMember({"none", "arap"}));
  app.add_option("--register-start", a.register_start,
                 "Where the registration starts: landmarks (the landmarks-only least-squares "
                 "map, before enrichment), enriched (the map after the iterations), aligned "
                 "(the mesh itself, similarity-fitted to the landmarks and bent onto them as "
                 "rigidly as possible) or best (default: both sides from landmarks and from "
                 "aligned; the pair takes aligned only if it folds less and round-trips "
                 "better)")
      ->check(CLI::IsMember({"landmarks", "enriched", "aligned", "best"}));
  app.add_option("--register-untangle", a.register_untangle,
                 "Region untangle after the registration's fold repair: on (default) or off: "
                 "regions of faces flipped against the other surface restarted from their rest "
                 "shape and re-registered alone, kept where they flip less")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--register-consistency", a.register_consistency,
                 "Two-sided consistency step after the untangle: on (default) or off: regions "
                 "where M1' and the inverse estimate from M2' (and the reverse) disagree, and the "
                 "inverse flips fewer faces, re-solved towards it, kept where they flip no more")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--register-average", a.register_average,
                 "Averaging pass after the consistency step: on (default) or off: each M' "
                 "re-solved as a whole towards the midpoint of itself and the inverse estimate "
                 "from the other side's M', kept where it flips no more")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--register-untangle-retry", a.register_untangle_retry,
                 "Region untangle, second pairing: off (default: closest points only), "
                 "rejected (the regions the guard rejects are solved again with pairs searched "
                 "along the normal) or both (every region solved both ways, the better kept)")
      ->check(CLI::IsMember({"off", "rejected", "both"}));
  app.add_option("--register-relax", a.register_relax,
                 "Surface relaxation after the consistency step: on (default) or off: the "
                 "vertices of the faces still flipped or folded, plus rings, moved toward their "
                 "neighbours on the other surface, kept where they flip less")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--register-reembed", a.register_reembed,
                 "Local re-embedding after the relaxation: on (default) or off: each part still "
                 "flipped or folded, plus rings, embedded in a plane with its rim fixed (Tutte) "
                 "and lifted back onto the other surface, kept where it flips less")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--register-polish", a.register_polish,
                 "Vertex polish after the re-embedding: on (default) or off: each vertex of a "
                 "face still flipped or folded moved on the other surface toward its "
                 "neighbours where no face is newly flipped and flipped + folded faces drop")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--component-policy", a.policy,
                 "A component without landmarks: require (error, default) or pin (kept in "
                 "place)")
      ->check(CLI::IsMember({"require", "pin"}));
}

}  // namespace lsmap::cli
