#pragma once
/// @file input_file.h
/// Checks on an input path before it is opened (docs/robustness.md, rows 2 and 37).

#include <cstdint>
#include <fstream>
#include <string>

namespace lsmap {

/// Checks that `path` names a regular file (after symlinks) and returns its size in
/// bytes. Done before open(): opening a FIFO blocks until a writer comes, and a
/// device such as /dev/zero never ends.
/// @param expected  what the file should be, for messages ("a mesh file").
/// @throws InputError  `path: cannot open file (No such file or directory)`,
///   `path: is a directory; expected a mesh file`, `path: is a FIFO (named pipe),
///   not a regular file; expected a mesh file` (also character/block devices, sockets).
std::uintmax_t require_regular_file(const std::string& path, const std::string& expected);

/// Largest landmark file (CSV, JSON, .pp) read.
constexpr std::uintmax_t kMaxLandmarkFileBytes = std::uintmax_t{64} << 20;
/// Largest other text input read whole (dense maps, fields, reports, index lists).
constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{2} << 30;

/// Opens a text input for reading (binary mode) after checking that it is a
/// regular file (a FIFO would block open(), /dev/zero never ends) of at most
/// `max_bytes`. `expected` says what it should be ("a landmark file").
/// @throws InputError  naming `path`: missing, not a regular file, too large
///   (`lm.csv: the file has 3 GiB; expected a landmark file of at most 64 MiB`),
///   or not readable.
std::ifstream open_text_input(const std::string& path, const std::string& expected,
                              std::uintmax_t max_bytes = kMaxTextFileBytes);

/// Turns the recording of note_input_file() on or off (default off: a library
/// user may well rewrite a file it read). The lsmap command turns it on for every
/// subcommand (tools/output_stage.h, prepare_run()). Thread-safe.
void set_input_tracking(bool on);

/// Records `path` (its device and inode) as an input of this process, if input
/// tracking is on. The mesh readers and require_regular_file() do it for every
/// file they accept. Thread-safe.
void note_input_file(const std::string& path);

/// True if `path` exists and is the same file (device and inode: also through a
/// link or another spelling) as an input recorded by note_input_file().
bool is_input_file(const std::string& path);

/// Throws UsageError `path: is also an input of this run; expected an output path
/// that is not an input (writing it would replace the input)` if is_input_file(path).
/// write_file_atomically() and the tools' output staging call it for every output.
void refuse_output_over_input(const std::string& path);

}  // namespace lsmap
