#pragma once
/// @file verbosity.h
/// How much the subcommands say: lsmap -q/--quiet (warnings and errors only)
/// and -v/--verbose (more detail where a command has it).

#include <ostream>
#include <string>

namespace lsmap::cli {

enum class Verbosity { quiet, normal, verbose };

/// Set once by main() from -q/--quiet and -v/--verbose.
void set_verbosity(Verbosity v);
Verbosity verbosity();

/// Prints "lsmap <command>: note: <text>" on stderr, unless quiet.
void print_note(const std::string& command, const std::string& text);
/// Prints "lsmap <command>: warning: <text>" on stderr (also when quiet).
void print_warning(const std::string& command, const std::string& text);
/// Where a subcommand writes its summary line: std::cout, or a stream that
/// drops everything when quiet. Ends the progress bar's line first.
std::ostream& summary_stream();

}  // namespace lsmap::cli
