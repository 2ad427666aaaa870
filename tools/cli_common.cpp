#include "cli_common.h"

#include <iostream>

namespace lsmap::cli {

namespace {
std::vector<std::string>& stored_command_line() {
  static std::vector<std::string> args;
  return args;
}
}  // namespace

void set_command_line(int argc, char** argv) { stored_command_line().assign(argv, argv + argc); }

const std::vector<std::string>& command_line() { return stored_command_line(); }

std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}

Register::Register(Command c) { commands().push_back(std::move(c)); }

void add_progress_option(CLI::App& app, std::string& mode) {
  app.add_option("--progress", mode, "Progress output: auto (bar on a terminal), bar, jsonl, none")
      ->check(CLI::IsMember({"auto", "bar", "jsonl", "none"}))
      ->default_val("auto");
}

}  // namespace lsmap::cli
