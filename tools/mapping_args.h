#pragma once
/// @file mapping_args.h
/// The mapping options that `lsmap map` and `lsmap pick` (its Bake button)
/// share: one definition of the flags, their help and their conversion to
/// lsmap::MapOptions.

#include <string>

#include "lsmap/core/types.h"
#include "lsmap/pipeline/map_options.h"

namespace CLI {
class App;
}

namespace lsmap::cli {

/// The shared mapping options as given on the command line.
struct MappingArgs {
  std::string mode = "fast", laplacian = "combinatorial", distance = "laplace", policy = "require",
              registration = "",     ///< "" = the mode's default
      register_start = "",           ///< "" = kDefaultRegisterStart
      register_untangle = "",        ///< "" = the default (RegistrationOptions::untangle_regions)
      register_untangle_retry = "",  ///< "" = the default (UntangleOptions::retry_rejected)
      register_consistency = "",     ///< "" = the default (RegistrationOptions::consistency_pass)
      register_average = "",         ///< "" = the default (RegistrationOptions::average_pass)
      register_relax = "",           ///< "" = the default (RegistrationOptions::relax_flips)
      register_reembed = "",         ///< "" = the default (RegistrationOptions::reembed_flips)
      register_polish = "";          ///< "" = the default (RegistrationOptions::polish_flips)
  int refine = -1;
  Index batch = 0, block = 0;
  double alpha = kDefaultAlpha, separation = 1.0, distance_ratio = -1, guard_tolerance = -1;

  /// MapOptions with these fields set (names parsed; UsageError for a bad one).
  /// The fields a command owns (iterations, metrics, progress...) keep their defaults.
  MapOptions map_options() const;
};

/// Adds --mode, --laplacian, --distance, --batch, --block, --refine,
/// --separation, --distance-ratio, --alpha, --register, --register-start, --register-untangle,
/// --register-untangle-retry, --register-relax, --register-reembed, --register-polish,
/// --guard-tolerance and --component-policy to a subcommand.
void add_mapping_options(CLI::App& app, MappingArgs& args);

}  // namespace lsmap::cli
