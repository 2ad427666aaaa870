#pragma once
/// @file landmark_files.h
/// Reading landmark files, shared by the subcommands (cli_inputs.cpp) and the
/// picker's "Load" (tools/pick): one place that knows which files make a set.

#include <string>
#include <vector>

#include "lsmap/landmarks/landmark_file.h"

namespace lsmap::cli {

/// Reads the raw landmarks of `paths`: one CSV/TXT/CONS or JSON file, or two
/// MeshLab .pp files (M1's, then M2's, paired by point name). `source` receives
/// the name later errors should use ("a.pp + b.pp" for a pair). UsageError for
/// a wrong number of files, InputError naming the file when one cannot be
/// opened or parsed.
RawLandmarks read_landmark_files(const std::vector<std::string>& paths, Index index_base,
                                 std::string& source);

}  // namespace lsmap::cli
