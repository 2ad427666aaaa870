#include "lsmap/pipeline/normalization.h"

#include <cmath>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {

UnitMeshes::UnitMeshes(const Mesh& m1, const Mesh& m2) : inputs_{{&m1, &m2}} {
  for (Side s : kSides) {
    const Mesh& m = *inputs_[s];
    frames_[s] = unit_frame(m);
    meshes_[s] = m.with_vertices(frames_[s].to_unit(m.vertices()));
  }
}

Points UnitMeshes::to_input_units(Side s, const Points& unit_positions, const char* what) const {
  Points p = frames_[s].from_unit(unit_positions);
  if (!p.allFinite()) {
    throw_input_error(inputs_[s]->source(), "",
                      std::string(what) +
                          " has coordinates beyond the largest double (about 1.8e308) in this "
                          "mesh's units; expected a mesh that leaves room around its bounding "
                          "box (scale it down)");
  }
  return p;
}

MapResult UnitMeshes::to_input_units(MapResult r) const {
  r.m1_as_m2 = to_input_units(Side::m2, r.m1_as_m2, "M1' (M1 mapped onto this mesh)");
  r.m2_as_m1 = to_input_units(Side::m1, r.m2_as_m1, "M2' (M2 mapped onto this mesh)");
  const UnitFrame &f1 = frames_[Side::m1], &f2 = frames_[Side::m2];
  if (r.aligned) {
    // x2 = 2^e2 (s R 2^-e1 (x1 - c1) + t) + c2 = S R x1 + (2^e2 t + c2 - S R c1).
    Similarity a = r.alignment;
    a.scale = std::ldexp(r.alignment.scale, f2.exponent - f1.exponent);
    a.translation = std::ldexp(1.0, f2.exponent) * r.alignment.translation + f2.center -
                    a.scale * (a.rotation * f1.center);
    if (std::isfinite(a.scale) && a.translation.allFinite()) {
      r.alignment = a;
    } else {  // a similarity between meshes 1e300 apart in size: not representable
      r.alignment = Similarity{};
      r.aligned = false;
    }
  }
  // The registration of M1' ran in M2's frame, that of M2' in M1's.
  r.registration[0].stats.mean_distance *= f2.scale();
  r.registration[1].stats.mean_distance *= f1.scale();
  return r;
}

}  // namespace lsmap
