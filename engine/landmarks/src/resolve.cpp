// Raw landmark records -> MeshPoint pairs: index checks and snapping positions.

#include <cmath>
#include <limits>
#include <memory>

#include "detail.h"
#include "lsmap/core/error.h"
#include "lsmap/landmarks/landmark_file.h"
#include "lsmap/spatial/surface_index.h"

namespace lsmap {

using landmarks_detail::format_double;
using landmarks_detail::format_vec;
using landmarks_detail::mesh_label;

namespace {

// One mesh of the pair, with its surface index built on first use.
struct Target {
  const Mesh& mesh;
  const char* which;  // "M1" / "M2"
  const char* side;   // "src" / "dst"
  LandmarkSide landmark_side;
  std::unique_ptr<SurfaceIndex> index;

  const SurfaceIndex& surface() {
    if (!index) index = std::make_unique<SurfaceIndex>(mesh);
    return *index;
  }
};

std::string range_text(Index count, Index base) {
  if (count == 0) return "it has none";
  return "expected " + std::to_string(base) + ".." + std::to_string(count - 1 + base);
}

// Throws for a vertex or face index (`noun`, counted in `nouns`) past the
// `count` elements of the target mesh, in the file's index base.
[[noreturn]] void throw_out_of_range(const std::string& source, const std::string& element,
                                     const std::string& what, const char* noun, const char* nouns,
                                     Index value, Index count, const RawLandmark& r,
                                     const Target& target) {
  const std::string base_note =
      r.index_base == 0 ? "" : " (" + std::to_string(r.index_base) + "-based)";
  throw_input_error(
      source, element,
      what + noun + " " + std::to_string(static_cast<long long>(value) + r.index_base) + base_note +
          " is out of range for " + mesh_label(target.which, target.mesh) + " with " +
          std::to_string(count) + " " + nouns + "; " + range_text(count, r.index_base));
}

MeshPoint resolve_point(const RawPoint& p, Target& target, const RawLandmark& r,
                        std::size_t landmark, const std::string& source, const std::string& element,
                        const ResolveOptions& options, ResolveReport* report) {
  const Mesh& mesh = target.mesh;
  const std::string what = std::string(target.side) + " ";
  switch (p.kind) {
    case RawPoint::Kind::vertex: {
      if (p.vertex < 0 || p.vertex >= mesh.num_vertices()) {
        throw_out_of_range(source, element, what, "vertex", "vertices", p.vertex,
                           mesh.num_vertices(), r, target);
      }
      return MeshPoint::at_vertex(p.vertex);
    }
    case RawPoint::Kind::face: {
      if (p.face < 0 || p.face >= mesh.num_faces()) {
        throw_out_of_range(source, element, what, "face", "faces", p.face, mesh.num_faces(), r,
                           target);
      }
      const Vec3& w = p.weights;
      if (!valid_barycentric_weights(w)) {
        throw_input_error(
            source, element,
            what + "face " + std::to_string(static_cast<long long>(p.face) + r.index_base) +
                ": weights " + format_vec(w) + " must be finite, non-negative and sum to 1");
      }
      return MeshPoint::on_face(mesh, p.face, w);
    }
    case RawPoint::Kind::position: {
      if (!p.position.allFinite()) {
        throw_input_error(source, element,
                          what + "position " + format_vec(p.position) + " is not finite");
      }
      if (mesh.num_faces() == 0) {
        throw_input_error(source, element,
                          what + "position cannot be snapped: " + mesh_label(target.which, mesh) +
                              " has no faces");
      }
      const SurfacePoint s = target.surface().closest_point(p.position);
      if (!s.found()) {
        throw_input_error(source, element,
                          what + "position " + format_vec(p.position) + ": no closest point on " +
                              mesh_label(target.which, mesh));
      }
      const Scalar diagonal = mesh.bbox_diagonal();
      const Scalar relative = diagonal > 0     ? s.distance / diagonal
                              : s.distance > 0 ? std::numeric_limits<Scalar>::infinity()
                                               : 0;
      if (report) {
        report->snaps.push_back({landmark, target.landmark_side, s.distance, relative});
        if (relative > options.snap_warning_fraction) {
          report->notes.push_back(source + ": " + element + ": " + what + "position " +
                                  format_vec(p.position) + " is " + format_double(s.distance) +
                                  " from the surface of " + mesh_label(target.which, mesh) + " (" +
                                  format_double(100 * relative) +
                                  "% of its bounding-box diagonal, more than " +
                                  format_double(100 * options.snap_warning_fraction) +
                                  "%); snapped to face " + std::to_string(s.face));
        }
      }
      return MeshPoint::on_face(mesh, s.face, s.weights.cwiseMax(0.0));
    }
  }
  throw_input_error(source, element, "unknown landmark kind");
}

// A file written 1-based but read as 0-based shifts every landmark by one
// vertex: a silently wrong map, unless an index reaches the vertex count. So:
// no vertex index 0 on a side, and one equal to that mesh's vertex count, is
// an error that says what to do.
void check_not_one_based(const RawLandmarks& raw, const Mesh& mesh, bool src_side,
                         const char* which, const std::string& source) {
  const RawLandmark* at_count = nullptr;
  for (const RawLandmark& r : raw) {
    if (r.index_base != 0) return;
    const RawPoint& p = src_side ? r.src : r.dst;
    if (p.kind != RawPoint::Kind::vertex) continue;
    if (p.vertex == 0) return;
    if (p.vertex == mesh.num_vertices() && !at_count) at_count = &r;
  }
  if (!at_count) return;
  throw_input_error(
      source, at_count->element,
      std::string(src_side ? "src" : "dst") + " vertex " + std::to_string(mesh.num_vertices()) +
          " equals the vertex count of " + mesh_label(which, mesh) + " and no " +
          (src_side ? "src" : "dst") +
          " vertex is 0: the file looks 1-based: pass --index-base 1 (in JSON, \"index_base\": 1)");
}

}  // namespace

Landmarks resolve_landmarks(const RawLandmarks& raw, const Mesh& m1, const Mesh& m2,
                            const std::string& source, const ResolveOptions& options,
                            ResolveReport* report) {
  Target t1{m1, "M1", "src", LandmarkSide::src, nullptr};
  Target t2{m2, "M2", "dst", LandmarkSide::dst, nullptr};
  check_not_one_based(raw, m1, true, "M1", source);
  check_not_one_based(raw, m2, false, "M2", source);
  Landmarks out;
  out.reserve(raw.size());
  if (report) *report = ResolveReport{};
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const RawLandmark& r = raw[i];
    const std::string element = r.element.empty() ? "landmark " + std::to_string(i) : r.element;
    LandmarkPair pair;
    pair.name = r.name;
    pair.src = resolve_point(r.src, t1, r, i, source, element, options, report);
    pair.dst = resolve_point(r.dst, t2, r, i, source, element, options, report);
    out.push_back(std::move(pair));
    if (report) report->elements.push_back(element);
  }
  return out;
}

}  // namespace lsmap
