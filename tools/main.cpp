// lsmap: command line of the inter-surface mapping engine.
// Exit codes: 0 ok, 2 bad usage, 3 bad input, 4 numerical failure (README).
#include <CLI/CLI.hpp>
#include <cstring>
#include <iostream>

#include "cli_common.h"
#include "help_examples.h"
#include "lsmap/core/error.h"
#include "openmp_env.h"
#include "progress_bar.h"
#include "verbosity.h"
#include "version.h"

namespace {

// "lsmap mpa": the first argument that is not an option must be a subcommand.
// Returns the exit code when it is not (0 when it is, or when there is none).
int check_subcommand_name(int argc, char** argv) {
  std::vector<std::string> names;
  for (const auto& cmd : lsmap::cli::commands()) names.push_back(cmd.name);
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') continue;
    const std::string typed = argv[i];
    for (const std::string& n : names) {
      if (n == typed) return 0;
    }
    std::cerr << "lsmap: unknown command '" << typed << "'";
    const std::string guess = lsmap::cli::closest_command(typed, names);
    if (!guess.empty()) std::cerr << " (did you mean '" << guess << "'?)";
    std::cerr << "; the commands are";
    for (const std::string& n : names) std::cerr << " " << n;
    std::cerr << " (lsmap --help)\n";
    return static_cast<int>(lsmap::ExitCode::usage);
  }
  return 0;
}

}  // namespace
#include "output_stage.h"

int main(int argc, char** argv) {
  lsmap::cli::set_command_line(argc, argv);
  lsmap::cli::limit_openmp_threads(argv);
  if (const int rc = check_subcommand_name(argc, argv)) return rc;
  lsmap::cli::prepare_run(argc, argv);  // SIGINT/SIGTERM leave no temporary files; outputs never
                                        // replace inputs
  CLI::App app{"lsmap: maps one triangle mesh onto another with constrained Laplacians"};
  app.require_subcommand(1);
  app.fallthrough();  // -q/-v also after the subcommand
  app.set_version_flag("--version", std::string("lsmap ") + lsmap::cli::lsmap_version());
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet,
               "Only warnings and errors on stderr (no notes, progress or summary)");
  app.add_flag("-v,--verbose", verbose,
               "More detail (map: per-iteration constraints and phase times)");
  app.footer(
      "Examples:\n  lsmap map data/e2/m1.off data/e2/m2.off -l data/e2/landmarks.csv -o out/e2\n"
      "  lsmap map --help\n  lsmap --version");
  std::function<int()> run;
  for (const auto& cmd : lsmap::cli::commands()) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.help);
    auto fn = cmd.setup(*sub);
    // Examples after the subcommand's own footer (check's lists its JSON fields).
    const std::string examples = lsmap::cli::help_examples(cmd.name);
    const std::string footer = sub->get_footer();
    sub->footer(footer.empty() ? examples : footer + "\n\n" + examples);
    sub->callback([&run, fn] { run = fn; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message
    return static_cast<int>(lsmap::ExitCode::usage);
  }
  if (quiet && verbose) {
    std::cerr << "lsmap: --quiet and --verbose exclude each other\n";
    return static_cast<int>(lsmap::ExitCode::usage);
  }
  lsmap::cli::set_verbosity(quiet     ? lsmap::cli::Verbosity::quiet
                            : verbose ? lsmap::cli::Verbosity::verbose
                                      : lsmap::cli::Verbosity::normal);
  // Under -q the commands whose stdout is only a summary line print nothing
  // there (eval's JSON, check's report and pick's URL are their results).
  if (quiet) {
    for (const char* name : {"map", "lsmesh", "transfer", "morph", "render"}) {
      if (app.got_subcommand(name)) std::cout.rdbuf(nullptr);
    }
  }
  try {
    const int rc = run ? run() : 0;
    lsmap::cli::end_progress_line();
    return rc;
  } catch (const lsmap::Error& e) {
    lsmap::cli::end_progress_line();
    std::cerr << "lsmap: error: " << e.what() << "\n";
    return static_cast<int>(e.exit_code());
  } catch (const std::bad_alloc&) {
    lsmap::cli::end_progress_line();
    std::cerr << "lsmap: error: out of memory\n";
    return static_cast<int>(lsmap::ExitCode::numerical);
  } catch (const std::exception& e) {
    lsmap::cli::end_progress_line();
    std::cerr << "lsmap: internal error: " << e.what() << "\n";
    return 1;
  }
}
