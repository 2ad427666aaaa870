#include "lsmap/pipeline/mapped_metrics.h"

#include "lsmap/metrics/map_metrics.h"

namespace lsmap {

std::vector<MeshPoint> side_dense_map(const MappingSides& sides, Side s) {
  return dense_map(sides[s].mapped, *sides[other(s)].surface);
}

MappedMetrics mapped_metrics(const MappingSides& sides, Side s, const std::vector<MeshPoint>& dense,
                             const Scalar* flipped) {
  const MappingSide& here = sides[s];
  const MappingSide& there = sides[other(s)];
  const Mesh mapped = here.mesh->with_vertices(here.mapped);
  MappedMetrics out;
  // The dense map holds every vertex's closest point already: no second query.
  out.error = approximation_error(mapped, *there.mesh, dense);
  out.quality = triangle_quality(mapped);
  out.flipped_share = flipped ? *flipped : flipped_share(mapped, *there.mesh, *there.surface);
  // The map-level metrics are undefined for zero areas (a mesh or M'
  // collapsed, e.g. one triangle mapped onto a torus): they stay 0 there
  // instead of failing the map.
  const bool here_area = here.mesh->area() > 0, there_area = there.mesh->area() > 0;
  if (there_area) out.coverage = coverage(mapped, *there.mesh, *there.surface);
  if (here_area && mapped.area() > 0) {
    out.area_distortion = area_distortion(*here.mesh, here.mapped);
  }
  if (here_area) out.round_trip = round_trip_error(*here.mesh, *there.mesh, dense, there.mapped);
  return out;
}

}  // namespace lsmap
