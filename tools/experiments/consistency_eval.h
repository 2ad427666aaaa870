#pragma once
/// @file consistency_eval.h
/// The `consistency-eval` subcommand of lsmap-experiments: the diagnosis of the two-sided
/// consistency step (lsmap/register/consistency.h, docs/registration.md "Two-sided consistency
/// (engineer K)"). For a map folder of `lsmap map` (m1_as_m2.obj, m2_as_m1.obj) and the pair's
/// ground truth it prints, per side and disagreement tolerance, the share of vertices where the
/// forward map and the inverse estimate disagree, the (Euclidean) ground-truth error of each
/// there, and how often GT-free rules pick the better one per disagreeing region.

#include <string>
#include <vector>

#include "lsmap/core/types.h"

namespace CLI {
class App;
}

namespace lsmap::experiments {

/// Inputs of run_consistency_eval().
struct ConsistencyEvalOptions {
  std::string m1, m2, map_dir;
  std::string gt = "identity";  ///< identity or a dense map file
  int gt_base = 0;
  std::vector<Scalar> tolerances{0.01, 0.02, 0.04};
  std::string landmarks;  ///< optional landmark CSV: adds the landmark-signature rules
};

/// Adds the subcommand to `app`; its callback sets `which` to "consistency-eval".
CLI::App* add_consistency_eval(CLI::App& app, ConsistencyEvalOptions& options, std::string& which);

/// Runs the diagnosis (see the file comment).
/// @throws InputError for unreadable inputs.
void run_consistency_eval(const ConsistencyEvalOptions& options);

}  // namespace lsmap::experiments
