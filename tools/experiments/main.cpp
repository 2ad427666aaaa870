// lsmap-experiments: writes the E2, E3 and E4 experiment pairs of the thesis'
// Tables 6.1-6.3 (meshes and landmark files), deterministically.
// Exit codes as lsmap: 0 ok, 2 bad usage, 3 bad input, 4 numerical failure.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "consistency_eval.h"
#include "generators.h"
#include "gt_landmarks.h"
#include "lsmap/core/error.h"
#include "register_eval.h"

#ifndef LSMAP_DEFAULT_SHARED_DATA
#define LSMAP_DEFAULT_SHARED_DATA "../shared/data"
#endif

int main(int argc, char** argv) {
  using namespace lsmap::experiments;
  CLI::App app{"lsmap-experiments: generates the E2/E3/E4 experiment meshes and landmarks"};
  app.require_subcommand(1);
  GeneratorOptions options;
  options.shared_data = LSMAP_DEFAULT_SHARED_DATA;
  bool quiet = false;
  std::string which;
  auto add = [&](const std::string& name, const std::string& help) {
    CLI::App* sub = app.add_subcommand(name, help);
    sub->add_option("--out", options.out_dir, "Output folder (created if missing)")->required();
    sub->add_option("--data", options.shared_data, "The shared/data folder")->capture_default_str();
    sub->add_flag("--quiet", quiet, "Print nothing but errors");
    sub->callback([&which, name] { which = name; });
  };
  add("tori", "E2: large and small torus (1000 v each) and 16 landmarks into OUT");
  add("e3", "E3: Armadillo (~173k v) and deformed, remeshed Armadillo (~175k v), 41 landmarks");
  add("e4", "E4: closed (~53k v) and holed (~103k v) falcon statue, 53 landmarks");
  add("all", "All three into OUT/e2, OUT/e3, OUT/e4");
  add("million", "TOSCA david0/david1 Loop-subdivided twice (841k v each), 30 landmarks");
  GtLandmarkOptions gt;
  CLI::App* gt_sub = app.add_subcommand(
      "gt-landmarks",
      "K landmark pairs: farthest-point samples on M1 and their ground-truth images");
  gt_sub->add_option("--m1", gt.m1, "Mesh A (landmark sources)")->required();
  gt_sub->add_option("--m2", gt.m2, "Mesh B (landmark targets)")->required();
  gt_sub
      ->add_option("--gt", gt.gt, "identity, or a dense map file (line k = image of A's vertex k)")
      ->capture_default_str();
  gt_sub->add_option("--gt-base", gt.gt_base, "Index base of the dense map (0 or 1)")
      ->capture_default_str();
  gt_sub->add_option("--count", gt.count, "Number of landmark pairs")->capture_default_str();
  gt_sub->add_option("--out", gt.out, "Landmark CSV to write")->required();
  gt_sub->add_flag("--quiet", quiet, "Print nothing but errors");
  gt_sub->callback([&which] { which = "gt-landmarks"; });
  RegisterEvalOptions reg;
  add_register_eval(app, reg, which);
  ConsistencyEvalOptions cons;
  add_consistency_eval(app, cons, which);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is a ParseError with exit code 0: print it and succeed; any other
    // parse error prints its message and is a usage error.
    return app.exit(e) == 0 ? 0 : static_cast<int>(lsmap::ExitCode::usage);
  }
  options.verbose = !quiet;
  try {
    if (which == "tori") generate_tori(options);
    if (which == "e3") generate_e3(options);
    if (which == "e4") generate_e4(options);
    if (which == "million") generate_million(options);
    if (which == "gt-landmarks") {
      gt.verbose = !quiet;
      generate_gt_landmarks(gt);
    }
    if (which == "register-eval") run_register_eval(reg);
    if (which == "consistency-eval") run_consistency_eval(cons);
    if (which == "all") {
      const std::filesystem::path root(options.out_dir);
      GeneratorOptions o = options;
      o.out_dir = (root / "e2").string();
      generate_tori(o);
      o.out_dir = (root / "e3").string();
      generate_e3(o);
      o.out_dir = (root / "e4").string();
      generate_e4(o);
    }
  } catch (const lsmap::Error& e) {
    std::cerr << "lsmap-experiments: error: " << e.what() << "\n";
    return static_cast<int>(e.exit_code());
  } catch (const std::exception& e) {
    std::cerr << "lsmap-experiments: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
