#pragma once
/// @file landmark_files.h
/// Reading landmark files, shared by the subcommands (cli_inputs.cpp) and the
/// picker's "Load" (tools/pick): one place that knows which files make a set.

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "lsmap/landmarks/landmark_file.h"

namespace lsmap::cli {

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

/// Reads the raw landmarks of `paths`: one CSV/TXT/CONS or JSON file, or two
/// MeshLab .pp files (M1's, then M2's, paired by point name). `source` receives
/// the name later errors should use ("a.pp + b.pp" for a pair). UsageError for
/// a wrong number of files, InputError naming the file when one cannot be
/// opened or parsed.
RawLandmarks read_landmark_files(const std::vector<std::string>& paths, Index index_base,
                                 std::string& source);

}  // namespace lsmap::cli
