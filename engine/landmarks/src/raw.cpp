// Raw landmark records: constructors, format detection and conversions.

#include <algorithm>
#include <cctype>

#include "lsmap/core/error.h"
#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {

RawPoint RawPoint::at_vertex(Index v) {
  RawPoint p;
  p.kind = Kind::vertex;
  p.vertex = v;
  return p;
}

RawPoint RawPoint::on_face(Index f, const Vec3& w) {
  RawPoint p;
  p.kind = Kind::face;
  p.face = f;
  p.weights = w;
  return p;
}

RawPoint RawPoint::at_position(const Vec3& position) {
  RawPoint p;
  p.kind = Kind::position;
  p.position = position;
  return p;
}

LandmarkFormat landmark_format_from_path(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  const std::size_t dot = path.find_last_of('.');
  std::string ext;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) {
    ext = path.substr(dot + 1);
  }
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "json") return LandmarkFormat::json;
  if (ext == "pp") return LandmarkFormat::picked_points;
  if (ext == "csv" || ext == "txt" || ext == "cons") return LandmarkFormat::csv;
  throw UsageError(path + ": unknown landmark file extension \"" + ext +
                   "\"; expected .csv, .txt, .cons, .json or .pp");
}

namespace {

RawPoint raw_point(const MeshPoint& p) {
  if (p.is_vertex()) return RawPoint::at_vertex(p.vertices[0]);
  return RawPoint::on_face(p.face, p.weights);
}

}  // namespace

RawLandmarks to_raw(const Landmarks& landmarks) {
  RawLandmarks out;
  out.reserve(landmarks.size());
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    RawLandmark r;
    r.name = landmarks[i].name;
    r.src = raw_point(landmarks[i].src);
    r.dst = raw_point(landmarks[i].dst);
    r.element = "landmark " + std::to_string(i);
    out.push_back(std::move(r));
  }
  return out;
}

PickedPoints to_picked_points(const Landmarks& landmarks, const Mesh& mesh, LandmarkSide side,
                              const std::string& source) {
  PickedPoints out;
  out.source = source;
  out.mesh_file = mesh.source();
  out.points.reserve(landmarks.size());
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    const MeshPoint& p = side == LandmarkSide::src ? landmarks[i].src : landmarks[i].dst;
    PickedPoint q;
    q.name = landmarks[i].name.empty() ? std::to_string(i + 1) : landmarks[i].name;
    q.position = p.position(mesh.vertices());
    out.points.push_back(std::move(q));
  }
  return out;
}

}  // namespace lsmap
