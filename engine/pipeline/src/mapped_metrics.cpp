#include "lsmap/pipeline/mapped_metrics.h"

#include "lsmap/metrics/map_metrics.h"

namespace lsmap {

std::vector<MeshPoint> side_dense_map(const MappingSides& sides, Side s) {
  return dense_map(sides[s].mapped, *sides[other(s)].surface);
}

MappedMetrics mapped_metrics(const MappingSides& sides, Side s,
                             const std::vector<MeshPoint>& dense) {
  const MappingSide& here = sides[s];
  const MappingSide& there = sides[other(s)];
  const Mesh mapped = here.mesh->with_vertices(here.mapped);
  MappedMetrics out;
  out.error = approximation_error(mapped, *there.mesh, *there.surface);
  out.quality = triangle_quality(mapped);
  out.flipped_share = flipped_share(mapped, *there.mesh, *there.surface);
  out.coverage = coverage(mapped, *there.mesh, *there.surface);
  out.area_distortion = area_distortion(*here.mesh, here.mapped);
  out.round_trip = round_trip_error(*here.mesh, *there.mesh, dense, there.mapped);
  return out;
}

}  // namespace lsmap
