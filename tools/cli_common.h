#pragma once
/// @file cli_common.h
/// Shared plumbing of the lsmap subcommands: registration, progress output.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "lsmap/core/progress.h"

namespace lsmap::cli {

/// A subcommand: `setup` adds its options to the CLI11 subcommand and returns
/// the function that runs it (returning the process exit code).
struct Command {
  std::string name;
  std::string help;
  std::function<std::function<int()>(CLI::App&)> setup;
};

/// All registered subcommands, in registration order.
std::vector<Command>& commands();

/// Registers a subcommand at static-initialisation time (one per cmd_*.cpp).
struct Register {
  explicit Register(Command c);
};

/// --progress auto|bar|jsonl|none (progress_bar.cpp, nothing under -q): one bar
/// on stderr (auto: only on a terminal), or JSON lines for other programs.
ProgressCallback make_progress(const std::string& mode);

/// Records the process's arguments (main() calls it first).
void set_command_line(int argc, char** argv);
/// The arguments recorded by set_command_line() (argv[0] included), e.g. for
/// report.json's `command`.
const std::vector<std::string>& command_line();

/// Adds --progress to a subcommand, storing the choice in `mode`.
void add_progress_option(CLI::App& app, std::string& mode);

}  // namespace lsmap::cli
