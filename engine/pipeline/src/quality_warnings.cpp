// quality_warnings(): what a user should know about a finished map (issue 14).
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "lsmap/mesh/unit_frame.h"  // stable_bbox_diagonal
#include "lsmap/pipeline/map_result.h"

namespace lsmap {
namespace {

std::string percent(Scalar share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100 * share);
  return text;
}

}  // namespace

std::vector<std::string> quality_warnings(const Mesh& m1, const Mesh& m2, const MapResult& r,
                                          bool with_metrics) {
  std::vector<std::string> out;
  struct SideView {
    const char* mapped;       // "M1'"
    const char* target;       // "M2"
    const char* name;         // "M1' (M1 on M2)"
    const Points* positions;  // M1'
    const Mesh* target_mesh;  // M2
    const MappedMetrics* metrics;
  };
  const SideView sides[] = {{"M1'", "M2", "M1' (M1 on M2)", &r.m1_as_m2, &m2, &r.m1_as_m2_metrics},
                            {"M2'", "M1", "M2' (M2 on M1)", &r.m2_as_m1, &m1, &r.m2_as_m1_metrics}};
  for (const SideView& s : sides) {
    const Scalar d = stable_bbox_diagonal(*s.positions);
    const Scalar target_d = stable_bbox_diagonal(s.target_mesh->vertices());
    if (target_d > 0 && d < kWarnCollapse * target_d) {
      out.push_back(std::string(s.mapped) + " collapsed: its bounding-box diagonal is " +
                    percent(d / target_d) + " of " + s.target +
                    "'s; check the landmarks (too few, or all close together?)");
    }
  }
  if (!with_metrics) return out;
  for (const SideView& s : sides) {
    const MappedMetrics& m = *s.metrics;
    if (m.flipped_share > kWarnFlippedShare) {
      out.push_back(std::string(s.name) + " has " + percent(m.flipped_share) +
                    " flipped faces (more than " + percent(kWarnFlippedShare) +
                    ") against the target's normal: the map folds over; more or "
                    "better-spread landmarks usually help");
    }
    if (m.coverage < kWarnCoverage) {
      out.push_back(std::string(s.name) + " covers " + percent(m.coverage) +
                    " of the target's area (less than " + percent(kWarnCoverage) +
                    "): part of the target has no preimage");
    }
  }
  return out;
}

}  // namespace lsmap
