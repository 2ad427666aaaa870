#pragma once
/// @file atomic_file.h
/// Atomic file output: a result file is either completely written or not there at all.

#include <functional>
#include <iosfwd>
#include <string>

namespace lsmap {

/// The path a message should name for an output written at `path`: a file in a
/// tools' staging folder (`DIR/.lsmap-staging-…/NAME`) stands for `DIR/NAME`,
/// where it is about to appear; other paths are returned as they are.
std::string shown_output_path(const std::string& path);

/// What write_file_atomically() does when `path` exists already.
enum class IfExists {
  replace,  ///< rename(2) the new file onto it
  fail,     ///< link(2) the new file in, which fails if any entry has the name (no race)
};

/// Suffix of the temporary files write_file_atomically() makes beside `path`
/// (`path` + this + "<pid>-<stamp>-<n>"); a killed run may leave one behind.
constexpr const char* atomic_temp_marker = ".tmp-";

/// Writes a file atomically: `writer` fills a temporary file created in the same
/// directory as `path` (so the final step cannot cross file systems), which is
/// flushed, synced and then renamed onto `path`, replacing any existing file
/// (or, with IfExists::fail, linked in only if nothing has that name).
///
/// If `writer` throws, or writing, flushing or renaming fails, the temporary file
/// is removed and an existing `path` is left untouched. Exceptions thrown by
/// `writer` propagate unchanged; UsageError if `path` is an input of this run
/// (refuse_output_over_input()); I/O failures throw InputError naming `path`
/// (`path: already exists; ...` for IfExists::fail). The stream is binary (no
/// newline translation). The temporary file is registered for removal on a
/// signal while it exists (cleanup_registry.h), and temporary files beside
/// `path` left by killed runs (their process is gone) are removed first.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer,
                           IfExists if_exists = IfExists::replace);

}  // namespace lsmap
