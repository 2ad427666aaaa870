#include "map_warnings.h"

#include <cstdio>

namespace lsmap::cli {
namespace {

double diagonal(const Points& p) {
  if (p.rows() == 0) return 0;
  return (p.colwise().maxCoeff() - p.colwise().minCoeff()).norm();
}

std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100 * share);
  return text;
}

void check(const char* mapped, const char* target, const Points& result, const Mesh& target_mesh,
           std::vector<std::string>& out) {
  const double d = diagonal(result), target_d = target_mesh.bbox_diagonal();
  if (target_d > 0 && d < collapse_fraction * target_d) {
    out.push_back(std::string(mapped) + " collapsed: its bounding-box diagonal is " +
                  percent(d / target_d) + " of " + target +
                  "'s; check the landmarks (too few, or all close together?)");
  }
}

}  // namespace

std::vector<std::string> map_result_warnings(const Mesh& m1, const Mesh& m2, const MapResult& r) {
  std::vector<std::string> out;
  check("M1'", "M2", r.m1_as_m2, m2, out);
  check("M2'", "M1", r.m2_as_m1, m1, out);
  return out;
}

}  // namespace lsmap::cli
