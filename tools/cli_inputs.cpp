#include "cli_inputs.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"
#include "lsmap/landmarks/landmark_files.h"

namespace lsmap::cli {
ComponentPolicy parse_component_policy(const std::string& name) {
  if (name == "require") return ComponentPolicy::require;
  if (name == "pin") return ComponentPolicy::pin;
  throw UsageError("unknown component policy '" + name + "'; expected require or pin");
}

LoadedLandmarks load_landmarks(const std::vector<std::string>& paths, const Mesh& m1,
                               const Mesh& m2, ComponentPolicy policy, Index index_base) {
  std::string source;
  const RawLandmarks raw = read_landmark_files(paths, index_base, &source);
  ResolveReport resolve_report;
  const Landmarks resolved = resolve_landmarks(raw, m1, m2, source, {}, &resolve_report);
  const LandmarkReport report =
      validate_landmarks(resolved, m1, m2, source, policy, resolve_report.elements);
  LoadedLandmarks out;
  out.landmarks = report.landmarks;
  out.notes = resolve_report.notes;
  out.notes.insert(out.notes.end(), report.notes.begin(), report.notes.end());
  out.warnings = report.warnings;
  out.pins = pinned_vertices(report);
  return out;
}

void write_text(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& os) { os << text; });
}

std::size_t parse_memory_size(const std::string& text, const std::string& what) {
  const auto bad = [&]() -> std::size_t {
    throw UsageError(what + ": '" + text +
                     "' is not a memory size; expected a number of bytes or a number with K, M, G "
                     "or T (powers of 1024, e.g. 512M, 20G, 1.5GiB), or 0/none for no cap");
  };
  if (text == "none") return 0;
  const char* begin = text.c_str();
  char* end = nullptr;
  if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '.')) {
    return bad();
  }
  const double number = std::strtod(begin, &end);
  std::string unit(end);
  if (!std::isfinite(number) || number < 0) return bad();
  double scale = 1;
  if (!unit.empty()) {
    static const std::string prefixes = "KMGT";
    const size_t p =
        prefixes.find(static_cast<char>(std::toupper(static_cast<unsigned char>(unit[0]))));
    if (p != std::string::npos) {
      scale = std::pow(1024.0, static_cast<double>(p + 1));
      unit.erase(0, 1);
      if (!unit.empty() && unit[0] == 'i') unit.erase(0, 1);
    }
    if (unit == "B" || unit == "b") unit.clear();
    if (!unit.empty()) return bad();
  }
  const double bytes = number * scale;
  if (bytes >= 0x1p63) {
    throw UsageError(what + ": '" + text + "' is larger than any machine's memory; expected at " +
                     "most 8 EiB, or 0/none for no cap");
  }
  // A positive size below one byte would truncate to 0, which means "no cap".
  if (bytes > 0 && bytes < 1) {
    throw UsageError(what + ": '" + text +
                     "' is less than one byte; expected at least 1 (bytes), or 0/none for no cap");
  }
  return static_cast<std::size_t>(std::ceil(bytes));
}

std::size_t resolve_memory_cap(const std::string& option) {
  if (!option.empty()) return parse_memory_size(option, "--memory-cap");
  if (const char* env = std::getenv("LSMAP_MEMORY_CAP")) {
    return parse_memory_size(env, "LSMAP_MEMORY_CAP");
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_size <= 0) return 0;  // unknown: no cap
  return static_cast<std::size_t>(0.9 * static_cast<double>(pages) *
                                  static_cast<double>(page_size));
}

void add_memory_cap_option(CLI::App& app, std::string& value) {
  app.add_option("--memory-cap", value,
                 "Refuse (exit 3) a Cholesky factor or dense basis estimated above SIZE bytes "
                 "(512M, 20G, 1.5GiB; 0 = none; default $LSMAP_MEMORY_CAP or 90% of RAM)");
}

nlohmann::json metrics_json(const ApproximationError& e, const TriangleQuality& q, double flipped) {
  return {{"error_mean", e.mean},    {"error_rms", e.rms},   {"error_max", e.max},
          {"quality_mean", q.mean},  {"quality_min", q.min}, {"quality_below_0_1", q.share_below},
          {"flipped_share", flipped}};
}

}  // namespace lsmap::cli
