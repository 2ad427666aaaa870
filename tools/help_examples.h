#pragma once
/// @file help_examples.h
/// The "Examples:" footer of every subcommand's --help, and the "did you mean"
/// suggestion for a mistyped subcommand.

#include <cstddef>
#include <string>
#include <vector>

namespace lsmap::cli {

/// "Examples:\n  lsmap map ...\n" for a subcommand name; empty for an unknown one.
std::string help_examples(const std::string& command);

/// Levenshtein distance (insertions, deletions, substitutions of one character).
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The name in `names` closest to `typed` within 2 edits (the first on a tie),
/// or empty if none is that close.
std::string closest_command(const std::string& typed, const std::vector<std::string>& names);

}  // namespace lsmap::cli
