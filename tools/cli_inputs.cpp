#include "cli_inputs.h"

#include <fstream>
#include <sstream>

#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"

namespace lsmap::cli {
namespace {

std::ifstream open_input(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error(path, "", "cannot open the landmark file");
  return in;
}

}  // namespace

ComponentPolicy parse_component_policy(const std::string& name) {
  if (name == "require") return ComponentPolicy::require;
  if (name == "pin") return ComponentPolicy::pin;
  throw UsageError("unknown component policy '" + name + "'; expected require or pin");
}

LoadedLandmarks load_landmarks(const std::vector<std::string>& paths, const Mesh& m1,
                               const Mesh& m2, ComponentPolicy policy, Index index_base) {
  if (paths.empty() || paths.size() > 2) {
    throw UsageError("--landmarks: expected one file (CSV or JSON) or two .pp files");
  }
  RawLandmarks raw;
  std::string source = paths[0];
  const LandmarkFormat format = landmark_format_from_path(paths[0]);
  if (format == LandmarkFormat::picked_points) {
    if (paths.size() != 2) throw UsageError("--landmarks: .pp files come in pairs (M1's and M2's)");
    auto a = open_input(paths[0]);
    auto b = open_input(paths[1]);
    raw = pair_picked_points(read_picked_points(a, paths[0]), read_picked_points(b, paths[1]));
    source = paths[0] + " + " + paths[1];
  } else {
    if (paths.size() != 1) throw UsageError("--landmarks: two files only for .pp pairs");
    auto in = open_input(paths[0]);
    raw = format == LandmarkFormat::json ? read_landmarks_json(in, paths[0])
                                         : read_landmarks_csv(in, paths[0], index_base);
  }
  ResolveReport resolve_report;
  const Landmarks resolved = resolve_landmarks(raw, m1, m2, source, {}, &resolve_report);
  const LandmarkReport report =
      validate_landmarks(resolved, m1, m2, source, policy, resolve_report.elements);
  LoadedLandmarks out;
  out.landmarks = report.landmarks;
  out.notes = resolve_report.notes;
  out.notes.insert(out.notes.end(), report.notes.begin(), report.notes.end());
  for (const auto& c : report.m1_unconstrained) {
    out.pins[0].insert(out.pins[0].end(), c.vertex_list.begin(), c.vertex_list.end());
  }
  for (const auto& c : report.m2_unconstrained) {
    out.pins[1].insert(out.pins[1].end(), c.vertex_list.begin(), c.vertex_list.end());
  }
  return out;
}

void write_text(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& os) { os << text; });
}

nlohmann::json metrics_json(const ApproximationError& e, const TriangleQuality& q, double flipped) {
  return {{"error_mean", e.mean},    {"error_rms", e.rms},   {"error_max", e.max},
          {"quality_mean", q.mean},  {"quality_min", q.min}, {"quality_below_0_1", q.share_below},
          {"flipped_share", flipped}};
}

}  // namespace lsmap::cli
