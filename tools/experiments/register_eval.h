#pragma once
/// @file register_eval.h
/// The `register-eval` subcommand of lsmap-experiments: the tuning harness of the registration
/// stage (lsmap/register/registration.h). For one pair of meshes it maps them with
/// map_surfaces() (landmarks only and fast mode's enrichment), registers M1' onto M2 and M2'
/// onto M1 from either start with every combination of the listed settings, and prints one line
/// per run: ground-truth mean / median of M1' (lsmap/metrics/ground_truth.h), flipped shares and
/// folds of both sides, and times.

#include <string>
#include <vector>

#include "lsmap/core/types.h"

namespace CLI {
class App;
}

namespace lsmap::experiments {

/// Inputs of run_register_eval(); list fields are swept as a cartesian product.
struct RegisterEvalOptions {
  std::string m1, m2;
  std::string gt = "identity";  ///< identity, a dense map file, or "none" (no evaluation)
  int gt_base = 0;
  std::string landmarks;  ///< a CSV landmark file; empty: `count` FPS landmarks from the GT
  Index count = 30;
  std::string starts = "lo,en";  ///< starts: lo (landmarks-only LS mesh), en (fast, enriched)
  int map_iterations = 3;        ///< enrichment iterations of the `en` start
  std::vector<int> iterations{0}, stages{0};
  std::vector<Scalar> lambda_start{0}, lambda_end{0}, angle{60}, outlier{3}, coverage{0};
  std::vector<int> presmooth{0};
  int warmup = 0;  ///< RegistrationOptions::warmup_iterations
  std::vector<Scalar> local_search{0.5};
  /// RegistrationOptions::coarse_stages / coarse_rings / freeze_iterations /
  /// freeze_displacement (negative or 0: the default, as there).
  std::vector<int> coarse_stages{-1}, coarse_rings{0}, freeze{-1};
  std::vector<Scalar> freeze_displacement{0};
  /// RegistrationOptions::closed_form_rotations (1/0; -1: the default)
  std::vector<int> closed_form_rotations{-1};
  std::vector<int> on_sheet{-1};            ///< the on-sheet pass off (0) / on (1) (-1: default)
  int on_sheet_rounds = 0;                  ///< its rounds (0: OnSheetOptions' default)
  int on_sheet_solve = -1;                  ///< its solve_iterations (-1: default)
  Scalar on_sheet_weight = 0;               ///< its data_weight (0: default)
  Scalar on_sheet_turn = 0;                 ///< its max_turn_degrees (0: default)
  std::vector<int> on_sheet_backtrack{-1};  ///< its backtrack_steps (list; -1: default)
  int repair = 1;                           ///< fold repair on (1) or off (0)
  int threads = 2;
  int repeat = 1;           ///< run each setting this many times (timing noise)
  bool both_sides = true;   ///< also register M2' onto M1
  std::string out;          ///< JSON lines file to append every run to (empty: none)
  std::string name;         ///< pair name for the output lines
  Index max_evaluated = 0;  ///< GT pairs evaluated (0: all; MapErrorOptions::max_evaluated)
};

/// Adds the subcommand to `app`; its callback sets `which` to "register-eval".
CLI::App* add_register_eval(CLI::App& app, RegisterEvalOptions& options, std::string& which);

/// Runs the evaluation (see the file comment).
/// @throws InputError for unreadable inputs, UsageError for a bad start name.
void run_register_eval(const RegisterEvalOptions& options);

}  // namespace lsmap::experiments
