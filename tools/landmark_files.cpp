#include "landmark_files.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "lsmap/core/error.h"
#include "lsmap/io/input_file.h"

namespace lsmap::cli {
namespace {

std::ifstream open_input(const std::string& path) {
  return open_text_input(path, "a landmark file", kMaxLandmarkFileBytes);
}

}  // namespace

std::ifstream open_text_input(const std::string& path, const std::string& expected,
                              std::uintmax_t max_bytes) {
  const std::uintmax_t size = require_regular_file(path, expected);
  if (size > max_bytes) {
    throw_input_error(path, "",
                      "the file has " + format_bytes(static_cast<double>(size)) + "; expected " +
                          expected + " of at most " + format_bytes(static_cast<double>(max_bytes)));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw_input_error(path, "", std::string("cannot open file (") + std::strerror(errno) + ")");
  }
  return in;
}

RawLandmarks read_landmark_files(const std::vector<std::string>& paths, Index index_base,
                                 std::string& source) {
  if (paths.empty() || paths.size() > 2) {
    throw UsageError("--landmarks: expected one file (CSV or JSON) or two .pp files");
  }
  source = paths[0];
  const LandmarkFormat format = landmark_format_from_path(paths[0]);
  if (format == LandmarkFormat::picked_points) {
    if (paths.size() != 2) throw UsageError("--landmarks: .pp files come in pairs (M1's and M2's)");
    auto a = open_input(paths[0]);
    auto b = open_input(paths[1]);
    source = paths[0] + " + " + paths[1];
    return pair_picked_points(read_picked_points(a, paths[0]), read_picked_points(b, paths[1]));
  }
  if (paths.size() != 1) throw UsageError("--landmarks: two files only for .pp pairs");
  auto in = open_input(paths[0]);
  return format == LandmarkFormat::json ? read_landmarks_json(in, paths[0])
                                        : read_landmarks_csv(in, paths[0], index_base);
}

}  // namespace lsmap::cli
