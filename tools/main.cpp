// lsmap: command line of the inter-surface mapping engine.
// Exit codes (DESIGN §5): 0 ok, 2 bad usage, 3 bad input, 4 numerical failure.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_common.h"
#include "lsmap/core/error.h"
#include "openmp_env.h"
#include "output_stage.h"

int main(int argc, char** argv) {
  lsmap::cli::limit_openmp_threads(argv);
  lsmap::cli::prepare_run(argc, argv);  // SIGINT/SIGTERM leave no temporary files; outputs never
                                        // replace inputs
  CLI::App app{"lsmap: maps one triangle mesh onto another with constrained Laplacians"};
  app.require_subcommand(1);
  std::function<int()> run;
  for (const auto& cmd : lsmap::cli::commands()) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.help);
    auto fn = cmd.setup(*sub);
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
  try {
    return run ? run() : 0;
  } catch (const lsmap::Error& e) {
    std::cerr << "lsmap: error: " << e.what() << "\n";
    return static_cast<int>(e.exit_code());
  } catch (const std::bad_alloc&) {
    std::cerr << "lsmap: error: out of memory\n";
    return static_cast<int>(lsmap::ExitCode::numerical);
  } catch (const std::exception& e) {
    std::cerr << "lsmap: internal error: " << e.what() << "\n";
    return 1;
  }
}
