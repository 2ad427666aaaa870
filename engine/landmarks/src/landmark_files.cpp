// Landmark files from paths: open, dispatch on the extension, parse (the
// parsers read std::istream; this file is the only one here that opens files).

#include "lsmap/landmarks/landmark_files.h"

#include <fstream>

#include "lsmap/core/error.h"
#include "lsmap/io/input_file.h"
#include "lsmap/landmarks/validate.h"

namespace lsmap {
namespace {

std::ifstream open_input(const std::string& path) {
  return open_text_input(path, "a landmark file", kMaxLandmarkFileBytes);
}

}  // namespace

RawLandmarks read_landmark_files(const std::vector<std::string>& paths, Index index_base,
                                 std::string* source) {
  if (paths.empty() || paths.size() > 2) {
    throw UsageError("--landmarks: expected one file (CSV or JSON) or two .pp files");
  }
  std::string name = paths[0];
  const LandmarkFormat format = landmark_format_from_path(paths[0]);
  RawLandmarks raw;
  if (format == LandmarkFormat::picked_points) {
    if (paths.size() != 2) throw UsageError("--landmarks: .pp files come in pairs (M1's and M2's)");
    auto a = open_input(paths[0]);
    auto b = open_input(paths[1]);
    name = paths[0] + " + " + paths[1];
    raw = pair_picked_points(read_picked_points(a, paths[0]), read_picked_points(b, paths[1]));
  } else {
    if (paths.size() != 1) throw UsageError("--landmarks: two files only for .pp pairs");
    auto in = open_input(paths[0]);
    raw = format == LandmarkFormat::json ? read_landmarks_json(in, paths[0])
                                         : read_landmarks_csv(in, paths[0], index_base);
  }
  if (source) *source = name;
  return raw;
}

Landmarks read_landmarks(const std::vector<std::string>& paths, const Mesh& m1, const Mesh& m2,
                         Index index_base) {
  std::string source;
  const RawLandmarks raw = read_landmark_files(paths, index_base, &source);
  ResolveReport resolved;
  const Landmarks l = resolve_landmarks(raw, m1, m2, source, {}, &resolved);
  return validate_landmarks(l, m1, m2, source, ComponentPolicy::require, resolved.elements)
      .landmarks;
}

}  // namespace lsmap
