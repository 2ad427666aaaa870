#include "cli_common.h"

#include <unistd.h>

#include <cstdio>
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

ProgressCallback make_progress(const std::string& mode) {
  std::string m = mode;
  if (m == "auto") m = isatty(fileno(stderr)) ? "bar" : "none";
  if (m == "none") return {};
  if (m == "jsonl") {
    return [](const ProgressEvent& e) {
      std::fprintf(stderr, "{\"phase\":\"%s\",\"done\":%g,\"total\":%g}\n", e.phase.c_str(), e.done,
                   e.total);
    };
  }
  return [](const ProgressEvent& e) {
    const int width = 30;
    const double frac = e.total > 0 ? e.done / e.total : 0;
    const int filled = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r%-12s [%s%s] %5.1f%%", e.phase.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 100 * frac);
    if (e.total > 0 && e.done >= e.total) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

void add_progress_option(CLI::App& app, std::string& mode) {
  app.add_option("--progress", mode, "Progress output: auto (bar on a terminal), bar, jsonl, none")
      ->check(CLI::IsMember({"auto", "bar", "jsonl", "none"}))
      ->default_val("auto");
}

}  // namespace lsmap::cli
