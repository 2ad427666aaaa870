#pragma once
/// @file cli_inputs.h
/// File-level helpers the subcommands share: reading landmark files, writing
/// text outputs atomically, metrics as JSON.

#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lsmap/io/input_file.h"
#include "lsmap/landmarks/landmark_files.h"
#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/landmarks/validate.h"
#include "lsmap/mesh/mesh.h"
#include "lsmap/metrics/approximation.h"
#include "lsmap/metrics/quality.h"

namespace CLI {
class App;
}

namespace lsmap::cli {

/// Landmarks read from one CSV/JSON file or two .pp files, resolved on the
/// meshes and validated.
struct LoadedLandmarks {
  Landmarks landmarks;
  std::array<std::vector<Index>, 2> pins;  ///< vertices to keep in place (policy pin)
  std::vector<std::string> notes;
  /// Signs of a probably wrong input (LandmarkReport::warnings).
  std::vector<std::string> warnings;
};

/// Reads, resolves and validates landmarks. `paths` holds one file (.csv,
/// .txt, .cons, .json) or two MeshLab .pp files (M1's, then M2's).
LoadedLandmarks load_landmarks(const std::vector<std::string>& paths, const Mesh& m1,
                               const Mesh& m2, ComponentPolicy policy, Index index_base = 0);

/// Writes `text` to `path` atomically.
void write_text(const std::string& path, const std::string& text);

/// The metrics block of one mapped mesh in report.json (docs/formats.md).
nlohmann::json metrics_json(const ApproximationError& e, const TriangleQuality& q, double flipped);

/// Parses "component policy" names: require, pin.
ComponentPolicy parse_component_policy(const std::string& name);

/// Parses a memory size: a number of bytes ("1048576"), or a number with a unit
/// K, M, G or T, each a power of 1024, optionally followed by "i" and/or "B"
/// ("512M", "20G", "1.5GiB", "64KB"); "0" or "none" means no cap. Throws
/// UsageError naming `what` (the option or variable) and the expected form.
std::size_t parse_memory_size(const std::string& text, const std::string& what);

/// The memory cap of a run: `option` (the --memory-cap value) if not empty,
/// else the environment variable LSMAP_MEMORY_CAP if set, else 90 % of the
/// physical memory (sysconf). 0 means no cap. UsageError for an invalid value.
std::size_t resolve_memory_cap(const std::string& option);

/// Adds --memory-cap SIZE to a subcommand, storing the text in `value`.
void add_memory_cap_option(CLI::App& app, std::string& value);

}  // namespace lsmap::cli
