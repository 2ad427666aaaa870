#pragma once
/// @file atomic_file.h
/// Atomic file output: a result file is either completely written or not there at all.

#include <functional>
#include <iosfwd>
#include <string>

namespace lsmap {

/// Writes a file atomically: `writer` fills a temporary file created in the same
/// directory as `path` (so the final step cannot cross file systems), which is
/// flushed, synced and then renamed onto `path`, replacing any existing file.
///
/// If `writer` throws, or writing, flushing or renaming fails, the temporary file
/// is removed and an existing `path` is left untouched. Exceptions thrown by
/// `writer` propagate unchanged; I/O failures throw InputError naming `path`.
/// The stream is binary (no newline translation).
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& writer);

}  // namespace lsmap
