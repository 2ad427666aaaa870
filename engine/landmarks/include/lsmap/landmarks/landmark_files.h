#pragma once
/// @file landmark_files.h
/// Reading landmark files from paths: the file-opening edge of the landmark
/// library (library lsmap::landmark_files, part of lsmap::engine). The parsers
/// themselves (landmark_file.h) read std::istream and open nothing; this is the
/// one place that knows which files make a set and opens them, shared by the
/// command line, the picker's Load and library users (docs/formats.md).

#include <string>
#include <vector>

#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {

/// Reads the raw landmarks of `paths`: one CSV (.csv, .txt, .cons) or JSON file,
/// or two MeshLab .pp files (M1's, then M2's, paired by point name).
/// @param index_base  0 or 1, for CSV files (JSON files carry their own).
/// @param source  if not null, receives the name later messages should use:
///   the path, or "a.pp + b.pp" for a pair (pass it to resolve_landmarks()).
/// @throws UsageError  for no file, more than two, two that are not .pp, a
///   lone .pp file, or an unknown extension.
/// @throws InputError  naming the file when one cannot be opened or parsed.
RawLandmarks read_landmark_files(const std::vector<std::string>& paths, Index index_base = 0,
                                 std::string* source = nullptr);

/// Reads, resolves and validates landmark files against two meshes:
/// read_landmark_files(), resolve_landmarks() and validate_landmarks() in one
/// call, with ComponentPolicy::require. The validated landmarks, ready for
/// map_surfaces().
/// @throws UsageError, InputError  as those three functions do.
Landmarks read_landmarks(const std::vector<std::string>& paths, const Mesh& m1, const Mesh& m2,
                         Index index_base = 0);

}  // namespace lsmap
