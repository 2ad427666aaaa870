#include "lsmap/pipeline/mapped_metrics.h"

namespace lsmap {

MappedMetrics mapped_metrics(const MappingSides& sides, Side s) {
  const MappingSide& here = sides[s];
  const MappingSide& there = sides[other(s)];
  const Mesh mapped = here.mesh->with_vertices(here.mapped);
  MappedMetrics out;
  out.error = approximation_error(mapped, *there.mesh, *there.surface);
  out.quality = triangle_quality(mapped);
  out.flipped_share = flipped_share(mapped, *there.mesh, *there.surface);
  return out;
}

}  // namespace lsmap
